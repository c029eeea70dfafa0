/* Each trigger at, just below and just above its threshold and its persistence; hysteresis;
 * timer wrap at 2^32 ms; the deployment order relay -> delay -> servo. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h> /* after the four headers it needs */

#include <math.h>
#include <string.h>

#include "fw_harness.h"

#define T0 100000UL

/* A sim booted and armed by a throw, with exact ADC control, filter off. */
static void armed_sim(fw_sim *s, uint32_t t0)
{
    fw_sim_init(s, t0);
    s->p.batt_filter_shift = 0;
    fw_sim_reinit(s);
    fw_sim_arm_by_throw(s);
    assert_int_equal(s->st.state, REC_ST_ARMED);
}

static uint32_t trigger_time(const fw_sim *s)
{
    rec_event ev;
    assert_true(fw_find_event(&s->st, REC_ST_TRIGGERED, &ev) >= 0);
    return ev.time_ms;
}

/* --- battery: 9900 mV == count 507 with the default 4:1 divider and 5 V reference --- */

static void test_batt_conversion(void **u)
{
    rec_params p;
    (void)u;
    rec_params_default(&p);
    assert_int_equal(rec_batt_mv(&p, 506), 9880);
    assert_int_equal(rec_batt_mv(&p, 507), 9900);
    assert_int_equal(rec_batt_mv(&p, 508), 9920);
    assert_int_equal(rec_batt_mv(&p, 1023), 19980);
    assert_int_equal(rec_batt_mv(&p, 0), 0);
    p.batt_div_milli = 20000;
    p.adc_vref_mv = 5500;
    assert_int_equal(rec_batt_mv(&p, 1023), 65535); /* saturates */
}

/* Holds the battery count for `ms` (inclusive of both ends), then returns to 12 V. */
static void batt_for(fw_sim *s, int count, uint32_t ms)
{
    s->adc_force[0] = count;
    fw_sim_run(s, ms + REC_LOOP_MS);
    s->adc_force[0] = -1;
}

