/* NMEA 0183 writer for the simulated GPS: GGA and RMC sentences with checksums, and a byte
 * queue paced at the serial line's rate (9600 baud 8N1 = 960 bytes/s). No simulator state. */
#ifndef CS_NMEA_WRITER_H
#define CS_NMEA_WRITER_H

#include <stddef.h>
#include <stdint.h>

/* Longest sentence NMEA 0183 allows, including "$", "*hh\r\n" (and our NUL). */
#define CS_NMEA_MAX_SENTENCE 83
/* Byte queue capacity of a writer (about 2 s of a 9600-baud line). */
#define CS_NMEA_QUEUE_CAP 2048

/* One GPS solution as the receiver reports it. */
typedef struct {
    double utc_s;       /* UTC time of day of the fix, s (wrapped to 0..86400) */
    int quality;        /* GGA fix quality: 0 = no fix, 1 = GPS, 2 = DGPS */
    int sats;           /* satellites in use, 0..99 */
    double hdop;        /* horizontal dilution of precision (<= 0: field left empty) */
    double lat_deg;     /* latitude, deg, north positive */
    double lon_deg;     /* longitude, deg, east positive */
    double alt_msl_m;   /* altitude above mean sea level, m */
    double geoid_m;     /* geoid separation reported in GGA, m */
    double speed_mps;   /* ground speed, m/s */
    double course_deg;  /* course over ground, deg true */
    int day, month, year; /* UTC date for RMC (year: 4 digits) */
} cs_nmea_fix;

/* XOR of the bytes between '$' and '*' of s (or of the whole string when it has no '$'). */
uint8_t cs_nmea_checksum(const char *s);

/* Formats one sentence "$GPGGA,...*hh\r\n" / "$GPRMC,...*hh\r\n" into buf (NUL-terminated);
 * returns its length without the NUL, 0 if buf is too small. quality 0 writes a GGA without
 * position (empty fields) and an RMC with status V and empty position / speed fields.
 * Resolution: 1e-5 arc-minute (~2 cm), 0.1 m altitude, 0.01 kn speed, 0.01 s time. */
size_t cs_nmea_gga(char *buf, size_t n, const cs_nmea_fix *fix);
size_t cs_nmea_rmc(char *buf, size_t n, const cs_nmea_fix *fix);

/* A serial line that carries the sentences byte by byte at baud/10 bytes per second. */
typedef struct {
    double byte_s;          /* duration of one byte on the line, s (10 bits / baud) */
    double line_free_s;     /* time the last queued byte ends */
    uint8_t b[CS_NMEA_QUEUE_CAP];
    double start_s[CS_NMEA_QUEUE_CAP]; /* time each byte starts on the line */
    size_t head, len;
    unsigned long dropped;  /* sentences dropped because the queue was full (overrun) */
} cs_nmea_writer;

/* baud <= 0 selects 9600. */
void cs_nmea_writer_init(cs_nmea_writer *w, double baud);

/* Queues the n bytes of one sentence to start no earlier than t_s (after any bytes already
 * queued). Drops the whole sentence and returns -1 when it does not fit; 0 on success. */
int cs_nmea_writer_put(cs_nmea_writer *w, double t_s, const char *s, size_t n);

/* Moves to out (at most cap) the queued bytes whose transmission has started by t_s, in
 * order; returns how many. Feed them to cs_fw_uart_rx, which completes each byte one byte
 * time later, so the receiver sees the same 960 bytes/s pace. */
size_t cs_nmea_writer_pull(cs_nmea_writer *w, double t_s, uint8_t *out, size_t cap);

#endif
