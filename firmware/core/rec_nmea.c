/* NMEA 0183 GGA / RMC byte-fed parser. See rec_nmea.h. */
#include "rec_nmea.h"

#include <stddef.h>

#define REC_NMEA_MAX_FIELDS 20

enum { PH_IDLE = 0, PH_BODY = 1, PH_SUM_HI = 2, PH_SUM_LO = 3 };

void rec_nmea_init(rec_nmea *p)
{
    uint8_t i;
    for (i = 0; i <= REC_NMEA_MAX_BODY; i++)
        p->body[i] = 0;
    p->len = 0;
    p->phase = PH_IDLE;
    p->sum = 0;
    p->rx_sum = 0;
    p->n_ok = 0;
    p->n_err = 0;
}

static int8_t hex_val(uint8_t c)
{
    if (c >= '0' && c <= '9') return (int8_t)(c - '0');
    if (c >= 'A' && c <= 'F') return (int8_t)(c - 'A' + 10);
    if (c >= 'a' && c <= 'f') return (int8_t)(c - 'a' + 10);
    return -1;
}

/* Parses "[-]ddd[.ddd]" into a fixed-point integer with `decimals` decimals (extra decimals
 * truncated). Returns 1 on success; 0 on an empty field, junk, or int32 overflow. */
static uint8_t parse_fixed(const char *s, uint8_t decimals, int32_t *out)
{
    int32_t v = 0;
    uint8_t neg = 0, digits = 0, frac = 0, dot = 0;
    if (*s == '-') {
        neg = 1;
        s++;
    }
    for (; *s; s++) {
        if (*s == '.') {
            if (dot) return 0;
            dot = 1;
        } else if (*s >= '0' && *s <= '9') {
            if (dot) {
                if (frac >= decimals) continue;
                frac++;
            }
            digits = 1;
            if (v > 214748363L) return 0; /* would overflow int32 */
            v = v * 10 + (int32_t)(*s - '0');
        } else {
            return 0;
        }
    }
    if (digits == 0) return 0;
    for (; frac < decimals; frac++) {
        if (v > 214748363L) return 0;
        v *= 10;
    }
    *out = neg ? -v : v;
    return 1;
}

/* "hhmmss[.sss]" -> ms of day. */
static uint8_t parse_time(const char *s, uint32_t *ms)
{
    int32_t v;
    uint32_t hh, mm, ss_ms;
    if (!parse_fixed(s, 3, &v) || v < 0) return 0;
    hh = (uint32_t)v / 10000000UL;
    mm = ((uint32_t)v / 100000UL) % 100U;
    ss_ms = (uint32_t)v % 100000UL;
    if (hh > 23 || mm > 59 || ss_ms > 60999UL) return 0;
    *ms = hh * 3600000UL + mm * 60000UL + ss_ms;
    return 1;
}

/* "[d]ddmm.mmmmm" + hemisphere -> 1e-7 degree. max_deg 90 or 180. */
static uint8_t parse_coord(const char *s, const char *hemi, int16_t max_deg, char pos, char neg,
                           int32_t *out)
{
    int32_t v, deg, min_e5, e7;
    if (!parse_fixed(s, 5, &v) || v < 0) return 0;
    deg = v / 10000000L;
    min_e5 = v % 10000000L;
    if (deg > max_deg || min_e5 >= 6000000L) return 0;
    e7 = deg * 10000000L + (min_e5 * 5 + 1) / 3; /* minutes / 60, rounded */
    if (e7 > (int32_t)max_deg * 10000000L) return 0;
    if (hemi[0] == neg && hemi[1] == 0)
        e7 = -e7;
    else if (!(hemi[0] == pos && hemi[1] == 0))
        return 0;
    *out = e7;
    return 1;
}

static uint8_t talker_ok(const char *f)
{
    static const char talkers[] = "GPGNGLGAGBBD";
    uint8_t i;
    for (i = 0; i < sizeof talkers - 1; i += 2)
        if (f[0] == talkers[i] && f[1] == talkers[i + 1]) return 1;
    return 0;
}

static uint8_t is_type(const char *f, char a, char b, char c)
{
    return f[2] == a && f[3] == b && f[4] == c && f[5] == 0;
}

static rec_nmea_result decode_gga(char **f, uint8_t nf, rec_nmea_sentence *s)
{
    int32_t v;
    if (nf < 10) return REC_NMEA_MALFORMED;
    s->type = REC_NMEA_GGA;
    if (f[1][0] && !parse_time(f[1], &s->utc_ms)) return REC_NMEA_MALFORMED;
    if (f[2][0] || f[4][0]) {
        if (!parse_coord(f[2], f[3], 90, 'N', 'S', &s->lat_e7) ||
            !parse_coord(f[4], f[5], 180, 'E', 'W', &s->lon_e7))
            return REC_NMEA_MALFORMED;
        s->has_pos = 1;
    }
    if (f[6][0]) {
        if (!parse_fixed(f[6], 0, &v) || v < 0 || v > 9) return REC_NMEA_MALFORMED;
        s->quality = (uint8_t)v;
    }
    if (f[7][0]) {
        if (!parse_fixed(f[7], 0, &v) || v < 0 || v > 99) return REC_NMEA_MALFORMED;
        s->sats = (uint8_t)v;
    }
    s->hdop_x10 = 999;
    if (f[8][0]) {
        if (!parse_fixed(f[8], 1, &v) || v < 0) return REC_NMEA_MALFORMED;
        s->hdop_x10 = v > 999 ? 999 : (uint16_t)v;
    }
    if (f[9][0]) {
        if (!parse_fixed(f[9], 2, &v) || v < -100000L || v > 10000000L) return REC_NMEA_MALFORMED;
        s->alt_cm = v;
        s->has_alt = 1;
    }
    return REC_NMEA_GGA;
}