static void test_batt_threshold(void **u)
{
    fw_sim s;
    uint32_t start;
    (void)u;
    /* at the threshold: no trigger */
    armed_sim(&s, T0);
    batt_for(&s, 507, 10000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* just above */
    armed_sim(&s, T0);
    batt_for(&s, 508, 10000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* just below: fires exactly batt_persist_ms after the first low sample */
    armed_sim(&s, T0);
    start = s.in.now_ms;
    batt_for(&s, 506, 3000);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 3000);
    assert_string_equal(rec_trigger_name(&s.st), "battery");
}

static void test_batt_persistence(void **u)
{
    fw_sim s;
    (void)u;
    /* low for persist - one loop: no trigger */
    armed_sim(&s, T0);
    batt_for(&s, 400, 3000 - REC_LOOP_MS);
    fw_sim_run(&s, 5000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* low for exactly persist: trigger */
    armed_sim(&s, T0);
    batt_for(&s, 400, 3000);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
}

static void test_batt_hysteresis(void **u)
{
    fw_sim s;
    uint32_t start;
    (void)u;
    /* low 2 s, then 10.0 V (between cut 9.9 and cut + hyst 10.2): timer keeps running */
    armed_sim(&s, T0);
    start = s.in.now_ms;
    s.adc_force[0] = 500;
    fw_sim_run(&s, 2000);
    s.adc_force[0] = 512; /* 10.0 V */
    fw_sim_run(&s, 1100);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 3000);
    /* low 2 s, one sample at cut + hyst (10.2 V = 522 counts -> 10200 mV) resets the timer */
    armed_sim(&s, T0);
    s.adc_force[0] = 500;
    fw_sim_run(&s, 2000);
    s.adc_force[0] = 523;
    assert_true(rec_batt_mv(&s.p, 523) >= 10200);
    fw_sim_run(&s, REC_LOOP_MS);
    s.adc_force[0] = 500;
    fw_sim_run(&s, 2000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    fw_sim_run(&s, 1100);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
}

/* The IIR filter delays but does not prevent the battery trigger; it smooths ADC noise. */
static void test_batt_filter(void **u)
{
    fw_sim s;
    uint32_t start;
    int i;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_arm_by_throw(&s);
    start = s.in.now_ms;
    s.adc_force[0] = 480; /* 9.37 V */
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.state, REC_ST_ARMED); /* filter lag: not yet */
    fw_sim_run(&s, 500);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_true(trigger_time(&s) > start + 3000 && trigger_time(&s) < start + 3400);
    /* +-30 counts of noise around 11 V never trips */
    fw_sim_init(&s, T0);
    fw_sim_arm_by_throw(&s);
    for (i = 0; i < 3000; i++) {
        s.adc_force[0] = 563 + ((i * 7919) % 61) - 30;
        fw_sim_step(&s);
    }
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* --- free fall: |a| < 300 mg for sqrt(2h/g); exact thresholds use 100 counts/g --- */

static void ff_sim(fw_sim *s, uint16_t height_cm)
{
    fw_sim_init(s, T0);
    s->p.acc_cpg_x10 = 1000; /* 10 mg per count */
    s->p.ff_height_cm = height_cm;
    fw_sim_reinit(s);
    s->adc_force[1] = 512;
    s->adc_force[2] = 512;
    s->adc_force[3] = 612; /* 1 g */
    fw_sim_run_until(s, REC_ST_DISARMED, 5000);
    s->in.arm_in = 1; /* the autopilot arms */
    assert_true(fw_sim_run_until(s, REC_ST_ARMED, 500));
    s->adc_force[3] = 812; /* 3 g launch: flying */
    fw_sim_run(s, 100);
    fw_sim_gps_confirm(s);
    s->adc_force[3] = 612;
    fw_sim_run(s, 1000); /* past the launch hold-off */
}

static void ff_for(fw_sim *s, int dz_counts, uint32_t ms)
{
    s->adc_force[3] = 512 + dz_counts;
    fw_sim_run(s, ms + REC_LOOP_MS);
    s->adc_force[3] = 612;
}

static void test_freefall_time(void **u)
{
    (void)u;
    assert_int_equal(rec_freefall_ms(100), 452); /* 1 m: 0.45 s (paper) */
    assert_int_equal(rec_freefall_ms(150), 553);
    assert_int_equal(rec_freefall_ms(154), 560);
    assert_int_equal(rec_freefall_ms(200), 639); /* 2 m: 0.64 s */
    assert_int_equal(rec_freefall_ms(2000), 2020);
}

static void test_freefall_threshold(void **u)
{
    fw_sim s;
    uint32_t start;
    (void)u;
    ff_sim(&s, 154);      /* persistence 560 ms */
    ff_for(&s, 30, 2000); /* exactly 300 mg: not below */
    assert_int_equal(s.st.state, REC_ST_ARMED);
    ff_sim(&s, 154);
    ff_for(&s, 31, 2000); /* just above */
    assert_int_equal(s.st.state, REC_ST_ARMED);
    ff_sim(&s, 154);
    start = s.in.now_ms;
    ff_for(&s, 29, 560); /* just below for exactly the persistence */
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 560);
    assert_string_equal(rec_trigger_name(&s.st), "freefall");
    ff_sim(&s, 154);
    ff_for(&s, 0, 560 - REC_LOOP_MS); /* 0 g, one loop short */
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

static void test_freefall_hysteresis(void **u)
{
    fw_sim s;
    uint32_t start;
    (void)u;
    /* 0 g, then 350 mg (inside the 300..400 mg band): still falling */
    ff_sim(&s, 154);
    start = s.in.now_ms;
    s.adc_force[3] = 512;
    fw_sim_run(&s, 300);
    s.adc_force[3] = 547;
    fw_sim_run(&s, 400);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 560);
    /* 0 g, one sample at 400 mg clears it */
    ff_sim(&s, 154);
    s.adc_force[3] = 512;
    fw_sim_run(&s, 300);
    s.adc_force[3] = 552;
    fw_sim_run(&s, REC_LOOP_MS);
    s.adc_force[3] = 512;
    fw_sim_run(&s, 500);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    fw_sim_run(&s, 100);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
}

static void test_freefall_3d(void **u)
{
    fw_sim s;
    (void)u;
    /* |a| from three axes: 0.2 g on each = 0.35 g > 0.3 g: no free fall */
    ff_sim(&s, 154);
    s.adc_force[1] = 532;
    s.adc_force[2] = 532;
    ff_for(&s, 20, 2000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* 0.15 g on each = 0.26 g: free fall */
    s.adc_force[1] = 527;
    s.adc_force[2] = 527;
    ff_for(&s, 15, 600);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
}

static void test_freefall_holdoff(void **u)
{
    fw_sim s;
    uint32_t armed_at;
    rec_event ev;
    (void)u;
    fw_sim_init(&s, T0);
    s.p.acc_cpg_x10 = 1000;
    fw_sim_reinit(&s);
    s.adc_force[3] = 612;
    fw_sim_run_until(&s, REC_ST_DISARMED, 5000);
    s.in.arm_in = 1;
    fw_sim_run_until(&s, REC_ST_ARMED, 500);
    fw_sim_run(&s, 5000); /* armed on the ground: no flight yet, nothing counts */
    s.adc_force[3] = 812;
    fw_sim_run(&s, 100);
    fw_sim_gps_confirm(&s);
    /* the hold-off runs from take-off (is_flying), not from arming */
    assert_int_equal(s.st.flying, 1);
    armed_at = s.st.fly_since_ms;
    for (ev.time_ms = 0, ev.cause = 0; ev.cause != REC_CAUSE_FLYING;) {
        int i, n = rec_event_count(&s.st);
        for (i = 0; i < n; i++) {
            rec_event_get(&s.st, (uint8_t)i, &ev);
            if (ev.cause == REC_CAUSE_FLYING) break;
        }
        assert_true(i < n);
    }
    assert_int_equal(ev.time_ms, armed_at);
    s.adc_force[3] = 512; /* 0 g from the push on */
    fw_sim_run_until(&s, REC_ST_MOTOR_CUT, 3000);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    /* counting starts at the end of the hold-off */
    assert_int_equal(trigger_time(&s), armed_at + 1000 + 560);
}

/* --- operator: RC pulse > 1800 us for 500 ms --- */

static void test_operator(void **u)
{
    fw_sim s;
    uint32_t start;
    (void)u;
    armed_sim(&s, T0);
    s.rc_us = 1800; /* at threshold */
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.rc_us = 1801; /* just above, one loop short of the persistence */
    fw_sim_run(&s, 500);
    s.rc_us = 1000;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.rc_us = 2000;
    start = s.in.now_ms;
    fw_sim_run(&s, 520);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 500);
    assert_string_equal(rec_trigger_name(&s.st), "operator");
}

static void test_operator_hysteresis_and_validity(void **u)
{
    fw_sim s;
    uint32_t start;
    (void)u;
    /* 1801 then 1760 (inside the 1750..1800 band): keeps counting */
    armed_sim(&s, T0);
    start = s.in.now_ms;
    s.rc_us = 1801;
    fw_sim_run(&s, 200);
    s.rc_us = 1760;
    fw_sim_run(&s, 400);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 500);
    /* 1750 clears it */
    armed_sim(&s, T0);
    s.rc_us = 1900;
    fw_sim_run(&s, 300);
    s.rc_us = 1750;
    fw_sim_run(&s, REC_LOOP_MS);
    s.rc_us = 1900;
    fw_sim_run(&s, 300);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* lost pulses (0) and out-of-range pulses are never a command, and clear it; after a
     * loss a valid 'off' pulse must come before a command (failsafe never reads as one) */
    armed_sim(&s, T0);
    s.rc_us = 0;
    fw_sim_run(&s, 2000);
    s.rc_us = 2500;
    fw_sim_run(&s, 2000);
    s.rc_us = 1900;
    fw_sim_run(&s, 600);
    assert_int_equal(s.st.state, REC_ST_ARMED); /* no 'off' seen since the loss */
    s.rc_us = 1000;
    fw_sim_run(&s, REC_LOOP_MS);
    s.rc_us = 1900;
    fw_sim_run(&s, 300);
    s.rc_us = 0;
    fw_sim_run(&s, REC_LOOP_MS);
    s.rc_us = 1900;
    fw_sim_run(&s, 600);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.rc_us = 1000;
    fw_sim_run(&s, REC_LOOP_MS);
    s.rc_us = 2200; /* rc_max_us is still valid */
    fw_sim_run(&s, 600);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
}

