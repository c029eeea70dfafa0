/* fwl_pil: PIL (simavr running build/firmware/recovery.elf) through the same pins as SIL.
 * The scripted sequences of fwl_script.h (battery with a GPS stream; operator RC command)
 * give the same relay / servo decisions, trigger name and event log (states and causes) as
 * SIL, with pin times and event times within one firmware loop period (20 ms) of SIL.
 * Prints the PIL speed (simulated MCU seconds per wall second; goal >= 2x, not asserted). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "fwl_script.h"
#include "fwlink_layout_decl.h"
#include "sensors.h"

static double compare(const char *name, const fwl_script *sc, const char *trigger)
{
    double relay_pil;
    char err[256];
    cs_fw *sil = cs_fw_create(CS_FW_SIL, NULL, err, sizeof err);
    cs_fw *pil = cs_fw_create(CS_FW_PIL, NULL, err, sizeof err);
    fwl_result rs, rp;
    int i;
    if (!pil)
        printf("PIL: %s\n", err);
    assert_non_null(sil);
    assert_non_null(pil);
    assert_string_equal(cs_fw_kind_name(pil), "pil");
    assert_int_equal(fwl_run(sil, sc, &rs), 0);
    assert_int_equal(fwl_run(pil, sc, &rp), 0);
    printf("[%s]\n", name);
    fwl_print("sil", &rs);
    fwl_print("pil", &rp);
    printf("pil speed: %.1f s MCU time in %.3f s wall = %.1f x real time\n", rp.mcu_s, rp.wall_s,
           rp.mcu_s / rp.wall_s);
    printf("sil - pil: relay %+.3f s, servo %+.3f s (tolerance 0.020 s)\n", rs.relay_s - rp.relay_s,
           rs.servo_s - rp.servo_s);
    assert_true(fabs(rp.mcu_s - sc->end_s) < 1e-6);
    assert_true(rs.relay_s > 0 && rp.relay_s > 0);
    assert_true(rs.servo_s > 0 && rp.servo_s > 0);
    assert_true(fabs(rs.relay_s - rp.relay_s) <= 0.020);
    assert_true(fabs(rs.servo_s - rp.servo_s) <= 0.020);
    assert_string_equal(rs.trigger, trigger);
    assert_string_equal(rp.trigger, trigger);
    assert_true(fabs(rp.servo_us_end - 2000.0) <= 1.0); /* measured D9 width, open */
    assert_int_equal(rp.relay_on_at_end, 1);
    assert_int_equal(rs.n_ev, rp.n_ev);
    for (i = 0; i < rs.n_ev; i++) {
        assert_int_equal(rs.ev[i].from, rp.ev[i].from);
        assert_int_equal(rs.ev[i].to, rp.ev[i].to);
        assert_int_equal(rs.ev[i].cause, rp.ev[i].cause);
        assert_true(abs((int)rs.ev[i].time_ms - (int)rp.ev[i].time_ms) <= 20);
    }
    relay_pil = rp.relay_s;
    cs_fw_destroy(sil);
    cs_fw_destroy(pil);
    return relay_pil;
}

static void test_battery_sil_vs_pil(void **state)
{
    fwl_script sc = {1, 5.003, -1, 10.5, 0.001};
    double relay = compare("battery, GPS stream", &sc, "battery");
    (void)state;
    assert_true(fabs(relay - fwl_expected_batt_relay_s(5.003)) <= 0.020);
}

static void test_operator_sil_vs_pil(void **state)
{
    fwl_script sc = {1, -1, 4.0101, 6.0, 0.001};
    (void)state;
    compare("operator RC command", &sc, "operator");
}

static void test_idle_and_errors(void **state)
{
    char err[256];
    cs_fw *fw = cs_fw_create(CS_FW_PIL, "/nonexistent/recovery.elf", err, sizeof err);
    int relay = -1, led = -1;
    double servo = 0;
    (void)state;
    assert_null(fw);
    assert_non_null(strstr(err, "/nonexistent/recovery.elf"));
    fw = cs_fw_create(CS_FW_PIL, NULL, err, sizeof err);
    assert_non_null(fw);
    assert_int_equal(cs_fw_advance_to(fw, 0.5), 0);
    cs_fw_read_outputs(fw, &relay, &servo, &led);
    assert_int_equal(relay, 0);
    assert_true(fabs(servo - 1000.0) <= 1.0); /* closed pulses on D9 from power-on */
    assert_string_equal(cs_fw_trigger(fw), "none");
    assert_int_equal(cs_fw_events(fw, NULL, 0), 2); /* in BOOT: reset_power, ee_defaults */
    assert_true(fabs(cs_fw_mcu_seconds(fw) - 0.5) < 1e-6);
    cs_fw_destroy(fw);
}

/* Truth -> sensor models -> the same pins into SIL and PIL side by side: on the ground 3 s,
 * hand launch (2.5 g forward for 0.3 s), level flight at 12 m/s east, free fall (0 g) from
 * 6.0 s. GPS 5 Hz with noise, accelerometer noise and bias (seed 7): both firmwares see
 * identical pin values; expected trigger "freefall" after the 553 ms persistence
 * (sqrt(2 * 1.5 m / g)); SIL and PIL relay / servo within 20 ms of each other. */
