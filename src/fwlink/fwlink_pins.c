/* Firmware-in-the-loop link: the pins and the UART queue that SIL and PIL share. */
#include "fwlink_internal.h"

#include <math.h>
#include <stdlib.h>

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

int cs_fw_q_push(cs_fw *fw, uint8_t b, double t_s)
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

void cs_fw_event_fill(cs_fw_event *out, uint32_t time_ms, int from, int to, int cause)
{
    out->time_ms = time_ms;
    out->from = from;
    out->to = to;
    out->cause = cause;
    out->from_name = rec_state_name((uint8_t)from);
    out->to_name = rec_state_name((uint8_t)to);
    out->cause_name = rec_cause_name((uint8_t)cause);
}
