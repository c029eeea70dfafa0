/* Boundaries and behaviours that the mutation run (scripts/mutate.sh, docs/MUTATION.md)
 * found unpinned by the rest of the firmware suite: each test here is named after the
 * mutants it kills (ids of scripts/mutants.txt). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fw_harness.h"
#include "rec_nmea.h"
#include "recovery.h"

#define T0 1000U

/* Armed by the input and flying (a push), GPS every period_ms from the start; then climb_m
 * at 10 m/s at 12 m/s ground speed. */
static void armed_flying_climb(fw_sim *s, uint32_t t0, uint32_t period_ms, double climb_m)
{
    double top;
    fw_sim_init(s, t0);
    s->gps_on = 1;
    s->gps_period_ms = period_ms;
    fw_sim_run(s, 13000);
    fw_sim_arm_by_throw(s);
    assert_int_equal(s->st.state, REC_ST_ARMED);
    assert_int_equal(s->st.flying, 1);
    top = s->alt_m + climb_m;
    while (s->alt_m < top - 1e-9) {
        s->alt_m = s->alt_m + 10.0 * period_ms / 1000.0 < top ? s->alt_m + 10.0 * period_ms / 1000.0
                                                               : top;
        fw_sim_run(s, period_ms);
    }
    fw_sim_run(s, 2000);
}

static void armed_flying(fw_sim *s, uint32_t t0, uint32_t period_ms)
{
    armed_flying_climb(s, t0, period_ms, 50.0);
}

/* R67 R68 R69: a good fix at exactly gps_min_sats and gps_max_hdop_x10; quality 6 is not. */
static void test_good_fix_bounds(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.gps_on = 1;
    s.sats = 5;
    s.hdop = 5.0;
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.gps.ever_fix, 1);
    fw_sim_init(&s, T0);
    s.gps_on = 1;
    s.quality = 6;
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.gps.ever_fix, 0);
}

/* R54 R55: a pulse at exactly rc_min_us is valid; rc_fs_us - 25 is failsafe, - 26 is not. */
static void test_rc_bounds(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.rc_us = 800;
    fw_sim_run(&s, 3000);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_RC_FAILSAFE), 0);
    s.rc_us = 799;
    fw_sim_run(&s, 100);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_RC_FAILSAFE), 1);
    fw_sim_init(&s, T0);
    s.p.rc_fs_us = 900;
    fw_sim_reinit(&s);
    s.rc_us = 874;
    fw_sim_run(&s, 3000);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_RC_FAILSAFE), 0);
    s.rc_us = 875;
    fw_sim_run(&s, 100);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_RC_FAILSAFE), 1);
}

/* R39: a first fix exactly home_late_ms after power-on still gives home (home_late). */
static void test_home_late_bound(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_run_until(&s, REC_ST_DISARMED, 3000);
    s.in.arm_in = 1;
    fw_sim_run(&s, 400);
    s.acc_g[2] = 1.5;
    fw_sim_run(&s, 300);
    s.acc_g[2] = 1.0;
    assert_int_equal(s.st.flying, 1);
    while (s.in.now_ms != T0 + 10000U) fw_sim_step(&s);
    s.gps_on = 1;
    s.gps_next_ms = s.in.now_ms;
    fw_sim_run(&s, 500);
    assert_int_equal(s.st.first_fix_ms - s.st.boot_ms, 10000);
    assert_int_equal(s.st.fence_off, 0);
    assert_int_equal(s.st.home_set, 1);
}

/* R43: at exactly alt_min_m over the ground reference a trigger is not held. */
static void test_alt_min_bound(void **u)
{
    fw_sim s;
    int i;
    (void)u;
    armed_flying_climb(&s, T0, 200, 0.0);
    s.p.sink_rate_cms = 0;
    s.speed_mps = 12.0;
    for (i = 0; i < 5; i++) { /* to exactly 10.0 m over the reference, at 10 m/s */
        s.alt_m = s.st.ground_alt_cm / 100.0 + 10.0 * (i + 1) / 5.0;
        fw_sim_run(&s, 200);
    }
    fw_sim_run(&s, 2000);
    assert_int_equal(s.st.gps.alt_cm - s.st.ground_alt_cm, 1000);
    s.acc_g[2] = 0.0;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(s.st.first_cause, REC_CAUSE_FREEFALL);
}

