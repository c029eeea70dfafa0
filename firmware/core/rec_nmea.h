/* NMEA 0183 parser (GGA, RMC): fed one byte at a time, checksum verified, no allocation.
 * Portable C11, fixed-width integers (AVR int is 16 bits). */
#ifndef REC_NMEA_H
#define REC_NMEA_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Longest accepted sentence body between '$' and '*' (NMEA 0183: 82 chars incl. $*hh\r\n). */
#define REC_NMEA_MAX_BODY 79

/* What a completed byte sequence turned out to be (return of rec_nmea_feed). */
typedef enum {
    REC_NMEA_NONE = 0,      /* sentence not complete yet (or idle bytes between sentences) */
    REC_NMEA_GGA = 1,       /* valid GGA: fix fields in the output sentence */
    REC_NMEA_RMC = 2,       /* valid RMC: status, position and speed in the output sentence */
    REC_NMEA_IGNORED = 3,   /* checksum good but another sentence type or talker */
    REC_NMEA_BAD_SUM = 4,   /* checksum mismatch or missing / non-hex checksum */
    REC_NMEA_MALFORMED = 5, /* fields unparsable, or a control byte inside the sentence */
    REC_NMEA_OVERLONG = 6   /* body longer than REC_NMEA_MAX_BODY */
} rec_nmea_result;

/* One decoded sentence; fields not carried by the sentence type are left 0. */
typedef struct {
    uint8_t type;    /* REC_NMEA_GGA or REC_NMEA_RMC */
    uint8_t has_pos; /* 1 if latitude and longitude fields were present */
    int32_t lat_e7;  /* latitude, 1e-7 degree, north positive */
    int32_t lon_e7;  /* longitude, 1e-7 degree, east positive */
    uint32_t utc_ms; /* UTC time of day, ms (hhmmss.sss field) */
    /* GGA */
    uint8_t quality;   /* GGA fix quality: 0 invalid, 1 GPS, 2 DGPS, ... */
    uint8_t sats;      /* GGA number of satellites in use */
    uint16_t hdop_x10; /* GGA HDOP x10 (999 if empty) */
    uint8_t has_alt;   /* 1 if the GGA altitude field was present */
    int32_t alt_cm;    /* GGA altitude above mean sea level, cm */
    /* RMC */
    uint8_t rmc_valid;  /* RMC status 'A' */
    uint8_t has_speed;  /* 1 if the RMC speed field was present */
    uint16_t speed_cms; /* RMC speed over ground, cm/s (from knots, x 0.514444) */
} rec_nmea_sentence;

/* Caller-owned parser state (about 90 bytes). Zero it or call rec_nmea_init. */
typedef struct {
    char body[REC_NMEA_MAX_BODY + 1]; /* bytes between '$' and '*' */
    uint8_t len;                      /* bytes in body */
    uint8_t phase;                    /* internal: 0 idle, 1 body, 2 checksum hi, 3 checksum lo */
    uint8_t sum;                      /* running XOR of body bytes */
    uint8_t rx_sum;                   /* received checksum (high nibble) */
    uint16_t n_ok;                    /* sentences decoded (GGA or RMC), saturating */
    uint16_t n_err;                   /* sentences rejected (bad sum, malformed, over-long) */
} rec_nmea;

/* Resets the parser to idle and clears its counters. */
void rec_nmea_init(rec_nmea *p);

/* Feeds one received byte; returns a rec_nmea_result. On REC_NMEA_GGA / REC_NMEA_RMC the
 * decoded sentence is written to *out (otherwise *out is untouched). ISR-safe: bounded time,
 * no allocation; a '$' always restarts, so garbage never blocks the next good sentence. */
rec_nmea_result rec_nmea_feed(rec_nmea *p, uint8_t c, rec_nmea_sentence *out);

/* Convenience for tests and tools: parses one NUL-terminated sentence ("$...*hh", CR/LF
 * optional) with a fresh parser; returns the result of its last completed sentence. */
rec_nmea_result rec_nmea_parse(const char *sentence, rec_nmea_sentence *out);

#ifdef __cplusplus
}
#endif

#endif
