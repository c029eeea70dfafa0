/* Issue 23: firmware that never fires on the ground. Host tests of the core for each
 * finding of the review (numbers in the comments): arming from the vehicle, landing on a
 * hill, GPS lost at touchdown, thrown at power-on, motor idle, resets without reset flags,
 * sink on a bad GPS, pre-arm refusals, memory guards, and the boundaries the mutants of the
 * core showed unpinned (sink threshold, keep-block checksum coverage). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fw_harness.h"
#include "recovery.h"

#define T0 1000U
#define DEG (3.14159265358979 / 180.0)

/* Powered on the ground, the ground reference settles (13 s), the autopilot arms, a throw,
 * climb to 100 m at 12 m/s; GPS every period_ms. */
static double take_off(fw_sim *s, uint32_t period_ms)
{
    double gnd;
    fw_sim_init(s, T0);
    s->gps_on = 1;
    s->gps_period_ms = period_ms;
    fw_sim_run(s, 13000);
    assert_int_equal(s->st.ground_set, 1);
    gnd = s->alt_m;
    fw_sim_arm_by_throw(s);
    assert_int_equal(s->st.state, REC_ST_ARMED);
    assert_int_equal(s->st.flying, 1);
    s->speed_mps = 12.0;
    fw_sim_alt_ramp(s, gnd + 100.0, 5.0);
    fw_sim_run(s, 5000);
    return gnd;
}

/* Descent at 3 m/s to alt_m, then touchdown: ground speed 0.2 m/s, 1 g. */
static void land_at(fw_sim *s, double alt_m)
{
    fw_sim_alt_ramp(s, alt_m, 3.0);
    s->speed_mps = 0.2;
    s->acc_g[0] = 0.0;
    s->acc_g[1] = 0.0;
    s->acc_g[2] = 1.0;
}

/* Runs ms with the accelerometer turning over (180 deg about X in 0.7 s), then upside down. */
static void turn_over(fw_sim *s)
{
    double t;
    for (t = 0; t < 0.7; t += 0.02) {
        double a = 180.0 * DEG * t / 0.7;
        s->acc_g[1] = sin(a);
        s->acc_g[2] = cos(a);
        fw_sim_step(s);
    }
    s->acc_g[1] = 0.0;
    s->acc_g[2] = -1.0;
}

/* Carried away d_m at 1.4 m/s to the east with a walking bounce (0.3 g at 2 Hz). */
static void carry(fw_sim *s, double d_m)
{
    double d = 0.0, t = 0.0, z = s->acc_g[2] < 0 ? -1.0 : 1.0;
    s->speed_mps = 1.4;
    while (d < d_m) {
        d += 1.4 * 0.02;
        t += 0.02;
        s->lon_deg += 1.4 * 0.02 / (6371000.0 * cos(48.1173 * DEG)) / DEG;
        s->acc_g[2] = z + 0.3 * sin(2.0 * 3.14159265358979 * 2.0 * t);
        fw_sim_step(s);
    }
    s->speed_mps = 0.0;
    s->acc_g[2] = z;
}

/* Finding 1: landed 15 m above the take-off reference, the autopilot disarms 2 s after
 * touchdown; then the pack unplugged, the box turned over, carried 400 m, the RC switch:
 * nothing, and DISARMED (the old core stayed ARMED: its disarm needed < alt_min_m above the
 * reference, and released on each). Also each of them inside the landing window. */
static void test_hill_landing(void **u)
{
    fw_sim s;
    double gnd;
    int k;
    (void)u;
    for (k = 0; k < 4; k++) {
        uint32_t td;
        gnd = take_off(&s, 1000);
        land_at(&s, gnd + 15.0);
        td = s.in.now_ms;
        fw_sim_run(&s, 2000);
        s.in.arm_in = 0; /* the autopilot's land detector disarms it */
        if (k == 0) {
            fw_sim_run(&s, 13000);
            assert_int_equal(s.st.state, REC_ST_DISARMED);
            assert_int_equal(s.st.flying, 0);
            assert_true(fw_count_cause(&s.st, REC_CAUSE_DISARM_INPUT) == 1);
        } else {
            fw_sim_run(&s, 2000); /* 4 s after touchdown: inside the 10 s window */
            assert_int_equal(s.st.state, REC_ST_ARMED);
            assert_int_equal(s.st.flying, 1);
        }
        if (k == 0 || k == 1) {
            s.batt_v = 0.0; /* unplugged */
            fw_sim_run(&s, 5000);
        }
        if (k == 0 || k == 2) turn_over(&s);
        if (k == 0 || k == 3) s.rc_us = 2000;
        fw_sim_run(&s, 5000);
        if (k == 0) carry(&s, 400.0);
        fw_sim_run(&s, 20000);
        assert_int_equal(s.relay_seen, 0);
        assert_int_equal(s.servo_seen, 0);
        assert_int_equal(s.st.state, REC_ST_DISARMED);
        assert_true(s.in.now_ms - td > 10000U);
    }
}