/* GPS take-off (arm_source 1) over a settled ground reference, then speed_mps and alt_m. */
static void gps_mode(fw_sim *s)
{
    fw_sim_init(s, T0);
    s->p.arm_source = 1;
    fw_sim_reinit(s);
    s->gps_on = 1;
    fw_sim_run(s, 13000);
    assert_int_equal(s->st.ground_set, 1);
}

/* R60 R65 R66: GPS take-off at exactly arm_speed_cms and exactly arm_alt_cm arms; a climb
 * above arm_alt_cm that drops back to half of it does not. */
static void test_gps_takeoff_bounds(void **u)
{
    fw_sim s;
    double gnd;
    int i;
    (void)u;
    gps_mode(&s);
    gnd = s.st.ground_alt_cm / 100.0;
    s.speed_mps = 4.0;
    for (i = 1; i <= 5; i++) {
        s.alt_m = gnd + 2.0 * i;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.gps.speed_cms, 400);
    assert_int_equal(s.st.gps.alt_cm - s.st.ground_alt_cm, 1000);
    fw_sim_run(&s, 4000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    gps_mode(&s);
    gnd = s.st.ground_alt_cm / 100.0;
    s.speed_mps = 6.0;
    for (i = 1; i <= 6; i++) {
        s.alt_m = gnd + 2.0 * i;
        fw_sim_run(&s, 1000);
        if (i == 6) break;
    }
    s.alt_m = gnd + 5.0; /* back to half of arm_alt_cm before the 3 s cue */
    fw_sim_run(&s, 10000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* R72 R73: a box moving at exactly arm_speed_cms / 2 holds the reference (no settle); a
 * step down of more than arm_alt_cm / 2 during the settle restarts it. */
static void test_ground_settle_bounds(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.gps_on = 1;
    s.speed_mps = 2.0;
    fw_sim_run(&s, 15000);
    assert_int_equal(s.st.gps.speed_cms, 200);
    assert_int_equal(s.st.ground_set, 0);
    fw_sim_init(&s, T0);
    s.gps_on = 1;
    fw_sim_run(&s, 8000);
    s.alt_m -= 6.0; /* more than arm_alt_cm / 2 down: the 10 s settle restarts */
    fw_sim_run(&s, 6000);
    assert_int_equal(s.st.ground_set, 0);
    fw_sim_run(&s, 6000);
    assert_int_equal(s.st.ground_set, 1);
}

/* R74 R75: on the ground at exactly land_speed_cms it still flies; with the arming input
 * released, low speed and a steady altitude but the acceleration off rest, it still flies. */
static void test_landing_bounds(void **u)
{
    fw_sim s;
    (void)u;
    armed_flying(&s, T0, 1000);
    s.speed_mps = 1.5;
    fw_sim_run(&s, 30000);
    assert_int_equal(s.st.gps.speed_cms, 150);
    assert_int_equal(s.st.flying, 1);
    armed_flying(&s, T0, 1000);
    s.in.arm_in = 0;
    s.speed_mps = 0.0;
    s.acc_g[2] = 1.3;
    fw_sim_run(&s, 30000);
    assert_int_equal(s.st.flying, 1);
}

/* R78: a sensor stuck at 0 g on every axis fails the self-test. */
static void test_selftest_zero_g(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_boot_acc(&s, T0, 512, 512, 512);
    assert_true(s.st.faults & REC_FAULT_ACC);
}

/* R95: power-on together with brown-out is a power-on: nothing restored. */
static void test_power_and_brownout(void **u)
{
    fw_sim s;
    rec_keep k;
    (void)u;
    armed_flying(&s, T0, 1000);
    rec_keep_save(&s.st, &k);
    assert_int_equal(fw_sim_restore(&s, &k, 0, REC_RST_POWER | REC_RST_BROWNOUT, 0), 0);
    assert_int_equal(s.st.state, REC_ST_BOOT);
}

/* R107 R113: an input dropout shorter than arm_in_ms does not disarm; a one-loop jolt armed on
 * the ground does not make it fly. */
static void test_input_and_jolt(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_run(&s, 2000);
    s.in.arm_in = 1;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.in.arm_in = 0;
    fw_sim_run(&s, 100);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.in.arm_in = 1;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_DISARM_INPUT), 0);
    s.acc_g[2] = 2.0; /* one loop: the 160 ms low-pass is off rest for 40 ms < arm_acc_ms */
    fw_sim_step(&s);
    s.acc_g[2] = 1.0;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.flying, 0);
}

