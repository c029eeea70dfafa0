/* fwl_sil: SIL at the pin level (pins as PIL shows them: RC pulses in 50 Hz frames, the servo
 * width reaching D9 at the next 20 ms Timer1 frame after the command). The scripted sequence of fwl_script.h gives the relay and
 * then the servo open at the times the firmware's documented behaviour predicts (IIR filter
 * delay + batt_persist_ms 3000 ms, then cut_delay_ms 500 ms), within one loop period
 * (20 ms); trigger "battery"; events boot -> disarmed -> armed -> triggered -> motor_cut ->
 * deploy -> deployed. Also: ADC count conversion, outputs before the first loop, operator
 * trigger through the RC pulse, firmware clock = simulated time. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "fwl_script.h"

static void test_adc_counts(void **state)
{
    (void)state;
    assert_int_equal(cs_fw_adc_counts(0.0), 0);
    assert_int_equal(cs_fw_adc_counts(-5.0), 0);
    assert_int_equal(cs_fw_adc_counts(2500.0), 512);
    assert_int_equal(cs_fw_adc_counts(3150.0), 645);   /* floor(645.12) */
    assert_int_equal(cs_fw_adc_counts(4.8828125), 1);  /* exactly one LSB */
    assert_int_equal(cs_fw_adc_counts(4.88), 0);
    assert_int_equal(cs_fw_adc_counts(4999.0), 1023);
    assert_int_equal(cs_fw_adc_counts(5000.0), 1023);  /* clamped */
    assert_int_equal(cs_fw_adc_counts(6000.0), 1023);
}

static void test_idle_outputs(void **state)
{
    char err[128];
    cs_fw *fw = cs_fw_create(CS_FW_SIL, NULL, err, sizeof err);
    int relay = -1, led = -1;
    double servo = -1;
    (void)state;
    assert_non_null(fw);
    cs_fw_read_outputs(fw, &relay, &servo, &led);
    assert_int_equal(relay, 0);
    assert_true(fabs(servo - 1000.0) < 1e-9);
    assert_string_equal(cs_fw_trigger(fw), "none");
    assert_int_equal(cs_fw_events(fw, NULL, 0), 2); /* reset_power, ee_defaults */
    assert_int_equal(cs_fw_advance_to(fw, 1.5), 0);
    assert_true(fabs(cs_fw_mcu_seconds(fw) - 1.5) < 1e-12);
    assert_string_equal(cs_fw_kind_name(fw), "sil");
    cs_fw_destroy(fw);
}

static void test_battery_sequence(void **state)
{
    char err[128];
    cs_fw *fw = cs_fw_create(CS_FW_SIL, NULL, err, sizeof err);
    fwl_script sc = {1, 5.003, -1, 10.5, 0.001};
    fwl_result r;
    double exp_relay = fwl_expected_batt_relay_s(5.003);
    static const char *const to[] = {"disarmed", "armed", "triggered", "motor_cut", "deploy", "deployed"};
    int i, n;
    cs_fw_event tr[16];
    (void)state;
    assert_non_null(fw);
    assert_int_equal(fwl_run(fw, &sc, &r), 0);
    fwl_print("sil battery", &r);
    printf("expected: relay %.3f s, servo open command %.3f s, on D9 %.4f s (tolerance 0.020 s)\n",
           exp_relay, exp_relay + 0.5, fwl_servo_pin_s(exp_relay + 0.5));
    assert_true(fabs(r.relay_s - exp_relay) <= 0.020);
    assert_true(fabs(r.servo_s - fwl_servo_pin_s(exp_relay + 0.5)) <= 0.020);
    assert_string_equal(r.trigger, "battery");
    /* 9 events: the 6 transitions plus reset_power (a configured board: its parameter image
     * in EEPROM), flying (the push) and home_late (first good fix after arming) */
    assert_int_equal(r.n_ev, 9);
    for (i = 0, n = 0; i < r.n_ev; i++) {
        if (r.ev[i].from == r.ev[i].to) {
            assert_true(!strcmp(r.ev[i].cause_name, "home_late") ||
                        !strcmp(r.ev[i].cause_name, "reset_power") ||
                        !strcmp(r.ev[i].cause_name, "flying"));
            continue;
        }
        assert_string_equal(r.ev[i].to_name, to[n]);
        tr[n++] = r.ev[i];
    }
    assert_int_equal(n, 6);
    assert_int_equal(tr[0].time_ms, 1000);            /* boot_ms */
    /* the autopilot's armed output from 1.5 s, arm_in_ms 200 ms */
    assert_in_range(tr[1].time_ms, 1700, 1720);
    assert_string_equal(tr[1].cause_name, "arm_input");
    assert_string_equal(tr[2].cause_name, "battery");
    assert_int_equal(tr[5].time_ms - tr[4].time_ms, 1000); /* servo_travel_ms */
    cs_fw_destroy(fw);
}