/* A receiver failsafe width (rc_fs_us = 1900, above the operator threshold) never reads as a
 * command, even after a valid 'off'; the real switch at 2000 us still does. */
static void test_rc_failsafe_width(void **u)
{
    fw_sim s;
    rec_event ev;
    (void)u;
    armed_sim(&s, T0);
    s.p.rc_fs_us = 1900;
    s.rc_us = 1000;
    fw_sim_run(&s, 200);
    s.rc_us = 1910; /* receiver lost the link: failsafe output */
    fw_sim_run(&s, 5000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.st.rc_bad, 1);
    assert_true(fw_find_event(&s.st, REC_ST_ARMED, &ev) >= 0);
    s.rc_us = 1000;
    fw_sim_run(&s, 200);
    s.rc_us = 2000;
    fw_sim_run(&s, 600);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_string_equal(rec_trigger_name(&s.st), "operator");
}

/* --- geofence: haversine distance from home > 300 m for 2 s of fixes; ceiling 120 m --- */

static void geo_sim(fw_sim *s)
{
    fw_sim_init(s, T0);
    s->gps_on = 1;
    s->gps_period_ms = 200; /* 5 Hz */
    fw_sim_arm_by_throw(s);
    fw_sim_run(s, 1000); /* home set on the first good fix */
    assert_int_equal(s->st.home_set, 1);
}