/* R111 R25: at 1 Hz the sink trigger needs three consecutive fixes (2 s from the first hit,
 * more than the 1.5 s persistence); a sink whose fixes go stale before the persistence ends
 * (gps_stale_ms 500 at 5 Hz) does not fire. */
static void test_sink_hits_and_stale(void **u)
{
    fw_sim s;
    uint32_t first = 0, t0;
    double a0;
    (void)u;
    armed_flying(&s, T0, 1000);
    s.speed_mps = 12.0;
    for (a0 = s.alt_m; s.alt_m < a0 + 50.0;) { /* 100 m up: below the 120 m ceiling */
        s.alt_m += 5.0;
        fw_sim_run(&s, 1000);
    }
    fw_sim_run(&s, 10000);
    s.p.tumble_rate_dps = 0;
    t0 = s.in.now_ms;
    a0 = s.alt_m;
    while (s.st.state == REC_ST_ARMED && s.in.now_ms - t0 < 15000U) {
        s.alt_m = a0 - 10.0 * (s.in.now_ms - t0) / 1000.0;
        fw_sim_step(&s);
        if (!first && s.st.sink_hits) first = s.in.now_ms;
    }
    assert_int_equal(s.st.first_cause, REC_CAUSE_SINK);
    assert_true(first != 0);
    assert_true(fw_cause_time(&s.st, REC_CAUSE_SINK) - first >= 1980U);
    /* stale before the persistence */
    armed_flying(&s, T0, 200);
    s.p.gps_stale_ms = 500;
    s.p.tumble_rate_dps = 0;
    s.speed_mps = 12.0;
    for (a0 = s.alt_m; s.alt_m < a0 + 50.0;) {
        s.alt_m += 1.0;
        fw_sim_run(&s, 200);
    }
    fw_sim_run(&s, 5000);
    t0 = s.in.now_ms;
    a0 = s.alt_m;
    while (s.st.sink_hits < 3 && s.in.now_ms - t0 < 15000U) {
        s.alt_m = a0 - 14.0 * (s.in.now_ms - t0) / 1000.0;
        fw_sim_step(&s);
    }
    assert_true(s.st.sink_hits >= 3);
    s.gps_on = 0;
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* R30: a weak vector (0.2 g, below tumble_min_mg) turning at 360 deg/s is no tumble. */
static void test_weak_vector_no_tumble(void **u)
{
    fw_sim s;
    double t;
    (void)u;
    armed_flying(&s, T0, 200);
    s.p.ff_thresh_mg = 0; /* free fall would take it */
    s.p.sink_rate_cms = 0;
    for (t = 0; t < 3.0; t += 0.02) {
        s.acc_g[0] = 0.2 * sin(2 * 3.14159265 * t);
        s.acc_g[2] = 0.2 * cos(2 * 3.14159265 * t);
        fw_sim_step(&s);
    }
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* R4 R6: the motor-cut delay and the GPS-loss timeout across the 2^32 ms wrap. */
static void test_wrap_delays(void **u)
{
    fw_sim s;
    uint32_t cut, dep, last;
    (void)u;
    armed_flying(&s, 0xFFFFFFFFUL - 40000UL, 1000);
    while (s.in.now_ms < 0xFFFFFFFFUL - 800UL) fw_sim_step(&s);
    s.rc_us = 2000;
    fw_sim_run_until(&s, REC_ST_DEPLOY, 3000);
    cut = fw_cause_time(&s.st, REC_CAUSE_OPERATOR);
    assert_true(cut > 0xFFFFFFFFUL - 1000UL); /* cut before the wrap, deploy after it */
    dep = s.st.state_since_ms;
    assert_true(dep < 1000U);
    assert_int_equal((uint32_t)(dep - cut), 500);
    /* GPS lost 2 s before the wrap: gps_lost 10 s after the last fix, not at once */
    armed_flying(&s, 0xFFFFFFFFUL - 40000UL, 1000);
    while (s.in.now_ms < 0xFFFFFFFFUL - 2000UL) fw_sim_step(&s);
    s.gps_on = 0;
    last = s.st.last_fix_ms;
    fw_sim_run(&s, 15000);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_GPS_LOST), 1);
    assert_in_range((uint32_t)(fw_cause_time(&s.st, REC_CAUSE_GPS_LOST) - last), 10000, 10020);
}

