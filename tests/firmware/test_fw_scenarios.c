/* Scenario tests: a recorded (synthetic, documented) hand-launch profile, sitting on the
 * ground before take-off, battery sag under a throttle step, GPS take-off cues. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h> /* after the four headers it needs */

#include <math.h>

#include "fw_harness.h"

#define T0 5000UL

/* Deterministic noise in [-1, 1] (LCG), so the profiles are reproducible. */
static uint32_t lcg = 12345;
static double noise(void)
{
    lcg = lcg * 1103515245UL + 12345UL;
    return ((double)((lcg >> 8) & 0xFFFF) / 32767.5) - 1.0;
}

/* Hand-launch profile (|a| in g along the body axes), sampled at 50 Hz, from the shape
 * reported for thrown small UAVs and phone IMU recordings of throws:
 *   0.0-2.0 s  held in the hand, ~1 g, +-0.05 g hand tremor, 10 deg nose-up tilt
 *   2.0-2.3 s  wind-up: the arm pulls back, |a| 1.0 -> 1.6 g
 *   2.3-2.55 s throw: half-sine forward push, peak `peak_g` (2-4 g)
 *   2.55-2.55+low_s  release: ballistic, |a| ~ 0.1-0.2 g (props still spooling up)
 *   then       climb-out: 1.25 g for 2 s with +-0.2 g prop vibration
 *   then       cruise: ~1 g +-0.15 g vibration, gusts of +-0.3 g */
static void hand_launch(fw_sim *s, double peak_g, double low_s, double fly_s)
{
    double t = 0.0, end = 2.55 + low_s + 2.0 + fly_s;
    s->in.arm_in = 1; /* the operator arms the autopilot before the throw */
    for (t = 0.0; t < end; t += REC_LOOP_MS / 1000.0) {
        double ax = 0.0, ay = 0.0, az = 1.0, tilt = 10.0 * 3.14159 / 180.0;
        if (t >= 2.55 && s->speed_mps < 10.0) { /* released: GPS shows flying speed */
            if (!s->gps_on) s->gps_next_ms = s->in.now_ms;
            s->gps_on = 1;
            s->speed_mps = 10.0;
        }
        if (t < 2.0) {
            ax = sin(tilt) + 0.05 * noise();
            ay = 0.05 * noise();
            az = cos(tilt) + 0.05 * noise();
        } else if (t < 2.3) {
            double k = (t - 2.0) / 0.3;
            ax = 1.2 * k;
            az = 1.0 + 0.1 * k;
        } else if (t < 2.55) {
            double k = sin(3.14159 * (t - 2.3) / 0.25);
            ax = 1.2 + (peak_g - 1.2) * k;
            az = 1.0 - 0.3 * k;
        } else if (t < 2.55 + low_s) {
            ax = 0.1 + 0.05 * noise();
            ay = 0.05 * noise();
            az = 0.1 + 0.05 * noise();
        } else if (t < 2.55 + low_s + 2.0) {
            ax = 0.3 + 0.2 * noise();
            ay = 0.2 * noise();
            az = 1.2 + 0.2 * noise();
        } else {
            ax = 0.15 * noise();
            ay = 0.15 * noise();
            az = 1.0 + 0.15 * noise() + 0.3 * sin(t * 1.3);
        }
        s->acc_g[0] = ax;
        s->acc_g[1] = ay;
        s->acc_g[2] = az;
        fw_sim_step(s);
    }
}

static void test_hand_launch_arms_no_freefall(void **u)
{
    fw_sim s;
    rec_event ev;
    double peak;
    (void)u;
    for (peak = 2.0; peak <= 4.01; peak += 0.5) {
        fw_sim_init(&s, T0);
        fw_sim_run_until(&s, REC_ST_DISARMED, 3000);
        hand_launch(&s, peak, 0.25, 60.0);
        assert_int_equal(s.st.state, REC_ST_ARMED);
        fw_find_event(&s.st, REC_ST_ARMED, &ev);
        assert_int_equal(ev.cause, REC_CAUSE_ARM_INPUT);
        assert_int_equal(s.st.flying, 1);
        assert_int_equal(s.relay_seen, 0);
        assert_int_equal(s.servo_seen, 0);
    }
}

/* Even a long low-g release (0.5 s, just under the 0.55 s free-fall time) with the
 * hold-off disabled does not trigger: the persistence alone is enough. */
static void test_hand_launch_long_release(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.p.ff_holdoff_ms = 0;
    fw_sim_reinit(&s);
    fw_sim_run_until(&s, REC_ST_DISARMED, 3000);
    hand_launch(&s, 3.0, 0.5, 20.0);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* with the default hold-off, even a 1.2 s dip right after the throw is masked */
    fw_sim_init(&s, T0);
    fw_sim_run_until(&s, REC_ST_DISARMED, 3000);
    hand_launch(&s, 3.0, 1.2, 20.0);
    assert_int_equal(s.st.state, REC_ST_ARMED);
}

