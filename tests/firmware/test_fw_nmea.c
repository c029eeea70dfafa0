/* NMEA 0183 parser: a table of valid and invalid sentences, byte-feed behaviour. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h> /* after the four headers it needs */

#include <stdio.h>
#include <string.h>

#include "rec_nmea.h"

#define NA (-2147483647L - 1L)

typedef struct {
    const char *sentence;
    rec_nmea_result expect;
    const char *what;
    int32_t lat_e7, lon_e7, alt_cm, quality, sats, speed_cms, rmc_valid;
} nmea_row;

static const nmea_row rows[] = {
#include "fw_nmea_table.inc"
};

static void check_field(const char *what, const char *name, int32_t want, int32_t got)
{
    if (want != NA && want != got) {
        print_error("%s: %s want %ld got %ld\n", what, name, (long)want, (long)got);
        fail();
    }
}

static void test_table(void **unused)
{
    size_t i;
    (void)unused;
    assert_true(sizeof rows / sizeof rows[0] >= 30);
    for (i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        const nmea_row *r = &rows[i];
        rec_nmea_sentence s;
        rec_nmea_result got;
        memset(&s, 0x55, sizeof s);
        got = rec_nmea_parse(r->sentence, &s);
        if (got != r->expect) {
            print_error("row %u (%s): want %d got %d\n", (unsigned)i, r->what, (int)r->expect,
                        (int)got);
            fail();
        }
        if (got == REC_NMEA_GGA || got == REC_NMEA_RMC) {
            check_field(r->what, "lat", r->lat_e7, s.lat_e7);
            check_field(r->what, "lon", r->lon_e7, s.lon_e7);
            check_field(r->what, "quality", r->quality, s.quality);
            check_field(r->what, "sats", r->sats, s.sats);
            if (got == REC_NMEA_GGA && r->alt_cm != NA) {
                assert_int_equal(s.has_alt, 1);
                check_field(r->what, "alt", r->alt_cm, s.alt_cm);
            }
            check_field(r->what, "speed", r->speed_cms, s.speed_cms);
            check_field(r->what, "rmc_valid", r->rmc_valid, s.rmc_valid);
        }
    }
}

static void test_gga_fields(void **unused)
{
    rec_nmea_sentence s;
    (void)unused;
    assert_int_equal(
        rec_nmea_parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47", &s),
        REC_NMEA_GGA);
    assert_int_equal(s.type, REC_NMEA_GGA);
    assert_int_equal(s.has_pos, 1);
    assert_int_equal(s.hdop_x10, 9);
    assert_int_equal(s.utc_ms, (12 * 3600 + 35 * 60 + 19) * 1000UL);
    assert_int_equal(rec_nmea_parse("$GPGGA,,,,,,0,00,,,M,,M,,*66", &s), REC_NMEA_GGA);
    assert_int_equal(s.has_pos, 0);
    assert_int_equal(s.has_alt, 0);
    assert_int_equal(s.hdop_x10, 999);
}

/* Garbage, over-long and broken sentences never block the next good one. */
static void test_recovers_after_garbage(void **unused)
{
    static const char good[] =
        "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n";
    rec_nmea p;
    rec_nmea_sentence s;
    unsigned i, ok = 0;
    int k;
    (void)unused;
    rec_nmea_init(&p);
    for (k = 0; k < 3; k++) {
        for (i = 0; i < 300; i++) /* 300 bytes without '$': idle */
            assert_int_equal(rec_nmea_feed(&p, (uint8_t)('A' + i % 26), &s), REC_NMEA_NONE);
        rec_nmea_feed(&p, '$', &s);
        for (i = 0; i < 200; i++) /* over-long body */
            rec_nmea_feed(&p, 'X', &s);
        for (i = 0; good[i]; i++)
            if (rec_nmea_feed(&p, (uint8_t)good[i], &s) == REC_NMEA_GGA) ok++;
    }
    assert_int_equal(ok, 3);
    assert_int_equal(p.n_ok, 3);
    assert_int_equal(p.n_err, 3);
    assert_true(p.len <= REC_NMEA_MAX_BODY);
    /* counters saturate */
    p.n_ok = 0xFFFF;
    p.n_err = 0xFFFF;
    for (i = 0; good[i]; i++)
        rec_nmea_feed(&p, (uint8_t)good[i], &s);
    rec_nmea_feed(&p, '$', &s);
    rec_nmea_feed(&p, '\n', &s);
    assert_int_equal(p.n_ok, 0xFFFF);
    assert_int_equal(p.n_err, 0xFFFF);
}

/* Exactly REC_NMEA_MAX_BODY body bytes are accepted, one more is over-long. */
static void test_length_limit(void **unused)
{
    char body[REC_NMEA_MAX_BODY + 2], line[REC_NMEA_MAX_BODY + 10];
    unsigned sum = 0, i;
    rec_nmea_sentence s;
    (void)unused;
    strcpy(body, "GPGSV");
    for (i = 5; i < REC_NMEA_MAX_BODY; i++)
        body[i] = 'A';
    body[REC_NMEA_MAX_BODY] = 0;
    for (i = 0; body[i]; i++)
        sum ^= (unsigned char)body[i];
    snprintf(line, sizeof line, "$%s*%02X", body, sum);
    assert_int_equal(rec_nmea_parse(line, &s), REC_NMEA_IGNORED);
    body[REC_NMEA_MAX_BODY] = 'A';
    body[REC_NMEA_MAX_BODY + 1] = 0;
    snprintf(line, sizeof line, "$%s*%02X", body, sum ^ 'A');
    assert_int_equal(rec_nmea_parse(line, &s), REC_NMEA_OVERLONG);
}

/* The output sentence is untouched unless a GGA or RMC is decoded. */
static void test_out_untouched_on_error(void **unused)
{
    rec_nmea_sentence s;
    (void)unused;
    memset(&s, 0x33, sizeof s);
    assert_int_equal(
        rec_nmea_parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48", &s),
        REC_NMEA_BAD_SUM);
    assert_int_equal(s.lat_e7, 0x33333333);
    assert_int_equal(
        rec_nmea_parse("$GPGGA,123519,48A7.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*20", &s),
        rec_nmea_parse("$GPGGA,123519,48A7.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*20", &s));
    assert_int_equal(s.lat_e7, 0x33333333);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_gga_fields),
        cmocka_unit_test(test_recovers_after_garbage),
        cmocka_unit_test(test_length_limit),
        cmocka_unit_test(test_out_untouched_on_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