/* Finding 1: GPS lost at touchdown, the autopilot disarms at +2 s, the pack unplugged at
 * +4 s: nothing (the old core released at +7 s: its altitude gate was open without a fix);
 * it disarms on rest alone once the input is released. */
static void test_gps_lost_at_touchdown(void **u)
{
    fw_sim s;
    double gnd;
    (void)u;
    gnd = take_off(&s, 1000);
    land_at(&s, gnd);
    s.gps_on = 0;
    fw_sim_run(&s, 2000);
    s.in.arm_in = 0;
    fw_sim_run(&s, 2000);
    s.batt_v = 0.0;
    fw_sim_run(&s, 60000);
    assert_int_equal(s.relay_seen, 0);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* Finding 1: thrown at power-on (no ground reference), 60 s of flight, landing, the autopilot
 * disarms at +2 s, unplugged at +4 s: nothing (old core: released at +7 s). */
static void test_thrown_at_power_on(void **u)
{
    fw_sim s;
    double gnd;
    (void)u;
    fw_sim_init(&s, T0);
    s.gps_period_ms = 1000;
    gnd = s.alt_m;
    fw_sim_arm_by_throw(&s);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.st.ground_set, 0);
    fw_sim_alt_ramp(&s, gnd + 60.0, 5.0);
    fw_sim_run(&s, 60000);
    land_at(&s, gnd + 3.0);
    fw_sim_run(&s, 2000);
    s.in.arm_in = 0;
    fw_sim_run(&s, 2000);
    s.batt_v = 0.0;
    fw_sim_run(&s, 30000);
    assert_int_equal(s.relay_seen, 0);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* Finding 1: the pilot forgot to disarm, the motor idles (0.15 g at 83 Hz, sampled at 50 Hz:
 * 17 Hz on the pins) for 10 min: is_flying clears (the old core never disarmed: every-loop
 * rest at 100 mg failed on the vibration), the board stays armed but inert: the switch
 * does nothing; then the autopilot disarms: DISARMED. */
static void test_motor_idle(void **u)
{
    fw_sim s;
    double gnd, t = 0.0;
    int i;
    (void)u;
    gnd = take_off(&s, 1000);
    land_at(&s, gnd);
    for (i = 0; i < 600000 / REC_LOOP_MS; i++, t += 0.02) {
        s.acc_g[0] = 0.15 * sin(2.0 * 3.14159265358979 * 83.0 * t);
        s.acc_g[2] = 1.0 + 0.15 * cos(2.0 * 3.14159265358979 * 83.0 * t + 0.4);
        if (i == 60000 / REC_LOOP_MS) s.rc_us = 2000;
        if (i == 70000 / REC_LOOP_MS) s.rc_us = 1000;
        fw_sim_step(&s);
        if (i == 15000 / REC_LOOP_MS) {
            assert_int_equal(s.st.flying, 0);
            assert_int_equal(s.st.state, REC_ST_ARMED);
        }
    }
    assert_int_equal(s.relay_seen, 0);
    assert_int_equal(s.st.flying, 0);
    s.in.arm_in = 0;
    fw_sim_run(&s, 500);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* A pack near 0 V while armed on the ground (not flying) is disconnected: fault and event,
 * never the battery trigger. */
static void test_pack_disconnected(void **u)
{
    fw_sim s;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_run(&s, 2000);
    s.in.arm_in = 1;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.st.flying, 0);
    s.batt_v = 0.0;
    fw_sim_run(&s, 10000);
    assert_int_equal(s.relay_seen, 0);
    assert_true(s.st.faults & REC_FAULT_BATT);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_BATT_DISCONNECTED), 1);
}