static rec_nmea_result decode_rmc(char **f, uint8_t nf, rec_nmea_sentence *s)
{
    int32_t v;
    if (nf < 10) return REC_NMEA_MALFORMED;
    s->type = REC_NMEA_RMC;
    if (f[1][0] && !parse_time(f[1], &s->utc_ms)) return REC_NMEA_MALFORMED;
    if (f[2][0] == 'A' && f[2][1] == 0)
        s->rmc_valid = 1;
    else if (!(f[2][0] == 'V' && f[2][1] == 0))
        return REC_NMEA_MALFORMED;
    if (f[3][0] || f[5][0]) {
        if (!parse_coord(f[3], f[4], 90, 'N', 'S', &s->lat_e7) ||
            !parse_coord(f[5], f[6], 180, 'E', 'W', &s->lon_e7))
            return REC_NMEA_MALFORMED;
        s->has_pos = 1;
    }
    if (f[7][0]) {
        /* knots x100 -> cm/s: 1 kn = 51.4444 cm/s */
        if (!parse_fixed(f[7], 2, &v) || v < 0 || v > 100000L) return REC_NMEA_MALFORMED;
        s->speed_cms = (uint16_t)(((uint32_t)v * 5144UL + 5000UL) / 10000UL);
        s->has_speed = 1;
    }
    return REC_NMEA_RMC;
}

/* Splits the body at commas (in place) and decodes it. */
static rec_nmea_result decode(rec_nmea *p, rec_nmea_sentence *out)
{
    char *f[REC_NMEA_MAX_FIELDS];
    uint8_t nf = 0, i;
    rec_nmea_sentence s;
    rec_nmea_result r;
    uint8_t *z = (uint8_t *)&s;

    p->body[p->len] = 0;
    f[nf++] = p->body;
    for (i = 0; i < p->len; i++) {
        if (p->body[i] == ',') {
            p->body[i] = 0;
            if (nf >= REC_NMEA_MAX_FIELDS) return REC_NMEA_MALFORMED;
            f[nf++] = &p->body[i + 1];
        }
    }
    if (p->body[0] == 0 || p->body[1] == 0 || !talker_ok(f[0])) return REC_NMEA_IGNORED;
    for (i = 0; i < sizeof s; i++)
        z[i] = 0;
    if (is_type(f[0], 'G', 'G', 'A'))
        r = decode_gga(f, nf, &s);
    else if (is_type(f[0], 'R', 'M', 'C'))
        r = decode_rmc(f, nf, &s);
    else
        return REC_NMEA_IGNORED;
    if (r == REC_NMEA_GGA || r == REC_NMEA_RMC) *out = s;
    return r;
}

static rec_nmea_result finish(rec_nmea *p, rec_nmea_result r)
{
    p->phase = PH_IDLE;
    if (r == REC_NMEA_GGA || r == REC_NMEA_RMC) {
        if (p->n_ok < 0xFFFFU) p->n_ok++;
    } else if (r != REC_NMEA_IGNORED) {
        if (p->n_err < 0xFFFFU) p->n_err++;
    }
    return r;
}

rec_nmea_result rec_nmea_feed(rec_nmea *p, uint8_t c, rec_nmea_sentence *out)
{
    int8_t h;
    if (c == '$') {
        /* a start always restarts; an interrupted sentence is dropped */
        rec_nmea_result r = REC_NMEA_NONE;
        if (p->phase != PH_IDLE) r = finish(p, REC_NMEA_MALFORMED);
        p->phase = PH_BODY;
        p->len = 0;
        p->sum = 0;
        return r;
    }
    switch (p->phase) {
    case PH_BODY:
        if (c == '*') {
            p->phase = PH_SUM_HI;
            return REC_NMEA_NONE;
        }
        if (c == '\r' || c == '\n') return finish(p, REC_NMEA_BAD_SUM); /* no checksum: rejected */
        if (c < 0x20 || c > 0x7E) return finish(p, REC_NMEA_MALFORMED);
        if (p->len >= REC_NMEA_MAX_BODY) return finish(p, REC_NMEA_OVERLONG);
        p->body[p->len++] = (char)c;
        p->sum ^= c;
        return REC_NMEA_NONE;
    case PH_SUM_HI:
        h = hex_val(c);
        if (h < 0) return finish(p, REC_NMEA_BAD_SUM);
        p->rx_sum = (uint8_t)(h << 4);
        p->phase = PH_SUM_LO;
        return REC_NMEA_NONE;
    case PH_SUM_LO:
        h = hex_val(c);
        if (h < 0 || (uint8_t)(p->rx_sum | (uint8_t)h) != p->sum)
            return finish(p, REC_NMEA_BAD_SUM);
        return finish(p, decode(p, out));
    default:
        return REC_NMEA_NONE; /* idle: bytes between sentences */
    }
}

rec_nmea_result rec_nmea_parse(const char *sentence, rec_nmea_sentence *out)
{
    rec_nmea p;
    rec_nmea_result last = REC_NMEA_NONE, r;
    rec_nmea_init(&p);
    for (; *sentence; sentence++) {
        r = rec_nmea_feed(&p, (uint8_t)*sentence, out);
        if (r != REC_NMEA_NONE) last = r;
    }
    if (last == REC_NMEA_NONE && p.phase != PH_IDLE) last = REC_NMEA_MALFORMED; /* truncated */
    return last;
}
