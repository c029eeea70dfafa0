/* fwl_nmea: the NMEA writer's GGA / RMC are accepted by the firmware's own parser
 * (rec_nmea_parse, byte feed through rec_gps_feed_byte), round trip within the sentence
 * resolution: lat/lon 1e-5 arc-minute (+/- 2e-7 deg incl. the parser's rounding), altitude
 * 0.1 m (+/- 5 cm), speed 0.01 kn (+/- 1 cm/s), time 0.01 s. Line pacing 960 bytes/s. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "nmea_writer.h"
#include "rec_nmea.h"
#include "recovery.h"

static cs_nmea_fix mkfix(double lat, double lon, double alt, double spd)
{
    cs_nmea_fix f;
    memset(&f, 0, sizeof f);
    f.utc_s = 12 * 3600 + 34 * 60 + 56.78;
    f.quality = 1;
    f.sats = 9;
    f.hdop = 0.9;
    f.lat_deg = lat;
    f.lon_deg = lon;
    f.alt_msl_m = alt;
    f.geoid_m = 48.0;
    f.speed_mps = spd;
    f.course_deg = 123.4;
    f.day = 1;
    f.month = 6;
    f.year = 2024;
    return f;
}

static void check_roundtrip(double lat, double lon, double alt, double spd)
{
    cs_nmea_fix f = mkfix(lat, lon, alt, spd);
    char s[CS_NMEA_MAX_SENTENCE];
    rec_nmea_sentence out;
    size_t n = cs_nmea_gga(s, sizeof s, &f);
    assert_true(n > 0 && n <= 82);
    assert_int_equal(rec_nmea_parse(s, &out), REC_NMEA_GGA);
    assert_true(out.has_pos && out.has_alt);
    assert_true(fabs(out.lat_e7 * 1e-7 - lat) <= 2e-7);
    assert_true(fabs(out.lon_e7 * 1e-7 - lon) <= 2e-7);
    assert_true(fabs(out.alt_cm * 0.01 - alt) <= 0.05 + 1e-9);
    assert_int_equal(out.quality, 1);
    assert_int_equal(out.sats, 9);
    assert_int_equal(out.hdop_x10, 9);
    assert_int_equal(out.utc_ms, (uint32_t)((12 * 3600 + 34 * 60 + 56) * 1000 + 780));

    n = cs_nmea_rmc(s, sizeof s, &f);
    assert_true(n > 0 && n <= 82);
    assert_int_equal(rec_nmea_parse(s, &out), REC_NMEA_RMC);
    assert_true(out.rmc_valid && out.has_speed && out.has_pos);
    assert_true(fabs(out.lat_e7 * 1e-7 - lat) <= 2e-7);
    assert_true(fabs(out.lon_e7 * 1e-7 - lon) <= 2e-7);
    /* 0.01 kn = 0.51 cm/s resolution plus the parser's rounding to cm/s */
    assert_true(fabs(out.speed_cms - spd * 100.0) <= 1.0);
}

static void test_roundtrip(void **state)
{
    (void)state;
    check_roundtrip(47.3977419, 8.5455938, 488.3, 12.34);
    check_roundtrip(-33.8688197, 151.2092955, 58.0, 0.0);
    check_roundtrip(40.4167754, -3.7037902, 667.25, 25.0);
    check_roundtrip(-0.0000123, -179.9999999, -12.3, 3.21);
    check_roundtrip(89.9999, 179.9999, 8848.8, 99.0);
}