/* Finding 1: the car in GPS-take-off mode with one +60 m altitude fix while parked: the fix
 * is an outlier (the ground reference stays settled, it used to restart and let speed alone
 * arm), and the ride never arms. A 2 g / 100 ms jolt at 5 m/s does not arm either (it armed
 * takeoff_accel). */
static void test_car_glitch_jolt(void **u)
{
    fw_sim s;
    int32_t ref;
    int i;
    (void)u;
    fw_sim_init(&s, T0);
    s.p.arm_source = 1;
    fw_sim_reinit(&s);
    s.gps_on = 1;
    fw_sim_run(&s, 13000);
    assert_int_equal(s.st.ground_set, 1);
    ref = s.st.ground_alt_cm;
    s.alt_m += 60.0; /* one glitched fix */
    fw_sim_run(&s, 1000);
    s.alt_m -= 60.0;
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.ground_set, 1);
    assert_true(abs(s.st.ground_alt_cm - ref) < 20);
    s.speed_mps = 5.0; /* rolling at 5 m/s, a 2 g jolt */
    s.acc_g[0] = 2.0;
    fw_sim_run(&s, 100);
    s.acc_g[0] = 0.0;
    for (i = 0; i < 30; i++) {
        s.alt_m += 0.1;
        fw_sim_run(&s, 1000);
    }
    s.speed_mps = 20.0;
    for (i = 0; i < 200; i++) {
        s.alt_m += 0.4;
        fw_sim_run(&s, 1000);
    }
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    assert_int_equal(s.relay_seen, 0);
}

/* Finding 2: no reset flags (Optiboot without the hand-over) is a power-on: nothing is
 * restored, whatever the block says; with the watchdog flag the flight state comes back. */
static void test_reset_no_flags(void **u)
{
    fw_sim s;
    rec_keep k;
    (void)u;
    take_off(&s, 1000);
    rec_keep_save(&s.st, &k);
    assert_int_equal(fw_sim_restore(&s, &k, 0, 0, 0), 0);
    assert_int_equal(s.st.state, REC_ST_BOOT);
    assert_int_equal(fw_sim_restore(&s, &k, 0, REC_RST_WATCHDOG, 0), 1);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.st.flying, 1);
    /* armed after landing, the pack unplugged, no GPS, reset without flags: BOOT, then the
     * pack fault refuses arming (the old core restored ARMED and fired 3.00 s later) */
    take_off(&s, 1000);
    land_at(&s, s.st.ground_alt_cm / 100.0);
    fw_sim_run(&s, 12000);
    assert_int_equal(s.st.flying, 0);
    rec_keep_save(&s.st, &k);
    s.batt_v = 0.0;
    s.gps_on = 0;
    assert_int_equal(fw_sim_restore(&s, &k, 0, 0, s.in.now_ms), 0);
    fw_sim_run(&s, 20000);
    assert_int_equal(s.relay_seen, 0);
    assert_int_not_equal(s.st.state, REC_ST_ARMED);
    /* with the watchdog flag: ARMED restored, not flying: still nothing */
    take_off(&s, 1000);
    land_at(&s, s.st.ground_alt_cm / 100.0);
    fw_sim_run(&s, 12000);
    rec_keep_save(&s.st, &k);
    s.batt_v = 0.0;
    s.gps_on = 0;
    assert_int_equal(fw_sim_restore(&s, &k, 0, REC_RST_WATCHDOG, s.in.now_ms), 1);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.st.flying, 0);
    fw_sim_run(&s, 20000);
    assert_int_equal(s.relay_seen, 0);
}

/* Mutant "keep_sum no longer covers the detector fields": every byte of the block before the
 * sum is covered: flipping any one makes the restore refuse. */
static void test_keep_sum_covers_all(void **u)
{
    fw_sim s;
    rec_keep k, bad;
    size_t i;
    (void)u;
    take_off(&s, 200);
    rec_keep_save(&s.st, &k);
    assert_true(k.sink_n > 0);
    for (i = 0; i < offsetof(rec_keep, sum); i++) {
        bad = k;
        ((uint8_t *)&bad)[i] ^= 0x5AU;
        assert_int_equal(fw_sim_restore(&s, &bad, 0, REC_RST_WATCHDOG, 0), 0);
    }
    assert_int_equal(fw_sim_restore(&s, &k, 0, REC_RST_WATCHDOG, 0), 1);
}