/* One good fix injected straight into the core's GPS state (no NMEA), dlat_e7 north of the
 * start point, at speed_cms, once per second of the loop clock. */
static void inject_fix(fw_sim *s, int32_t lat_e7, int32_t lon_e7, uint16_t speed_cms)
{
    s->st.gps.lat_e7 = lat_e7;
    s->st.gps.lon_e7 = lon_e7;
    s->st.gps.alt_cm = 60000;
    s->st.gps.speed_cms = speed_cms;
    s->st.gps.hdop_x10 = 9;
    s->st.gps.quality = 1;
    s->st.gps.sats = 8;
    s->st.gps.has_pos_alt = 1;
    s->st.gps.utc_ms = s->in.now_ms;
    s->st.gps.new_fix = 1;
}

/* R35: the geofence condition clears at exactly radius - hysteresis (290 m): a breach, then
 * one fix at 290 m, then the breach again restarts the 2 s persistence. */
static void test_geofence_hysteresis_bound(void **u)
{
    fw_sim s;
    const int32_t lat0 = 481173000, lon0 = 115166667;
    int32_t d290 = 0, d305 = 0, d;
    uint32_t again = 0;
    int k;
    (void)u;
    for (d = 20000; d < 40000 && (!d290 || !d305); d++) {
        uint32_t m = rec_haversine_m(lat0, lon0, lat0 + d, lon0);
        if (m == 290 && !d290) d290 = d;
        if (m == 305 && !d305) d305 = d;
    }
    assert_true(d290 && d305);
    fw_sim_init(&s, T0);
    for (k = 0; k < 700; k++) { /* 14 s at rest: ground reference and home settle */
        if (k % 50 == 0) inject_fix(&s, lat0, lon0, 0);
        fw_sim_step(&s);
    }
    assert_int_equal(s.st.home_set, 1);
    s.in.arm_in = 1;
    fw_sim_run(&s, 400);
    s.acc_g[2] = 1.5;
    fw_sim_run(&s, 300);
    s.acc_g[2] = 1.0;
    assert_int_equal(s.st.flying, 1);
    s.p.alt_min_m = 0;
    for (k = 0; k < 250; k++) { /* fixes at 0.2 s: 305 m for 1 s, 290 m once, 305 m again */
        int32_t dd = k < 50 ? d305 : k < 60 ? d290 : d305;
        if (k % 10 == 0) inject_fix(&s, lat0 + dd, lon0, 1200);
        if (k == 60) again = s.in.now_ms;
        fw_sim_step(&s);
        if (s.st.state != REC_ST_ARMED) break;
    }
    assert_int_equal(s.st.first_cause, REC_CAUSE_GEOFENCE);
    assert_true(fw_cause_time(&s.st, REC_CAUSE_GEOFENCE) - again >= 1980U);
}

/* P4 P5 P6 P10: the exact combination codes at their bounds, and the EEPROM checksum covers
 * the last parameter. */
