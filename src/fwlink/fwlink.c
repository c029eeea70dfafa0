/* Firmware-in-the-loop link: common pin state, UART queue, and the SIL back end. */
#include "fwlink_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

uint16_t cs_fw_adc_counts(double mv)
{
    double c;
    if (!(mv > 0.0)) /* also NaN */
        return 0;
    c = floor(mv * 1024.0 / 5000.0);
    return c >= 1023.0 ? 1023 : (uint16_t)c;
}

/* --- UART queue --- */

int cs_fw_q_peek(const cs_fw *fw, cs_fw_byte *b)
{
    if (fw->q_len == 0)
        return 0;
    *b = fw->q[fw->q_head];
    return 1;
}

void cs_fw_q_pop(cs_fw *fw)
{
    if (fw->q_len == 0)
        return;
    fw->q_head = (fw->q_head + 1) % fw->q_cap;
    fw->q_len--;
}

static int q_push(cs_fw *fw, uint8_t b, double t_s)
{
    if (fw->q_len == fw->q_cap) {
        size_t ncap = fw->q_cap ? fw->q_cap * 2 : 1024, i;
        cs_fw_byte *nq = malloc(ncap * sizeof *nq);
        if (!nq)
            return -1;
        for (i = 0; i < fw->q_len; i++)
            nq[i] = fw->q[(fw->q_head + i) % fw->q_cap];
        free(fw->q);
        fw->q = nq;
        fw->q_cap = ncap;
        fw->q_head = 0;
    }
    fw->q[(fw->q_head + fw->q_len) % fw->q_cap] = (cs_fw_byte){b, t_s};
    fw->q_len++;
    return 0;
}

/* --- public interface --- */

cs_fw *cs_fw_create(cs_fw_kind kind, const char *elf_path, char *err, size_t errsz)
{
    cs_fw *fw;
    if (err && errsz)
        err[0] = 0;
    if (kind != CS_FW_SIL && kind != CS_FW_PIL) {
        if (err)
            snprintf(err, errsz, "fwlink: unknown firmware kind %d", (int)kind);
        return NULL;
    }
    fw = calloc(1, sizeof *fw);
    if (!fw) {
        if (err)
            snprintf(err, errsz, "fwlink: out of memory");
        return NULL;
    }
    fw->kind = kind;
    rec_params_default(&fw->p);
    rec_init(&fw->p, &fw->st);
    {
        /* as the AVR main on a fresh simavr board: power-on reset (no saved state) and a
         * blank EEPROM (defaults, said loudly): the same first two events as PIL */
        rec_keep none;
        memset(&none, 0, sizeof none);
        rec_keep_restore(&fw->p, &fw->st, &none, REC_RST_POWER, 0);
        rec_note_ee(&fw->st, 0, REC_EE_BLANK);
    }
    fw->out.relay = 0;
    fw->out.servo_pulse_us = fw->p.servo_closed_us;
    fw->out.led = 0;
    fw->rc_frame_s = CS_FW_RC_PHASE_S;
    fw->rc_pend_end_s = -1.0;
    fw->rc_meas_end_s = -1.0;
    fw->servo_pin_us = fw->servo_cmd_us = fw->p.servo_closed_us;
    fw->servo_frame_s = CS_FW_SERVO_PHASE_S;
    if (kind == CS_FW_PIL) {
        fw->pil = cs_fw_pil_create(fw, elf_path, err, errsz);
        if (!fw->pil) {
            free(fw);
            return NULL;
        }
    }
    return fw;
}

void cs_fw_destroy(cs_fw *fw)
{
    if (!fw)
        return;
    if (fw->pil)
        cs_fw_pil_destroy(fw->pil);
    free(fw->q);
    free(fw);
}

const char *cs_fw_kind_name(const cs_fw *fw)
{
    return fw->kind == CS_FW_PIL ? "pil" : "sil";
}

void cs_fw_set_adc_mv(cs_fw *fw, int channel, double mv)
{
    if (channel < 0 || channel > 3)
        return;
    fw->adc_mv[channel] = mv;
    if (fw->pil)
        cs_fw_pil_set_adc(fw->pil, channel, mv);
}

void cs_fw_uart_rx(cs_fw *fw, const uint8_t *bytes, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double start = fw->line_free_s > fw->t_s ? fw->line_free_s : fw->t_s;
        double end = start + CS_FW_BYTE_S;
        if (q_push(fw, bytes[i], end) != 0)
            break; /* out of memory: the rest is lost like on an overrun line */
        fw->line_free_s = end;
    }
    if (fw->pil)
        cs_fw_pil_uart_kick(fw->pil);
}

void cs_fw_set_rc_pulse_us(cs_fw *fw, double us)
{
    fw->rc_us = us;
}

/* The D2 waveform as SIL sees it, mirroring PIL: a pulse of the width set at each 50 Hz frame
 * start (CS_FW_RC_PHASE_S + k * 20 ms); the HAL reports the last complete pulse, whole us,
 * or 0 when none ended within REC_HAL_RC_TIMEOUT_MS. */
static void sil_rc_run(cs_fw *fw, double t_s)
{
    const double eps = 1e-9;
    for (;;) {
        if (fw->rc_pend_end_s >= 0 && fw->rc_pend_end_s <= t_s + eps &&
            (fw->rc_pend_end_s <= fw->rc_frame_s)) {
            fw->rc_meas_us = fw->rc_pend_us;
            fw->rc_meas_end_s = fw->rc_pend_end_s;
            fw->rc_pend_end_s = -1.0;
            continue;
        }
        if (fw->rc_frame_s > t_s + eps)
            break;
        if (fw->rc_us > 0.0) {
            double us = fw->rc_us > 19000.0 ? 19000.0 : fw->rc_us;
            fw->rc_pend_us = us;
            fw->rc_pend_end_s = fw->rc_frame_s + us * 1e-6;
        }
        fw->rc_frame_s += CS_FW_RC_FRAME_S;
    }
}