/* Cruise at h_m over the ground reference, GGA every period_ms. */
static void cruise(fw_sim *s, uint32_t period_ms, double h_m)
{
    take_off(s, period_ms);
    fw_sim_alt_ramp(s, s->st.ground_alt_cm / 100.0 + h_m, 5.0);
    fw_sim_run(s, 10000);
}

/* Finding 3: a -25 m step of the GPS altitude in cruise does not release (sink fired at
 * +2.08 s): at 1, 5 and 10 Hz. */
static void test_sink_step(void **u)
{
    static const uint32_t periods[3] = {1000, 200, 100};
    fw_sim s;
    int k;
    (void)u;
    for (k = 0; k < 3; k++) {
        cruise(&s, periods[k], 60.0);
        s.alt_m -= 25.0;
        fw_sim_run(&s, 20000);
        assert_int_equal(s.st.state, REC_ST_ARMED);
        assert_int_equal(s.relay_seen, 0);
    }
}

/* A sink at rate_mps from now; GGA every period; one fix dropped `drop` s after the onset
 * (0: none). Returns the latency to the sink trigger, ms (0 if none within 15 s). */
static uint32_t sink_latency(uint32_t period_ms, double rate_mps, double drop_s)
{
    fw_sim s;
    rec_event ev;
    uint32_t t0;
    double a0;
    int dropped = 0;
    cruise(&s, period_ms, 115.0); /* below the 120 m ceiling */
    s.p.tumble_rate_dps = 0;
    t0 = s.in.now_ms;
    a0 = s.alt_m;
    while (s.in.now_ms - t0 < 15000U && s.st.state == REC_ST_ARMED) {
        double t = (s.in.now_ms - t0) / 1000.0;
        s.alt_m = a0 - rate_mps * t;
        if (drop_s > 0 && !dropped && t >= drop_s && s.in.now_ms == s.gps_next_ms) {
            s.gps_next_ms += period_ms; /* this GGA is lost */
            dropped = 1;
        }
        fw_sim_step(&s);
    }
    if (s.st.state == REC_ST_ARMED) return 0;
    fw_find_event(&s.st, REC_ST_TRIGGERED, &ev);
    assert_int_equal(ev.cause, REC_CAUSE_SINK);
    return ev.time_ms - t0;
}

/* Finding 3: the same latency at 1, 5 and 10 Hz; one lost GGA at 1 Hz does not wipe the
 * history (10 m/s: caught at 7.54 s instead of 4.08 s before); the threshold is strict
 * (7.5 m/s never, 7.6 m/s does: the mutant '>' -> '>=' of the sink comparison). */
static void test_sink_rates_and_threshold(void **u)
{
    uint32_t l1, l5, l10, l1d, lo, hi;
    (void)u;
    l1 = sink_latency(1000, 10.0, 0);
    l5 = sink_latency(200, 10.0, 0);
    l10 = sink_latency(100, 10.0, 0);
    l1d = sink_latency(1000, 10.0, 2.0);
    printf("  sink 10 m/s: caught after %u / %u / %u ms at 1 / 5 / 10 Hz, %u ms at 1 Hz with "
           "one GGA lost\n",
           (unsigned)l1, (unsigned)l5, (unsigned)l10, (unsigned)l1d);
    assert_true(l1 > 0 && l5 > 0 && l10 > 0 && l1d > 0);
    lo = l1 < l5 ? (l1 < l10 ? l1 : l10) : (l5 < l10 ? l5 : l10);
    hi = l1 > l5 ? (l1 > l10 ? l1 : l10) : (l5 > l10 ? l5 : l10);
    assert_true(hi - lo <= 1100U);
    assert_true(hi <= 5200U);
    assert_true(l1d <= l1 + 1000U);
    assert_int_equal(sink_latency(1000, 7.5, 0), 0);
    assert_true(sink_latency(1000, 7.6, 0) > 0);
}

/* Findings 4 and 5: an invalid set, EEPROM defaults and memory guards refuse arming (event
 * arm_refused, LED fault code); on EEPROM defaults the servo gets no pulses (a reversed
 * servo's open may be the defaults' closed 1000 us). */