static void test_operator_sequence(void **state)
{
    char err[128];
    cs_fw *fw = cs_fw_create(CS_FW_SIL, NULL, err, sizeof err);
    fwl_script sc = {0, -1, 4.0101, 6.0, 0.001};
    fwl_result r;
    (void)state;
    assert_non_null(fw);
    assert_int_equal(fwl_run(fw, &sc, &r), 0);
    fwl_print("sil operator", &r);
    /* the command at 4.0101 s goes out with the RC frame starting 4.0305 s (frames every
     * 20 ms from 0.5 ms); the pulse ends 4.0325 s, the 4040 ms loop samples it; persist
     * op_persist_ms 500 ms -> relay 4.540 s; servo open cut_delay_ms later, next D9 frame */
    assert_true(fabs(r.relay_s - 4.540) <= 0.020);
    assert_true(fabs(r.servo_s - fwl_servo_pin_s(5.040)) <= 0.020);
    assert_string_equal(r.trigger, "operator");
    cs_fw_destroy(fw);
}

/* cs_fw_set_param: unknown name, out of range, an invalid combination and a set after the
 * firmware started are refused with a message naming the parameter; a valid one is applied
 * (no ee_defaults: the set is the EEPROM image). cs_fw_reset refuses a cause of 0. */
static void test_params_and_reset_errors(void **state)
{
    char err[256];
    cs_fw *fw = cs_fw_create(CS_FW_SIL, NULL, err, sizeof err);
    cs_fw_event ev[16];
    int n, i;
    (void)state;
    assert_non_null(fw);
    assert_int_equal(cs_fw_set_param(fw, "no_such", 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "no_such"));
    assert_int_equal(cs_fw_set_param(fw, "rbat_low_mv", 100, err, sizeof err), -1);
    assert_non_null(strstr(err, "3000..20000"));
    assert_int_equal(cs_fw_set_param(fw, "ff_thresh_mg", 800, err, sizeof err), -1);
    assert_non_null(strstr(err, "ff_thresh_mg"));
    assert_int_equal(cs_fw_set_param(fw, "rbat_enable", 1, err, sizeof err), 0);
    n = cs_fw_events(fw, ev, 16);
    for (i = 0; i < n; i++)
        assert_string_not_equal(ev[i].cause_name, "ee_defaults");
    assert_int_equal(cs_fw_reset(fw, 0), -1);
    assert_int_equal(cs_fw_reset(fw, 0x10), -1);
    assert_int_equal(cs_fw_advance_to(fw, 0.1), 0);
    assert_int_equal(cs_fw_set_param(fw, "rbat_enable", 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "after the firmware started"));
    assert_int_equal(cs_fw_reset(fw, 0x08), 0);
    assert_int_equal(cs_fw_advance_to(fw, 0.2), 0);
    n = cs_fw_events(fw, ev, 16);
    assert_string_equal(ev[n - 1].cause_name, "reset_watchdog");
    assert_true(fabs(ev[n - 1].t_s - (0.1 + 0.00287)) < 1e-9); /* the new clock's 0 */
    cs_fw_destroy(fw);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_adc_counts),
        cmocka_unit_test(test_idle_outputs),
        cmocka_unit_test(test_battery_sequence),
        cmocka_unit_test(test_operator_sequence),
        cmocka_unit_test(test_params_and_reset_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
