/* Firmware-in-the-loop link: the public interface over the shared pins (fwlink_pins.c) and
 * one back end from the table of operations (SIL fwlink_sil.c, PIL fwlink_pil.c). */
#include "fwlink_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const cs_fw_ops *const k_backends[] = {[CS_FW_SIL] = &cs_fw_sil_ops,
                                              [CS_FW_PIL] = &cs_fw_pil_ops};

cs_fw *cs_fw_create(cs_fw_kind kind, const char *elf_path, char *err, size_t errsz)
{
    cs_fw *fw;
    rec_params p;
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
    fw->ops = k_backends[kind];
    rec_params_default(&p);
    fw->params = p;
    fw->servo_closed_us = p.servo_closed_us;
    fw->be = fw->ops->create(fw, elf_path, err, errsz);
    if (!fw->be) {
        free(fw);
        return NULL;
    }
    return fw;
}

void cs_fw_destroy(cs_fw *fw)
{
    if (!fw)
        return;
    fw->ops->destroy(fw->be);
    free(fw->q);
    free(fw);
}

const char *cs_fw_kind_name(const cs_fw *fw)
{
    return fw->ops->name;
}

void cs_fw_set_adc_mv(cs_fw *fw, int channel, double mv)
{
    if (channel < 0 || channel >= CS_FW_ADC_CH)
        return;
    fw->adc_mv[channel] = mv;
    if (fw->ops->set_adc)
        fw->ops->set_adc(fw->be, channel, mv);
}

void cs_fw_uart_rx(cs_fw *fw, const uint8_t *bytes, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double start = fw->line_free_s > fw->t_s ? fw->line_free_s : fw->t_s;
        double end = start + CS_FW_BYTE_S;
        if (cs_fw_q_push(fw, bytes[i], end) != 0)
            break; /* out of memory: the rest is lost like on an overrun line */
        fw->line_free_s = end;
    }
    if (fw->ops->uart_kick)
        fw->ops->uart_kick(fw->be);
}

void cs_fw_set_rc_pulse_us(cs_fw *fw, double us)
{
    fw->rc_us = us;
}

void cs_fw_set_arm_input(cs_fw *fw, int active)
{
    fw->arm_in = active ? 1 : 0;
    if (fw->ops->set_arm)
        fw->ops->set_arm(fw->be, fw->arm_in);
}

int cs_fw_advance_to(cs_fw *fw, double t_s)
{
    int rc;
    if (!(t_s > fw->t_s))
        return 0;
    rc = fw->ops->advance(fw->be, t_s);
    fw->t_s = t_s;
    return rc;
}

void cs_fw_read_outputs(const cs_fw *fw, int *relay, double *servo_pulse_us, int *led)
{
    int r, l;
    double s;
    fw->ops->outputs(fw->be, &r, &s, &l);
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
    memset(&tmp, 0, sizeof tmp);
    tmp.first_cause = (uint8_t)fw->ops->first_cause(fw->be);
    return rec_trigger_name(&tmp);
}

int cs_fw_events(const cs_fw *fw, cs_fw_event *out, int max)
{
    int n = fw->ops->events(fw->be, out, max), i, k;
    unsigned total = fw->ops->ev_total(fw->be);
    int shown = n < max ? n : max;
    for (i = 0; i < shown; i++) {
        /* the event's index among all events ever logged; the last reset before it gives
           the start of the firmware clock it was logged on */
        unsigned idx = total - (unsigned)n + (unsigned)i;
        double clock0 = 0.0;
        int nr = fw->n_resets < CS_FW_MAX_RESETS ? fw->n_resets : CS_FW_MAX_RESETS;
        for (k = 0; k < nr; k++)
            if (idx >= fw->reset_ev_total[k])
                clock0 = fw->reset_clock_s[k];
        out[i].t_s = out[i].time_ms * 1e-3 + clock0;
    }
    return n;
}

int cs_fw_set_param(cs_fw *fw, const char *name, long value, char *err, size_t errsz)
{
    rec_params p = fw->params;
    uint16_t i, n = rec_param_count();
    int16_t bad;
    if (err && errsz)
        err[0] = 0;
    if (fw->t_s > 0.0) {
        if (err)
            snprintf(err, errsz, "fwlink: parameter %s set after the firmware started", name);
        return -1;
    }
    for (i = 0; i < n; i++)
        if (!strcmp(rec_param_table(i)->name, name))
            break;
    if (i == n) {
        if (err)
            snprintf(err, errsz, "fwlink: no firmware parameter '%s'", name);
        return -1;
    }
    if (value < rec_param_table(i)->lo || value > rec_param_table(i)->hi) {
        if (err)
            snprintf(err, errsz, "fwlink: firmware parameter %s = %ld outside %ld..%ld", name,
                     value, (long)rec_param_table(i)->lo, (long)rec_param_table(i)->hi);
        return -1;
    }
    rec_param_set(&p, (uint8_t)i, (int32_t)value);
    bad = rec_params_validate(&p);
    if (bad != REC_PV_OK) {
        if (err)
            snprintf(err, errsz, "fwlink: firmware parameter %s = %ld: %s", name, value,
                     rec_params_error(bad));
        return -1;
    }
    if (fw->ops->set_params(fw->be, &p) != 0) {
        if (err)
            snprintf(err, errsz, "fwlink: cannot load the firmware parameters");
        return -1;
    }
    fw->params = p;
    fw->servo_closed_us = p.servo_closed_us;
    return 0;
}

int cs_fw_reset(cs_fw *fw, unsigned mcusr)
{
    int k = fw->n_resets;
    if (!mcusr || (mcusr & ~0x0FU))
        return -1;
    if (k < CS_FW_MAX_RESETS) {
        fw->reset_ev_total[k] = fw->ops->ev_total(fw->be);
        fw->reset_clock_s[k] = fw->t_s + CS_FW_CLOCK_START_S;
    }
    fw->n_resets++;
    fw->ops->reset(fw->be, (uint8_t)mcusr, fw->t_s);
    return 0;
}

double cs_fw_mcu_seconds(const cs_fw *fw)
{
    return fw->ops->seconds(fw->be);
}