static void test_checksum_and_format(void **state)
{
    cs_nmea_fix f = mkfix(47.5, 8.25, 400.0, 5.0);
    char s[CS_NMEA_MAX_SENTENCE];
    rec_nmea_sentence out;
    size_t n = cs_nmea_gga(s, sizeof s, &f);
    unsigned sum;
    (void)state;
    assert_true(s[0] == '$' && s[n - 2] == '\r' && s[n - 1] == '\n');
    assert_int_equal(sscanf(strchr(s, '*') + 1, "%2X", &sum), 1);
    assert_int_equal(sum, cs_nmea_checksum(s));
    assert_true(strncmp(s, "$GPGGA,123456.78,4730.00000,N,00815.00000,E,1,09,0.9,400.0,M", 60) == 0);
    /* a corrupted byte is rejected by the firmware's checksum */
    s[20] = s[20] == '1' ? '2' : '1';
    assert_int_equal(rec_nmea_parse(s, &out), REC_NMEA_BAD_SUM);
    /* the classic reference sentence checksum */
    assert_int_equal(cs_nmea_checksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"), 0x47);
}

static void test_no_fix(void **state)
{
    cs_nmea_fix f = mkfix(47.5, 8.25, 400.0, 5.0);
    char s[CS_NMEA_MAX_SENTENCE];
    rec_nmea_sentence out;
    (void)state;
    f.quality = 0;
    f.sats = 0;
    f.hdop = 0;
    assert_true(cs_nmea_gga(s, sizeof s, &f) > 0);
    assert_int_equal(rec_nmea_parse(s, &out), REC_NMEA_GGA);
    assert_int_equal(out.quality, 0);
    assert_false(out.has_pos);
    assert_false(out.has_alt);
    assert_true(cs_nmea_rmc(s, sizeof s, &f) > 0);
    assert_int_equal(rec_nmea_parse(s, &out), REC_NMEA_RMC);
    assert_false(out.rmc_valid);
    assert_false(out.has_speed);
}

/* bytes through the paced writer into the firmware core: the fix is assembled */
static void test_paced_stream_into_firmware(void **state)
{
    static cs_nmea_writer w;
    static rec_state st;
    rec_params p;
    cs_nmea_fix f = mkfix(47.3977, 8.5456, 410.0, 6.0);
    char s[CS_NMEA_MAX_SENTENCE];
    uint8_t b[64];
    size_t n, total = 0, len;
    double t;
    (void)state;
    rec_params_default(&p);
    rec_init(&p, &st);
    cs_nmea_writer_init(&w, 9600);
    len = cs_nmea_gga(s, sizeof s, &f);
    assert_int_equal(cs_nmea_writer_put(&w, 1.0, s, len), 0);
    len += n = cs_nmea_rmc(s, sizeof s, &f);
    assert_int_equal(cs_nmea_writer_put(&w, 1.0, s, n), 0);
    assert_int_equal(cs_nmea_writer_pull(&w, 0.999, b, sizeof b), 0);
    /* 960 bytes/s: after 50 ms exactly 48 bytes have started (bytes 0..47 start at k/960) */
    for (t = 1.0; t <= 1.0 + 0.05 - 1e-6; t += 0.001) {
        size_t k;
        n = cs_nmea_writer_pull(&w, t, b, sizeof b);
        for (k = 0; k < n; k++)
            rec_gps_feed_byte(&st, b[k]);
        total += n;
    }
    assert_int_equal(total, 48);
    for (; t < 1.5; t += 0.001) {
        size_t k;
        n = cs_nmea_writer_pull(&w, t, b, sizeof b);
        for (k = 0; k < n; k++)
            rec_gps_feed_byte(&st, b[k]);
        total += n;
    }
    assert_int_equal(total, len);
    assert_int_equal(st.nmea.n_ok, 2);
    assert_int_equal(st.nmea.n_err, 0);
    assert_true(st.gps.new_fix && st.gps.new_speed);
    assert_int_equal(st.gps.alt_cm, 41000);
    assert_true(fabs(st.gps.speed_cms - 600.0) <= 1.0);
}

static void test_overrun_drops_whole_sentences(void **state)
{
    static cs_nmea_writer w;
    cs_nmea_fix f = mkfix(47.3977, 8.5456, 410.0, 6.0);
    char s[CS_NMEA_MAX_SENTENCE];
    size_t len = cs_nmea_gga(s, sizeof s, &f);
    int i, ok = 0;
    (void)state;
    cs_nmea_writer_init(&w, 9600);
    for (i = 0; i < 100; i++)
        ok += cs_nmea_writer_put(&w, 0.0, s, len) == 0;
    assert_int_equal(ok, CS_NMEA_QUEUE_CAP / len);
    assert_int_equal(w.dropped, 100 - ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip),
        cmocka_unit_test(test_checksum_and_format),
        cmocka_unit_test(test_no_fix),
        cmocka_unit_test(test_paced_stream_into_firmware),
        cmocka_unit_test(test_overrun_drops_whole_sentences),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
