/* NMEA 0183 GGA / RMC writer and paced byte queue. See nmea_writer.h. */
#include "nmea_writer.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

uint8_t cs_nmea_checksum(const char *s)
{
    uint8_t sum = 0;
    if (*s == '$')
        s++;
    for (; *s && *s != '*'; s++)
        sum ^= (uint8_t)*s;
    return sum;
}

/* Appends "*hh\r\n" to a body that starts with '$'. */
static size_t finish(char *buf, size_t n, int len)
{
    int m;
    if (len < 0 || (size_t)len >= n)
        return 0;
    m = snprintf(buf + len, n - (size_t)len, "*%02X\r\n", cs_nmea_checksum(buf));
    if (m < 0 || (size_t)(len + m) >= n || len + m > CS_NMEA_MAX_SENTENCE - 1)
        return 0;
    return (size_t)(len + m);
}

/* hhmmss.ss from seconds of day (rounded to 0.01 s). */
static void fmt_time(char *t, size_t n, double utc_s)
{
    long cs;
    utc_s = fmod(utc_s, 86400.0);
    if (utc_s < 0)
        utc_s += 86400.0;
    cs = lround(utc_s * 100.0) % 8640000L;
    snprintf(t, n, "%02ld%02ld%02ld.%02ld", cs / 360000L, (cs / 6000L) % 60L, (cs / 100L) % 60L,
             cs % 100L);
}

/* "ddmm.mmmmm,N" / "dddmm.mmmmm,E" rounded to 1e-5 arc-minute. */
static void fmt_coord(char *t, size_t n, double deg, int lon)
{
    char hemi = lon ? (deg < 0 ? 'W' : 'E') : (deg < 0 ? 'S' : 'N');
    double a = fabs(deg);
    long long u = llround(a * 60.0 * 1e5); /* 1e-5 minute units */
    long long d = u / 6000000LL, m5 = u % 6000000LL;
    snprintf(t, n, lon ? "%03lld%02lld.%05lld,%c" : "%02lld%02lld.%05lld,%c", d, m5 / 100000LL,
             m5 % 100000LL, hemi);
}

size_t cs_nmea_gga(char *buf, size_t n, const cs_nmea_fix *f)
{
    char tm[16], la[24], lo[24], hd[16];
    int len, sats = f->sats < 0 ? 0 : f->sats > 99 ? 99 : f->sats;
    fmt_time(tm, sizeof tm, f->utc_s);
    if (f->hdop > 0)
        snprintf(hd, sizeof hd, "%.1f", f->hdop > 99.9 ? 99.9 : f->hdop);
    else
        hd[0] = 0;
    if (f->quality <= 0) {
        len = snprintf(buf, n, "$GPGGA,%s,,,,,0,%02d,%s,,M,,M,,", tm, sats, hd);
    } else {
        fmt_coord(la, sizeof la, f->lat_deg, 0);
        fmt_coord(lo, sizeof lo, f->lon_deg, 1);
        len = snprintf(buf, n, "$GPGGA,%s,%s,%s,%d,%02d,%s,%.1f,M,%.1f,M,,", tm, la, lo,
                       f->quality > 9 ? 9 : f->quality, sats, hd, f->alt_msl_m, f->geoid_m);
    }
    return finish(buf, n, len);
}

size_t cs_nmea_rmc(char *buf, size_t n, const cs_nmea_fix *f)
{
    char tm[16], la[24], lo[24], dt[16];
    int len;
    double kn, crs;
    fmt_time(tm, sizeof tm, f->utc_s);
    snprintf(dt, sizeof dt, "%02d%02d%02d", f->day > 0 ? f->day % 100 : 1,
             f->month > 0 ? f->month % 100 : 1, f->year > 0 ? f->year % 100 : 0);
    if (f->quality <= 0) {
        len = snprintf(buf, n, "$GPRMC,%s,V,,,,,,,%s,,,N", tm, dt);
    } else {
        fmt_coord(la, sizeof la, f->lat_deg, 0);
        fmt_coord(lo, sizeof lo, f->lon_deg, 1);
        kn = f->speed_mps > 0 ? f->speed_mps / 0.514444 : 0.0;
        if (kn > 999.99)
            kn = 999.99;
        crs = fmod(f->course_deg, 360.0);
        if (crs < 0)
            crs += 360.0;
        len = snprintf(buf, n, "$GPRMC,%s,A,%s,%s,%.2f,%.2f,%s,,,%c", tm, la, lo, kn, crs, dt,
                       f->quality == 2 ? 'D' : 'A');
    }
    return finish(buf, n, len);
}

void cs_nmea_writer_init(cs_nmea_writer *w, double baud)
{
    memset(w, 0, sizeof *w);
    w->byte_s = 10.0 / (baud > 0 ? baud : 9600.0);
}

int cs_nmea_writer_put(cs_nmea_writer *w, double t_s, const char *s, size_t n)
{
    size_t i;
    double t;
    if (n > CS_NMEA_QUEUE_CAP - w->len) {
        w->dropped++;
        return -1;
    }
    t = w->line_free_s > t_s ? w->line_free_s : t_s;
    for (i = 0; i < n; i++) {
        size_t k = (w->head + w->len) % CS_NMEA_QUEUE_CAP;
        w->b[k] = (uint8_t)s[i];
        w->start_s[k] = t;
        w->len++;
        t += w->byte_s;
    }
    w->line_free_s = t;
    return 0;
}

size_t cs_nmea_writer_pull(cs_nmea_writer *w, double t_s, uint8_t *out, size_t cap)
{
    size_t m = 0;
    while (m < cap && w->len > 0 && w->start_s[w->head] <= t_s + 1e-12) {
        out[m++] = w->b[w->head];
        w->head = (w->head + 1) % CS_NMEA_QUEUE_CAP;
        w->len--;
    }
    return m;
}