static void test_sensor_freefall_sil_vs_pil(void **state)
{
    char err[256];
    cs_sensor_params sp;
    cs_sensors sen;
    cs_fw *fw[2];
    double relay_s[2] = {-1, -1}, servo_s[2] = {-1, -1}, x = 0, t0 = fwl_wall(), wall;
    uint8_t b[512];
    size_t n;
    long k;
    int i;
    (void)state;
    cs_sensor_params_default(&sp);
    sp.seed = 7;
    assert_int_equal(cs_sensors_init(&sen, &sp, err, sizeof err), 0);
    fw[0] = cs_fw_create(CS_FW_SIL, NULL, err, sizeof err);
    fw[1] = cs_fw_create(CS_FW_PIL, NULL, err, sizeof err);
    assert_non_null(fw[0]);
    assert_non_null(fw[1]);
    for (k = 0; k <= 8000; k++) {
        cs_sensor_truth tr;
        cs_sensor_pins pins;
        double t = k * 0.001;
        memset(&tr, 0, sizeof tr);
        tr.t_s = t;
        tr.f_body_mps2[2] = t < 6.0 ? CS_SENSOR_G0 : 0.0;
        tr.f_body_mps2[0] = (t >= 3.0 && t < 3.3) ? 2.5 * CS_SENSOR_G0 : 0.0;
        if (t >= 3.0)
            tr.vel_enu_mps[0] = 12.0;
        x += tr.vel_enu_mps[0] * 0.001;
        cs_sensor_enu_to_geodetic(47.3977, 8.5456, 410.0, x, 0.0, t >= 3.0 ? 10.0 : 0.0,
                                  &tr.lat_deg, &tr.lon_deg, &tr.alt_msl_m);
        tr.batt_soc = 0.8;
        tr.motor_current_A = t >= 3.0 && t < 6.0 ? 15.0 : 0.5;
        tr.rc_pulse_us = 1000.0;
        tr.gps_available = 1;
        cs_sensors_step(&sen, &tr, &pins, b, sizeof b, &n);
        for (i = 0; i < 2; i++) {
            int relay, led, ch;
            double servo;
            for (ch = 0; ch < 4; ch++)
                cs_fw_set_adc_mv(fw[i], ch, pins.adc_mv[ch]);
            cs_fw_set_rc_pulse_us(fw[i], pins.rc_pulse_us);
            cs_fw_uart_rx(fw[i], b, n);
            assert_int_equal(cs_fw_advance_to(fw[i], t), 0);
            cs_fw_read_outputs(fw[i], &relay, &servo, &led);
            if (relay && relay_s[i] < 0)
                relay_s[i] = t;
            if (servo > 1500 && servo_s[i] < 0)
                servo_s[i] = t;
        }
    }
    wall = fwl_wall() - t0;
    printf("[sensors -> pins, free fall from 6.000 s]\n");
    for (i = 0; i < 2; i++) {
        cs_fw_event ev[16];
        int m = cs_fw_events(fw[i], ev, 16), j;
        printf("%s: relay %.3f s, servo open %.3f s, trigger %s\n", cs_fw_kind_name(fw[i]),
               relay_s[i], servo_s[i], cs_fw_trigger(fw[i]));
        for (j = 0; j < m && j < 16; j++)
            printf("  %6u ms %-9s -> %-9s %s\n", ev[j].time_ms, ev[j].from_name, ev[j].to_name,
                   ev[j].cause_name);
        assert_string_equal(cs_fw_trigger(fw[i]), "freefall");
        /* first 0 g sample at the 6020 ms loop (sampled 0.5 ms after the tick), + 553 ms */
        assert_true(relay_s[i] >= 6.553 && relay_s[i] <= 6.553 + 0.040);
    }
    printf("sil+pil lockstep: 8.0 s in %.3f s wall\n", wall);
    assert_true(fabs(relay_s[0] - relay_s[1]) <= 0.020);
    assert_true(fabs(servo_s[0] - servo_s[1]) <= 0.020);
    cs_fw_destroy(fw[0]);
    cs_fw_destroy(fw[1]);
    cs_sensors_free(&sen);
}

/* The host's pack(1) copy of rec_state has the size avr-gcc gave the firmware's `state`
 * (avr-nm -S); skipped when avr-nm is not installed. */
static void test_avr_layout(void **state)
{
    const char *elf = getenv("CHUTESIM_FW_ELF");
    char cmd[600], line[256];
    unsigned long addr, size = 0;
    char kind, name[64];
    FILE *f;
    (void)state;
    if (!elf || !elf[0])
        elf = "build/firmware/recovery.elf";
    snprintf(cmd, sizeof cmd, "avr-nm -S '%s' 2>/dev/null", elf);
    f = popen(cmd, "r");
    if (!f)
        skip();
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "%lx %lx %c %63s", &addr, &size, &kind, name) == 4 &&
            strcmp(name, "state") == 0)
            break;
        else
            size = 0;
    pclose(f);
    if (!size)
        skip();
    printf("rec_state: AVR %lu bytes, host pack(1) %zu bytes\n", size, cs_fw_avr_rec_layout()->state_size);
    assert_int_equal(size, cs_fw_avr_rec_layout()->state_size);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_avr_layout),
        cmocka_unit_test(test_idle_and_errors),
        cmocka_unit_test(test_battery_sil_vs_pil),
        cmocka_unit_test(test_operator_sil_vs_pil),
        cmocka_unit_test(test_sensor_freefall_sil_vs_pil),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