static uint16_t sil_rc_us(const cs_fw *fw, uint32_t now_ms)
{
    uint32_t end_ms;
    if (fw->rc_meas_end_s < 0)
        return 0;
    end_ms = (uint32_t)floor((fw->rc_meas_end_s - CS_FW_CLOCK_START_S) * 1000.0 + 1e-9);
    if ((uint32_t)(now_ms - end_ms) > (uint32_t)(CS_FW_RC_TIMEOUT_S * 1000.0 + 0.5))
        return 0;
    return (uint16_t)floor(fw->rc_meas_us + 1e-9);
}

/* D9 in SIL: the firmware's command (clamped 500..2500 us like rec_hal_set_servo_us) reaches
 * the pin at the next Timer1 frame start (OCR1A is double-buffered to BOTTOM). */
static void sil_servo_run(cs_fw *fw, double t_s)
{
    while (fw->servo_frame_s <= t_s + 1e-9) {
        fw->servo_pin_us = fw->servo_cmd_us;
        fw->servo_frame_s += CS_FW_SERVO_FRAME_S;
    }
}

/* The AVR wakes on the millisecond tick of now_ms, drains the UART ring, then converts A0..A3
 * (4 x 104 us) and runs rec_update: its decisions for now_ms appear on the pins about 0.5 ms
 * after the tick, and pin changes made at the tick itself are still sampled. SIL runs the
 * update of now_ms once simulated time has passed now_ms + CS_FW_SIL_SAMPLE_S. */
#define CS_FW_SIL_SAMPLE_S 0.0005

static int sil_advance(cs_fw *fw, double t_s)
{
    const double eps = 1e-9;
    cs_fw_byte b;
    for (;;) {
        double t_loop = (double)fw->next_loop_ms / 1000.0 + CS_FW_CLOCK_START_S;
        rec_inputs in;
        int ch;
        if (t_loop + CS_FW_SIL_SAMPLE_S > t_s + eps)
            break;
        /* the AVR main loop drains the UART ring before each update */
        while (cs_fw_q_peek(fw, &b) && b.t_s <= t_loop + eps) {
            rec_gps_feed_byte(&fw->st, b.b);
            cs_fw_q_pop(fw);
        }
        sil_rc_run(fw, t_loop);
        sil_servo_run(fw, t_loop + CS_FW_SIL_SAMPLE_S);
        in.now_ms = (uint32_t)fw->next_loop_ms;
        for (ch = 0; ch < 4; ch++)
            in.adc[ch] = cs_fw_adc_counts(fw->adc_mv[ch]);
        in.rc_pulse_us = sil_rc_us(fw, in.now_ms);
        /* the HAL's bandgap reading: 1.1 V against the 5 V AVcc, as simavr's ADC gives it */
        in.adc_bg = cs_fw_adc_counts(1100.0);
        rec_update(&fw->p, &fw->st, &in, &fw->out);
        fw->servo_cmd_us = fw->out.servo_pulse_us < 500    ? 500
                           : fw->out.servo_pulse_us > 2500 ? 2500
                                                           : fw->out.servo_pulse_us;
        fw->next_loop_ms += REC_LOOP_MS;
    }
    while (cs_fw_q_peek(fw, &b) && b.t_s <= t_s + eps) {
        rec_gps_feed_byte(&fw->st, b.b);
        cs_fw_q_pop(fw);
    }
    sil_rc_run(fw, t_s);
    sil_servo_run(fw, t_s);
    return 0;
}

int cs_fw_advance_to(cs_fw *fw, double t_s)
{
    int rc;
    if (!(t_s > fw->t_s))
        return 0;
    rc = fw->pil ? cs_fw_pil_advance(fw->pil, t_s) : sil_advance(fw, t_s);
    fw->t_s = t_s;
    return rc;
}

void cs_fw_read_outputs(const cs_fw *fw, int *relay, double *servo_pulse_us, int *led)
{
    int r, l;
    double s;
    if (fw->pil) {
        cs_fw_pil_outputs(fw->pil, &r, &s, &l);
    } else {
        r = fw->out.relay != 0;
        s = fw->servo_pin_us;
        l = fw->out.led != 0;
    }
    if (relay)
        *relay = r;
    if (servo_pulse_us)
        *servo_pulse_us = s;
    if (led)
        *led = l;
}

const char *cs_fw_trigger(const cs_fw *fw)
{
    rec_state tmp; /* only first_cause is read by rec_trigger_name */
    if (!fw->pil)
        return rec_trigger_name(&fw->st);
    memset(&tmp, 0, sizeof tmp);
    tmp.first_cause = (uint8_t)cs_fw_pil_first_cause(fw->pil);
    return rec_trigger_name(&tmp);
}

int cs_fw_events(const cs_fw *fw, cs_fw_event *out, int max)
{
    int n, i;
    rec_event e;
    if (fw->pil)
        return cs_fw_pil_events(fw->pil, out, max);
    n = rec_event_count(&fw->st);
    for (i = 0; i < n && i < max; i++) {
        rec_event_get(&fw->st, (uint8_t)i, &e);
        out[i].time_ms = e.time_ms;
        out[i].from = e.from;
        out[i].to = e.to;
        out[i].cause = e.cause;
        out[i].from_name = rec_state_name(e.from);
        out[i].to_name = rec_state_name(e.to);
        out[i].cause_name = rec_cause_name(e.cause);
    }
    return n;
}

double cs_fw_mcu_seconds(const cs_fw *fw)
{
    return fw->pil ? cs_fw_pil_seconds(fw->pil) : fw->t_s;
}