/* A real fall after the hand launch is detected in sqrt(2h/g). */
static void test_fall_after_launch(void **u)
{
    fw_sim s;
    rec_event ev;
    uint32_t fall_at;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_run_until(&s, REC_ST_DISARMED, 3000);
    hand_launch(&s, 3.0, 0.2, 10.0);
    fall_at = s.in.now_ms;
    s.acc_g[0] = 0.02;
    s.acc_g[1] = -0.03;
    s.acc_g[2] = 0.05;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    fw_find_event(&s.st, REC_ST_TRIGGERED, &ev);
    assert_int_equal(ev.cause, REC_CAUSE_FREEFALL);
    assert_in_range(ev.time_ms - fall_at, 553, 580);
}

/* Sitting on the ground for 10 min: noisy accelerometer, bumps, GPS noise, battery sagging
 * on the bench, the operator switch flipped: never arms, never deploys. */
static void test_ground_never_arms(void **u)
{
    fw_sim s;
    int i;
    (void)u;
    fw_sim_init(&s, T0);
    s.gps_on = 1;
    s.gps_period_ms = 200;
    for (i = 0; i < 30000; i++) { /* 600 s */
        s.acc_g[0] = 0.08 * noise();
        s.acc_g[1] = 0.08 * noise();
        s.acc_g[2] = 1.0 + 0.08 * noise();
        if (i % 500 == 250) /* someone bumps the table: a 20 ms 2.5 g spike */
            s.acc_g[2] = 2.5;
        if (i % 3000 == 1000) /* carried: 1.4 g for 200 ms */
            s.acc_g[2] = 1.4;
        s.speed_mps = 0.3 * fabs(noise());
        s.alt_m = 545.4 + 4.0 * noise();
        s.lat_deg = 48.1173 + 2e-5 * noise();
        s.batt_v = i < 15000 ? 12.4 : 9.0; /* discharged on the bench */
        s.rc_us = (i / 1000) % 2 ? 2000 : 1000;
        fw_sim_step(&s);
        assert_true(s.st.state <= REC_ST_DISARMED);
        assert_int_equal(s.out.relay, 0);
        assert_int_equal(s.out.servo_pulse_us, s.p.servo_closed_us);
    }
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    assert_string_equal(rec_trigger_name(&s.st), "none");
    /* a fall from the bench (0 g for 0.3 s) is not a take-off either */
    s.acc_g[0] = s.acc_g[1] = s.acc_g[2] = 0.0;
    fw_sim_run(&s, 300);
    s.acc_g[2] = 1.0;
    fw_sim_run(&s, 2000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* Battery sag under a throttle step: 3S pack at ~40 % charge (open-circuit 10.9 V),
 * internal resistance 40 mOhm; hover 10 A, full-throttle punch 40 A for 2.5 s with a 100 ms
 * transient undershoot of 0.3 V and ADC noise of +-2 counts: V dips to ~9.3 V < 9.9 V, for
 * less than the 3 s persistence: no trigger. A 4 s punch at the same charge does trigger. */
static double pack_v(double ocv, double amps, double t_in_step)
{
    double v = ocv - 0.040 * amps;
    if (t_in_step >= 0 && t_in_step < 0.1) v -= 0.3;
    return v;
}

static void throttle_step(fw_sim *s, double ocv, double punch_s, double total_s)
{
    double t;
    for (t = 0; t < total_s; t += REC_LOOP_MS / 1000.0) {
        int in_step = t >= 2.0 && t < 2.0 + punch_s;
        double v = pack_v(ocv, in_step ? 40.0 : 10.0, in_step ? t - 2.0 : -1.0);
        s->adc_force[0] = (int)fw_batt_adc(v) + (int)lround(2.0 * noise());
        fw_sim_step(s);
    }
}

static void test_battery_sag(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_arm_by_throw(&s);
    throttle_step(&s, 10.9, 2.5, 30.0);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* repeated punches with 1 s of hover between them */
    throttle_step(&s, 10.9, 2.5, 4.0);
    throttle_step(&s, 10.9, 2.5, 4.0);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* a sustained 4 s full-throttle climb at that charge: depleted, trigger */
    fw_sim_init(&s, T0);
    fw_sim_arm_by_throw(&s);
    throttle_step(&s, 10.9, 4.0, 10.0);
    assert_int_equal(s.st.state, REC_ST_DEPLOYED);
    assert_string_equal(rec_trigger_name(&s.st), "battery");
}

/* Slow depletion in hover: OCV falls 10.6 -> 9.8 V over 120 s at 10 A (V = OCV - 0.4). */
static void test_battery_depletion(void **u)
{
    fw_sim s;
    double t, cross = -1.0;
    rec_event ev;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_arm_by_throw(&s);
    for (t = 0; t < 120.0 && s.st.state == REC_ST_ARMED; t += 0.02) {
        double v = 10.6 - 0.8 * t / 120.0 - 0.4;
        if (cross < 0 && rec_batt_mv(&s.p, fw_batt_adc(v)) < 9900)
            cross = t; /* as measured: 19.5 mV ADC steps */
        s.batt_v = v;
        fw_sim_step(&s);
    }
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    fw_find_event(&s.st, REC_ST_TRIGGERED, &ev);
    assert_int_equal(ev.cause, REC_CAUSE_BATTERY);
    assert_true(t - cross >= 3.0 && t - cross < 3.5);
}

/* Vertical take-off without a launch push (multirotor): armed by GPS climb or speed. */
static void gps_mode(fw_sim *s)
{
    fw_sim_init(s, T0);
    s->p.arm_source = 1; /* GPS take-off (the documented option) */
    fw_sim_reinit(s);
    s->gps_on = 1;
}

static void test_gps_takeoff(void **u)
{
    fw_sim s;
    rec_event ev;
    int i;
    (void)u;
    /* climb at 2 m/s hovering horizontally: never armed (GPS arming needs ground speed) */
    gps_mode(&s);
    fw_sim_run(&s, 13000); /* ground reference settled (10 s of stationary fixes) */
    assert_int_equal(s.st.ground_set, 1);
    for (i = 0; i < 20; i++) {
        s.alt_m += 2.0;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    /* climb at 2 m/s at 6 m/s ground speed over the settled reference */
    gps_mode(&s);
    fw_sim_run(&s, 13000);
    s.speed_mps = 6.0;
    for (i = 0; i < 20 && s.st.state == REC_ST_DISARMED; i++) {
        s.alt_m += 2.0;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.state, REC_ST_ARMED);
    fw_find_event(&s.st, REC_ST_ARMED, &ev);
    assert_int_equal(ev.cause, REC_CAUSE_TAKEOFF_CLIMB);
    /* the climb cue: 10 m gain held for 3 s -> armed 3 s after reaching 10 m (+1 fix) */
    assert_in_range(i, 8, 10);
    /* level flight at 6 m/s: speed alone never arms (a car) */
    gps_mode(&s);
    fw_sim_run(&s, 13000);
    s.speed_mps = 6.0;
    fw_sim_run(&s, 60000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    /* issue 23: a car at 20 m/s up a 2 % grade (0.4 m/s climb, 1 Hz GPS) gains 10 m in 25 s,
     * never within arm_climb_ms (10 s): never arms (the old core armed at +28 s) */
    gps_mode(&s);
    s.gps_period_ms = 1000;
    fw_sim_run(&s, 13000);
    assert_int_equal(s.st.ground_set, 1);
    s.speed_mps = 20.0;
    for (i = 0; i < 300; i++) {
        s.alt_m += 0.4;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    /* ... nor without a settled reference (powered 3 s before driving off) */
    gps_mode(&s);
    s.gps_period_ms = 1000;
    fw_sim_run(&s, 3000);
    s.speed_mps = 20.0;
    for (i = 0; i < 120; i++) {
        s.alt_m += 0.4;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    /* speed gusts shorter than the persistence do not arm */
    gps_mode(&s);
    fw_sim_run(&s, 13000);
    for (i = 0; i < 20; i++) {
        s.speed_mps = i % 3 == 2 ? 0.0 : 5.0;
        s.alt_m += 2.0;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* Cues switched off by parameter (0 = off; rejected by validation) never arm. */
static void test_cues_off(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    s.p.arm_acc_mg = 0;
    s.p.arm_speed_cms = 0;
    s.p.arm_alt_cm = 0;
    fw_sim_reinit(&s);
    s.gps_on = 1;
    fw_sim_run(&s, 3000);
    s.acc_g[0] = 3.0;
    s.speed_mps = 10.0;
    s.alt_m += 50.0;
    fw_sim_run(&s, 10000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* Full mission: throw, fly with GPS at 5 Hz, fly away beyond the fence, deploy. */
static void test_flyaway_mission(void **u)
{
    fw_sim s;
    double d = 0.0;
    int i;
    (void)u;
    fw_sim_init(&s, T0);
    s.gps_on = 1;
    s.gps_period_ms = 200;
    fw_sim_run_until(&s, REC_ST_DISARMED, 3000);
    hand_launch(&s, 3.0, 0.2, 5.0);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    for (i = 0; i < 3000 && s.st.state == REC_ST_ARMED; i++) {
        d += 12.0 * 0.02; /* 12 m/s east */
        s.lon_deg =
            11.5167 + d / (6371000.0 * cos(48.1173 * 3.14159265 / 180.0)) * 180.0 / 3.14159265;
        s.speed_mps = 12.0;
        fw_sim_step(&s);
    }
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_string_equal(rec_trigger_name(&s.st), "geofence");
    assert_true(d > 300.0 && d < 340.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_launch_arms_no_freefall),
        cmocka_unit_test(test_hand_launch_long_release),
        cmocka_unit_test(test_fall_after_launch),
        cmocka_unit_test(test_ground_never_arms),
        cmocka_unit_test(test_battery_sag),
        cmocka_unit_test(test_battery_depletion),
        cmocka_unit_test(test_gps_takeoff),
        cmocka_unit_test(test_cues_off),
        cmocka_unit_test(test_flyaway_mission),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