static void test_prearm_refusals(void **u)
{
    fw_sim s;
    (void)u;
    /* EEPROM defaults */
    fw_sim_init(&s, T0);
    rec_note_ee(&s.st, T0, REC_EE_SUM_BAD);
    fw_sim_run(&s, 2000);
    assert_int_equal(s.out.servo_pulse_us, 0);
    s.in.arm_in = 1;
    fw_sim_run(&s, 2000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_ARM_REFUSED), 1);
    /* a successful save clears it: armed, the servo closed again */
    rec_note_ee(&s.st, s.in.now_ms, REC_EE_OK);
    fw_sim_run(&s, 500);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.out.servo_pulse_us, s.p.servo_closed_us);
    /* an invalid set (console or a corrupted live copy re-validated) */
    fw_sim_init(&s, T0);
    s.p.ff_thresh_mg = 800;
    s.p.ff_hyst_mg = 300;
    fw_sim_reinit(&s);
    assert_true(s.st.faults & REC_FAULT_PARAM);
    s.in.arm_in = 1;
    fw_sim_run(&s, 3000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    /* the stack canary: logged, no arming; the live parameters: logged until reloaded */
    fw_sim_init(&s, T0);
    fw_sim_run(&s, 2000);
    rec_mem_fault(&s.st, s.in.now_ms, REC_MEM_CANARY);
    assert_true(s.st.faults & REC_FAULT_MEM);
    assert_int_equal(fw_count_cause(&s.st, REC_CAUSE_MEM_FAULT), 1);
    s.in.arm_in = 1;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    fw_sim_init(&s, T0);
    fw_sim_run(&s, 2000);
    rec_mem_fault(&s.st, s.in.now_ms, REC_MEM_PARAMS);
    assert_true(s.st.faults & REC_FAULT_PARAM);
    rec_params_changed(&s.p, &s.st); /* reloaded: valid */
    assert_false(s.st.faults & REC_FAULT_PARAM);
    s.in.arm_in = 1;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* the self-test failed: refused */
    fw_sim_boot_acc(&s, T0, 0, -1, -1);
    s.in.arm_in = 1;
    fw_sim_run(&s, 1000);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
}

/* The arming input: debounced (arm_in_ms), a console disarm needs 'not flying' and then a
 * release of the input before it arms again; a broken wire in flight (input open) does not
 * disarm while flying, and a fall is still caught. */
static void test_arm_input(void **u)
{
    fw_sim s;
    uint32_t t0;
    (void)u;
    fw_sim_init(&s, T0);
    fw_sim_run(&s, 2000);
    s.in.arm_in = 1;
    fw_sim_run(&s, 180);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    fw_sim_run(&s, 40);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(rec_disarm(&s.p, &s.st, s.in.now_ms), 0);
    assert_int_equal(s.st.state, REC_ST_DISARMED);
    fw_sim_run(&s, 2000);
    assert_int_equal(s.st.state, REC_ST_DISARMED); /* the input must be released first */
    s.in.arm_in = 0;
    fw_sim_run(&s, 100);
    s.in.arm_in = 1;
    fw_sim_run(&s, 300);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    /* flying: the console cannot disarm, the wire breaks: still armed, a fall is caught */
    take_off(&s, 1000);
    assert_int_equal(rec_disarm(&s.p, &s.st, s.in.now_ms), 1);
    s.in.arm_in = 0;
    fw_sim_run(&s, 30000);
    assert_int_equal(s.st.state, REC_ST_ARMED);
    assert_int_equal(s.st.flying, 1);
    s.acc_g[2] = 0.0;
    t0 = s.in.now_ms;
    fw_sim_run_until(&s, REC_ST_MOTOR_CUT, 1500);
    assert_int_equal(s.st.state, REC_ST_MOTOR_CUT);
    assert_int_equal(s.st.first_cause, REC_CAUSE_FREEFALL);
    assert_true(s.in.now_ms - t0 <= 800U); /* 0.55 s of free fall, as with the input */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hill_landing),
        cmocka_unit_test(test_gps_lost_at_touchdown),
        cmocka_unit_test(test_thrown_at_power_on),
        cmocka_unit_test(test_motor_idle),
        cmocka_unit_test(test_pack_disconnected),
        cmocka_unit_test(test_car_glitch_jolt),
        cmocka_unit_test(test_reset_no_flags),
        cmocka_unit_test(test_keep_sum_covers_all),
        cmocka_unit_test(test_sink_step),
        cmocka_unit_test(test_sink_rates_and_threshold),
        cmocka_unit_test(test_prearm_refusals),
        cmocka_unit_test(test_arm_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