static double north_deg(double m)
{
    return m / 6371000.0 * 180.0 / 3.14159265358979;
}

static void test_haversine(void **u)
{
    (void)u;
    assert_int_equal(rec_haversine_m(0, 0, 0, 0), 0);
    /* one degree of latitude = 111195 m with R = 6371 km */
    assert_in_range(rec_haversine_m(0, 0, 10000000, 0), 111190, 111200);
    assert_in_range(rec_haversine_m(481173000, 115166667, 481173000 + 26980, 115166667), 299, 301);
    /* across the antimeridian: 179.999 E to 179.999 W = 0.002 deg of longitude at the equator */
    assert_in_range(rec_haversine_m(0, 1799990000, 0, -1799990000), 220, 225);
    assert_in_range(rec_haversine_m(0, 0, 0, 1800000000), 20015000, 20016000);
    assert_in_range(rec_haversine_m(-450000000, -1, 450000000, 1), 10007000, 10008000);
}

static void test_geofence(void **u)
{
    fw_sim s;
    double lat0;
    uint32_t start;
    (void)u;
    geo_sim(&s);
    lat0 = s.st.home_lat_e7 / 1e7;
    s.lat_deg = lat0 + north_deg(300.2); /* at the radius (rounded distance 300 m) */
    fw_sim_run(&s, 6000);
    assert_int_equal(s.st.dist_m, 300);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.lat_deg = lat0 + north_deg(299.0); /* just inside */
    fw_sim_run(&s, 6000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.lat_deg = lat0 + north_deg(301.0); /* just outside, for one fix short of 2 s */
    fw_sim_run(&s, 1900);
    s.lat_deg = lat0 + north_deg(250.0);
    fw_sim_run(&s, 2000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.lat_deg = lat0 + north_deg(301.0);
    start = s.gps_next_ms;                      /* time of the next fix */
    fw_sim_run(&s, start - s.in.now_ms + 2000); /* last step at start + 1980 */
    assert_int_equal(s.st.state, REC_ST_ARMED);
    fw_sim_run(&s, 20);
    assert_int_equal(s.st.dist_m, 301);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), start + 2000);
    assert_string_equal(rec_trigger_name(&s.st), "geofence");
}