static void test_param_bounds(void **u)
{
    rec_params p, q;
    rec_ee_header h;
    uint16_t sum;
    (void)u;
    rec_params_default(&p);
    p.rc_max_us = 2050;
    p.op_thresh_us = 2050; /* = rc_max_us */
    assert_int_equal(rec_params_validate(&p), REC_PV_OP_ABOVE_RC);
    rec_params_default(&p);
    p.rc_min_us = 950;
    p.op_hyst_us = 50;
    p.op_thresh_us = 1000; /* = rc_min_us + op_hyst_us: passes that check, fails the band */
    assert_int_equal(rec_params_validate(&p), REC_PV_OP_BAND);
    rec_params_default(&p);
    p.geo_hyst_m = p.geo_radius_m; /* equal is allowed */
    assert_int_equal(rec_params_validate(&p), REC_PV_OK);
    rec_params_default(&p);
    rec_params_to_ee(&p, &h, &sum);
    q = p;
    q.servo_travel_ms = (uint16_t)(q.servo_travel_ms + 1U);
    assert_int_equal(rec_params_from_ee(&q, &h, sum), REC_EE_SUM_BAD);
}

/* G4 G5: 2500 mV is one cell; AVcc 5500 mV is plausible, 5501 mV is not. */
static void test_geo_bounds(void **u)
{
    rec_params p;
    (void)u;
    assert_int_equal(rec_cells_for_mv(2500), 1);
    assert_int_equal(rec_cells_for_mv(2499), 0);
    rec_params_default(&p);
    p.bandgap_mv = 1101; /* 1101 * 1024 / 205 = 5500 */
    assert_int_equal(rec_vref_mv(&p, 205), 5500);
    p.bandgap_mv = 1010; /* 1010 * 1024 / 188 = 5501 */
    assert_int_equal(rec_vref_mv(&p, 188), p.adc_vref_mv);
}

/* N5 N6 N8 N10: a DEL byte in a body, minutes 60, hour 24 and fix quality 10 are malformed. */
static void test_nmea_bounds(void **u)
{
    static const char *const bad[] = {
        "GPGGA,123519.00,4807.03800,N,01131.00000,E,1,08,0.9,545.4,M,46.9,M,,\x7f",
        "GPGGA,123519.00,4860.00000,N,01131.00000,E,1,08,0.9,545.4,M,46.9,M,,",
        "GPGGA,243519.00,4807.03800,N,01131.00000,E,1,08,0.9,545.4,M,46.9,M,,",
        "GPGGA,123519.00,4807.03800,N,01131.00000,E,10,08,0.9,545.4,M,46.9,M,,",
    };
    char line[160];
    rec_nmea_sentence s;
    size_t i;
    (void)u;
    fw_nmea_make(line, sizeof line,
                 "GPGGA,123519.00,4807.03800,N,01131.00000,E,9,08,0.9,545.4,M,46.9,M,,");
    assert_int_equal(rec_nmea_parse(line, &s), REC_NMEA_GGA);
    fw_nmea_make(line, sizeof line,
                 "GPGGA,235959.99,4859.99999,N,01131.00000,E,1,08,0.9,545.4,M,46.9,M,,");
    assert_int_equal(rec_nmea_parse(line, &s), REC_NMEA_GGA);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        fw_nmea_make(line, sizeof line, bad[i]);
        assert_int_equal(rec_nmea_parse(line, &s), REC_NMEA_MALFORMED);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_fix_bounds),     cmocka_unit_test(test_rc_bounds),
        cmocka_unit_test(test_home_late_bound),     cmocka_unit_test(test_alt_min_bound),
        cmocka_unit_test(test_gps_takeoff_bounds),  cmocka_unit_test(test_ground_settle_bounds),
        cmocka_unit_test(test_landing_bounds),      cmocka_unit_test(test_selftest_zero_g),
        cmocka_unit_test(test_power_and_brownout),  cmocka_unit_test(test_input_and_jolt),
        cmocka_unit_test(test_sink_hits_and_stale), cmocka_unit_test(test_weak_vector_no_tumble),
        cmocka_unit_test(test_wrap_delays),         cmocka_unit_test(test_param_bounds),
        cmocka_unit_test(test_geo_bounds),          cmocka_unit_test(test_nmea_bounds),
        cmocka_unit_test(test_geofence_hysteresis_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