static void test_geofence_hysteresis(void **u)
{
    fw_sim s;
    double lat0;
    (void)u;
    /* out, then 295 m (inside the 290..300 band): still outside */
    geo_sim(&s);
    lat0 = s.st.home_lat_e7 / 1e7;
    s.lat_deg = lat0 + north_deg(320.0);
    fw_sim_run(&s, 1000);
    s.lat_deg = lat0 + north_deg(295.0);
    fw_sim_run(&s, 1200);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    /* out, then 290 m clears it */
    geo_sim(&s);
    lat0 = s.st.home_lat_e7 / 1e7;
    s.lat_deg = lat0 + north_deg(320.0);
    fw_sim_run(&s, 1000);
    s.lat_deg = lat0 + north_deg(289.5);
    fw_sim_run(&s, 200);
    s.lat_deg = lat0 + north_deg(320.0);
    fw_sim_run(&s, 1800);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* A climb at 20 m/s to alt_m (a teleport would be an altitude outlier, dropped by the
 * board), then 1 s there. */
static void climb_to(fw_sim *s, double alt_m)
{
    while (s->alt_m < alt_m - 1e-9) {
        s->alt_m = s->alt_m + 4.0 < alt_m ? s->alt_m + 4.0 : alt_m;
        fw_sim_run(s, 200);
    }
    fw_sim_run(s, 1000);
}

static void test_ceiling(void **u)
{
    fw_sim s;
    double alt0;
    (void)u;
    geo_sim(&s);
    alt0 = s.st.home_alt_cm / 100.0;
    climb_to(&s, alt0 + 110.0);
    s.alt_m = alt0 + 120.0; /* at the ceiling */
    fw_sim_run(&s, 5000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.alt_m = alt0 + 120.1; /* just above: 2 s of fixes (5 Hz, any phase) */
    fw_sim_run(&s, 2300);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_string_equal(rec_trigger_name(&s.st), "geofence");
    assert_int_equal(s.st.first_cause, REC_CAUSE_CEILING);
    /* hysteresis: above, then 115 m (inside the 110..120 band) keeps counting */
    geo_sim(&s);
    climb_to(&s, alt0 + 110.0);
    s.alt_m = alt0 + 125.0;
    fw_sim_run(&s, 1000);
    s.alt_m = alt0 + 115.0;
    fw_sim_run(&s, 1200);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    /* 110 m clears it */
    geo_sim(&s);
    climb_to(&s, alt0 + 110.0);
    s.alt_m = alt0 + 125.0;
    fw_sim_run(&s, 1000);
    s.alt_m = alt0 + 110.0;
    fw_sim_run(&s, 200);
    s.alt_m = alt0 + 125.0;
    fw_sim_run(&s, 1800);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* Bad fixes (few satellites, high HDOP, no fix, quality 6 = estimated) never set home (nor
 * a ground reference: GPS take-off never arms on them); armed by the input, a late first
 * good fix in flight leaves the fence off (stated). */
static void test_bad_fix_ignored(void **u)
{
    fw_sim s;
    rec_event ev;
    int pass;
    (void)u;
    for (pass = 0; pass < 2; pass++) {
        fw_sim_init(&s, T0);
        s.p.arm_source = (uint8_t)pass; /* 1: GPS take-off */
        fw_sim_reinit(&s);
        s.gps_on = 1;
        s.speed_mps = 8.0;
        s.sats = 4;
        fw_sim_run_until(&s, REC_ST_DISARMED, 5000);
        s.in.arm_in = 1;
        fw_sim_run(&s, 300);
        s.acc_g[0] = 3.0;
        fw_sim_run(&s, 200);
        s.acc_g[0] = 0.0;
        fw_sim_run(&s, 3000);
        s.sats = 9;
        s.hdop = 6.0;
        fw_sim_run(&s, 3000);
        s.hdop = 1.0;
        s.quality = 0;
        fw_sim_run(&s, 3000);
        s.quality = 6;
        fw_sim_run(&s, 5000);
        assert_int_equal(s.st.home_set, 0);
        assert_int_equal(s.st.ground_set, 0);
        assert_int_equal(s.st.state, pass ? REC_ST_DISARMED : REC_ST_ARMED);
        s.quality = 2; /* DGPS: good */
        fw_sim_run(&s, 5200);
        if (pass) { /* no settled ground reference: GPS take-off never arms */
            assert_int_equal(s.st.state, REC_ST_DISARMED);
            continue;
        }
        assert_int_equal(s.st.state, REC_ST_ARMED);
        assert_true(fw_find_event(&s.st, REC_ST_ARMED, &ev) >= 0);
        assert_int_equal(ev.cause, REC_CAUSE_ARM_INPUT);
        /* late first fix (15 s after power-on, in flight): no home, the fence is off and
         * says so (event fence_off, fault bit = LED code 5) instead of centring anywhere */
        assert_int_equal(s.st.home_set, 0);
        assert_int_equal(s.st.fence_off, 1);
        assert_true(s.st.faults & REC_FAULT_FENCE);
        s.lat_deg += 0.01; /* 1.1 km away: no geofence without a home */
        fw_sim_run(&s, 5000);
        assert_int_equal(s.st.state, REC_ST_ARMED);
    }
}

/* --- GPS loss policy --- */

static void test_gps_loss(void **u)
{
    fw_sim s;
    rec_event ev;
    uint32_t last;
    int i, lost = 0, back = 0;
    (void)u;
    /* policy 0 (default): stated, not silent: gps_lost event, fault bit / LED code 4,
     * geofence suspended; gps_back when a good fix returns; never deploys */
    fw_sim_init(&s, T0);
    fw_sim_arm_by_throw(&s);
    s.gps_on = 0;
    fw_sim_run(&s, 60000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_true(s.st.faults & REC_FAULT_GPS);
    s.gps_on = 1;
    s.gps_next_ms = s.in.now_ms;
    fw_sim_run(&s, 1000);
    assert_false(s.st.faults & REC_FAULT_GPS);
    for (i = 0; rec_event_get(&s.st, (uint8_t)i, &ev); i++) {
        lost += ev.cause == REC_CAUSE_GPS_LOST;
        back += ev.cause == REC_CAUSE_GPS_BACK;
    }
    assert_int_equal(lost, 1);
    assert_int_equal(back, 1);
    /* policy 1, the GPS goes silent right after arming: gps_loss_ms after the last fix */
    fw_sim_init(&s, T0);
    s.p.gps_loss_policy = 1;
    fw_sim_arm_by_throw(&s);
    s.gps_on = 0;
    fw_find_event(&s.st, REC_ST_ARMED, &ev);
    last = s.st.last_fix_ms; /* arming, or the confirming fix if one came after it */
    assert_true(last - ev.time_ms < 500U);
    fw_sim_run(&s, 9960 - (s.in.now_ms - last));
    assert_int_equal(s.st.state, REC_ST_ARMED);
    fw_sim_run(&s, 100);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(trigger_time(&s), last + 10000);
    assert_string_equal(rec_trigger_name(&s.st), "gps_loss");
    /* policy 1 with fixes, then the GPS goes silent: from the last good fix */
    fw_sim_init(&s, T0);
    s.p.gps_loss_policy = 1;
    s.gps_on = 1;
    fw_sim_arm_by_throw(&s);
    fw_sim_run(&s, 20000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    s.gps_on = 0;
    last = s.st.last_fix_ms;
    fw_sim_run(&s, 12000);
    assert_int_equal(s.st.state, REC_ST_DEPLOYED);
    assert_int_equal(trigger_time(&s), last + 10000);
}

/* --- deployment sequence: relay, 500 ms, servo; latched --- */

static void test_sequence_order(void **u)
{
    fw_sim s;
    uint32_t t;
    static const uint8_t order[] = {REC_ST_DISARMED,  REC_ST_ARMED,  REC_ST_TRIGGERED,
                                    REC_ST_MOTOR_CUT, REC_ST_DEPLOY, REC_ST_DEPLOYED};
    rec_event ev;
    uint8_t i, k = 0;
    (void)u;
    armed_sim(&s, T0);
    assert_int_equal(s.out.relay, 0);
    assert_int_equal(s.out.servo_pulse_us, 1000);
    s.rc_us = 2000;
    fw_sim_run(&s, 600);
    t = trigger_time(&s);
    assert_true(s.relay_seen);
    assert_int_equal(s.relay_ms, t); /* relay in the same loop as the trigger */
    assert_int_equal(s.out.servo_pulse_us, 1000);
    fw_sim_run(&s, 1000);
    assert_true(s.servo_seen);
    assert_int_equal(s.servo_ms, t + 500); /* release exactly cut_delay_ms later */
    assert_int_equal(s.out.relay, 1);
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_DEPLOYED);
    /* latched: conditions clearing, GPS, anything: stays deployed, motors cut */
    s.rc_us = 1000;
    s.gps_on = 1;
    fw_sim_run(&s, 60000);
    assert_int_equal(s.st.state, REC_ST_DEPLOYED);
    assert_int_equal(s.out.relay, 1);
    assert_int_equal(s.out.servo_pulse_us, 2000);
    /* event log: each transition once, in order, with its cause */
    for (i = 0; i < rec_event_count(&s.st); i++) {
        rec_event_get(&s.st, i, &ev);
        if (ev.from == ev.to) continue;
        assert_true(k < sizeof order);
        assert_int_equal(ev.to, order[k]);
        k++;
    }
    assert_int_equal(k, sizeof order);
    fw_find_event(&s.st, REC_ST_DEPLOY, &ev);
    assert_int_equal(ev.cause, REC_CAUSE_SEQUENCE);
    assert_int_equal(ev.time_ms, t + 500);
    fw_find_event(&s.st, REC_ST_DEPLOYED, &ev);
    assert_int_equal(ev.time_ms, t + 1500);
    fw_find_event(&s.st, REC_ST_TRIGGERED, &ev);
    assert_int_equal(ev.cause, REC_CAUSE_OPERATOR);
}

static void test_first_cause_kept(void **u)
{
    fw_sim s;
    (void)u;
    armed_sim(&s, T0);
    s.rc_us = 2000;
    s.adc_force[0] = 300; /* battery low too, later */
    fw_sim_run(&s, 10000);
    assert_string_equal(rec_trigger_name(&s.st), "operator");
    /* simultaneous: operator has priority */
    armed_sim(&s, T0);
    s.p.op_persist_ms = 3000;
    s.rc_us = 2000;
    s.adc_force[0] = 300;
    fw_sim_run(&s, 4000);
    assert_string_equal(rec_trigger_name(&s.st), "operator");
}

/* --- timer wrap at 2^32 ms --- */

static void test_wrap(void **u)
{
    fw_sim s;
    uint32_t start, t;
    (void)u;
    /* boot, arm and a battery trigger straddling the wrap */
    fw_sim_init(&s, 0xFFFFFFFFUL - 2500UL);
    s.p.batt_filter_shift = 0;
    fw_sim_reinit(&s);
    fw_sim_arm_by_throw(&s);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_true(s.in.now_ms > 0xFFFFF000UL);
    start = s.in.now_ms;
    s.adc_force[0] = 400;
    fw_sim_run(&s, 3020);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    t = trigger_time(&s);
    assert_int_equal(t, (uint32_t)(start + 3000UL));
    assert_true(t < 3000); /* wrapped */
    fw_sim_run(&s, 2000);
    assert_int_equal(s.servo_ms, (uint32_t)(t + 500UL));
    assert_int_equal(s.st.state, REC_ST_DEPLOYED);
    /* the deployment delay itself straddling the wrap, via the operator */
    fw_sim_init(&s, 0xFFFFFFFFUL - 3000UL - 1020UL - 520UL);
    fw_sim_arm_by_throw(&s);
    fw_sim_run_until(&s, REC_ST_DISARMED, 5000);
    s.rc_us = 2000;
    fw_sim_run_until(&s, REC_ST_MOTOR_CUT, 1000);
    t = trigger_time(&s);
    fw_sim_run(&s, 1000);
    assert_int_equal(s.servo_ms, (uint32_t)(t + 500UL));
    assert_true(rec_elapsed(5, 0xFFFFFFFBUL, 10));
    assert_false(rec_elapsed(4, 0xFFFFFFFBUL, 10));
    /* nothing fires from wrap alone: armed for 2^32 ms worth of jumps is not simulated,
       but a long quiet run across the wrap stays armed */
    fw_sim_init(&s, 0xFFFFFFFFUL - 60000UL);
    fw_sim_arm_by_throw(&s);
    fw_sim_run(&s, 120000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* Triggers switched off (0 = off) never fire, whatever the inputs. */
static void test_triggers_off(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.p.op_thresh_us = 0;
    s.p.ff_thresh_mg = 0;
    s.p.batt_cell_cut_mv = 0;
    s.p.geo_radius_m = 0;
    s.p.geo_ceiling_m = 0;
    fw_sim_reinit(&s);
    s.gps_on = 1;
    fw_sim_arm_by_throw(&s);
    fw_sim_run(&s, 2000);
    s.rc_us = 2000;
    s.acc_g[2] = 0.0;
    s.batt_v = 5.0;
    s.lat_deg += 0.1;
    s.alt_m += 1000.0;
    fw_sim_run(&s, 20000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* Everything at once: the first cause by priority is kept (operator, free fall, battery,
 * geofence, ceiling, GPS loss), the others are still evaluated. */
static void test_simultaneous(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.p.batt_filter_shift = 0;
    s.p.op_persist_ms = 4000;
    s.p.batt_persist_ms = 4000;
    s.p.geo_persist_ms = 4000;
    s.p.gps_loss_policy = 1;
    s.p.gps_loss_ms = 4000;
    s.p.ff_height_cm = 1999; /* 2019 ms */
    fw_sim_reinit(&s);
    s.gps_on = 1;
    s.gps_period_ms = 200;
    fw_sim_arm_by_throw(&s);
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.home_set, 1);
    /* all conditions start together; free fall is the shortest here (2.02 s + hold-off) */
    s.acc_g[2] = 0.0;
    s.batt_v = 8.0;
    s.lat_deg += 0.01;
    s.alt_m += 500.0;
    fw_sim_run(&s, 100);
    s.gps_on = 0;
    fw_sim_run(&s, 5000);
    assert_string_equal(rec_trigger_name(&s.st), "freefall");
    /* free fall off: battery and geofence and ceiling and GPS loss coincide */
    fw_sim_init(&s, T0);
    s.p.batt_filter_shift = 0;
    s.p.batt_persist_ms = 600;
    s.p.geo_persist_ms = 600;
    s.p.gps_loss_policy = 1;
    s.p.gps_loss_ms = 600;
    s.p.ff_thresh_mg = 0;
    fw_sim_reinit(&s);
    s.gps_on = 1;
    s.gps_period_ms = 200;
    fw_sim_arm_by_throw(&s);
    fw_sim_run(&s, 1000);
    s.batt_v = 8.0;
    s.lat_deg += 0.01;
    s.alt_m += 500.0;
    s.gps_on = 0;
    fw_sim_gps_now(&s);
    fw_sim_step(&s);
    s.st.p_geo.active = 1; /* white-box: all persistence timers expire in the same loop */
    s.st.p_geo.since_ms = s.in.now_ms - 600;
    s.st.p_ceil.active = 1;
    s.st.p_ceil.since_ms = s.in.now_ms - 600;
    s.st.p_batt.active = 1;
    s.st.p_batt.since_ms = s.in.now_ms - 600;
    s.st.last_fix_ms = s.in.now_ms - 600;
    fw_sim_gps_now(&s);
    fw_sim_step(&s);
    assert_string_equal(rec_trigger_name(&s.st), "battery");
    /* operator and free fall and GPS loss expiring in the same loop: operator wins */
    fw_sim_init(&s, T0);
    s.p.gps_loss_policy = 1;
    fw_sim_reinit(&s);
    fw_sim_arm_by_throw(&s);
    fw_sim_run(&s, 2000);
    s.rc_us = 2000;
    s.acc_g[2] = 0.0;
    fw_sim_step(&s);
    s.st.p_op.since_ms = s.in.now_ms - 600; /* white-box: all expire in the next loop */
    s.st.p_ff.since_ms = s.in.now_ms - 600;
    s.st.last_fix_ms = s.in.now_ms - 20000;
    fw_sim_step(&s);
    assert_string_equal(rec_trigger_name(&s.st), "operator");
}

/* GGA without altitude, RMC without speed: not a good fix, no speed update. */
static void test_partial_sentences(void **u)
{
    fw_sim s;
    char line[120];
    int i;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_run_until(&s, REC_ST_DISARMED, 5000);
    for (i = 0; i < 5; i++) {
        fw_nmea_make(line, sizeof line, "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,,M,,M,,");
        fw_feed_str(&s.st, line);
        fw_nmea_make(line, sizeof line, "GPGGA,123519,,,,,1,08,0.9,545.4,M,,M,,");
        fw_feed_str(&s.st, line);
        fw_nmea_make(line, sizeof line, "GPRMC,123519,A,4807.038,N,01131.000,E,,084.4,230394,,");
        fw_feed_str(&s.st, line);
        fw_nmea_make(line, sizeof line, "GPRMC,123519,V,4807.038,N,01131.000,E,5.0,084.4,230394,,");
        fw_feed_str(&s.st, line);
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.home_set, 0);
    assert_int_equal(s.st.gps.speed_cms, 0);
    assert_int_equal(s.st.gps.ever_fix, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batt_conversion),
        cmocka_unit_test(test_batt_threshold),
        cmocka_unit_test(test_batt_persistence),
        cmocka_unit_test(test_batt_hysteresis),
        cmocka_unit_test(test_batt_filter),
        cmocka_unit_test(test_freefall_time),
        cmocka_unit_test(test_freefall_threshold),
        cmocka_unit_test(test_freefall_hysteresis),
        cmocka_unit_test(test_freefall_3d),
        cmocka_unit_test(test_freefall_holdoff),
        cmocka_unit_test(test_operator),
        cmocka_unit_test(test_operator_hysteresis_and_validity),
        cmocka_unit_test(test_rc_failsafe_width),
        cmocka_unit_test(test_haversine),
        cmocka_unit_test(test_geofence),
        cmocka_unit_test(test_geofence_hysteresis),
        cmocka_unit_test(test_ceiling),
        cmocka_unit_test(test_bad_fix_ignored),
        cmocka_unit_test(test_gps_loss),
        cmocka_unit_test(test_sequence_order),
        cmocka_unit_test(test_first_cause_kept),
        cmocka_unit_test(test_wrap),
        cmocka_unit_test(test_triggers_off),
        cmocka_unit_test(test_simultaneous),
        cmocka_unit_test(test_partial_sentences),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
