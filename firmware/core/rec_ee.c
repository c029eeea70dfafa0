/* A/B parameter banks in EEPROM with a sequence number and the magic written last. */
#include "rec_ee.h"

#include <stddef.h>

#define SEQ_OFF ((uint16_t)(sizeof(rec_ee_header) + sizeof(rec_params) + 2U))

static uint16_t bank_addr(uint8_t b)
{
    return b ? REC_EE_BANK_B : REC_EE_BANK_A;
}

/* 1 with *seq when the bank's magic and seq / ~seq pair are intact. */
static uint8_t bank_seq(uint8_t b, rec_ee_read_fn rd, uint8_t *seq)
{
    rec_ee_header h;
    uint8_t s[2];
    rd(&h, bank_addr(b), sizeof h);
    rd(s, (uint16_t)(bank_addr(b) + SEQ_OFF), 2);
    *seq = s[0];
    return h.magic == REC_EE_MAGIC && (uint8_t)(s[0] ^ s[1]) == 0xFFU;
}

/* Reads bank b into *p and checks it (rec_params_from_ee: defaults when it fails). */
static uint8_t bank_load(uint8_t b, rec_params *p, rec_ee_read_fn rd)
{
    rec_ee_header h;
    uint16_t sum;
    uint16_t a = bank_addr(b);
    rd(&h, a, sizeof h);
    rd(p, (uint16_t)(a + sizeof h), sizeof *p);
    rd(&sum, (uint16_t)(a + sizeof h + sizeof *p), sizeof sum);
    return rec_params_from_ee(p, &h, sum);
}

uint8_t rec_ee_load(rec_ee *e, rec_params *p, rec_ee_read_fn rd)
{
    uint8_t sa, sb, va = bank_seq(0, rd, &sa), vb = bank_seq(1, rd, &sb), first, r, r0;
    e->aborted = e->saving == 1U; /* (e may be uninitialised at start-up: only 1 counts) */
    e->bank = 0xFFU;
    e->seq = 0;
    e->saving = 0;
    if (!va && !vb) {
        rec_params_default(p);
        return REC_EE_BLANK;
    }
    first = (va && vb) ? ((int8_t)(uint8_t)(sb - sa) > 0) : vb; /* newer, or the only one */
    r0 = r = bank_load(first, p, rd);
    if (r == REC_EE_OK) {
        e->bank = first;
        e->seq = first ? sb : sa;
        return r;
    }
    if (va && vb) { /* the newer one is torn or invalid: the older one */
        r = bank_load((uint8_t)!first, p, rd);
        if (r == REC_EE_OK) {
            e->bank = (uint8_t)!first;
            e->seq = first ? sa : sb;
            return r;
        }
    }
    return r0;
}

void rec_ee_begin(rec_ee *e, const rec_params *p)
{
    rec_ee_header h;
    rec_params_to_ee(p, &h, &e->sum);
    e->saving = 1;
    e->aborted = 0;
    e->i = 0;
}

/* Byte k (address order) of the record being saved: the header as rec_params_to_ee writes
 * it (constants: no checksum walk per byte), the parameters, the sum taken at the start. */
static uint8_t rec_byte(const rec_ee *e, const rec_params *p, uint16_t k, uint8_t seq)
{
    rec_ee_header h;
    h.magic = REC_EE_MAGIC;
    h.version = REC_EE_VERSION;
    h.size = (uint8_t)sizeof *p;
    if (k < sizeof h) return ((const uint8_t *)&h)[k];
    k = (uint16_t)(k - sizeof h);
    if (k < sizeof *p) return ((const uint8_t *)p)[k];
    k = (uint16_t)(k - sizeof *p);
    if (k == 0) return (uint8_t)(e->sum & 0xFFU);
    if (k == 1) return (uint8_t)(e->sum >> 8);
    return k == 2 ? seq : (uint8_t)~seq;
}

uint8_t rec_ee_next(rec_ee *e, const rec_params *p, uint16_t *addr, uint8_t *v)
{
    /* write order: magic erased (2), body from byte 2 on (len - 2), magic (2) */
    uint8_t target = e->bank == 0U ? 1U : 0U, seq = (uint8_t)(e->seq + 1U);
    uint16_t n = REC_EE_BANK_LEN, i = e->i, k;
    if (!e->saving) return 0;
    if (i < 2U) {
        *addr = (uint16_t)(bank_addr(target) + i);
        *v = 0xFFU;
    } else if (i < n + 2U) {
        k = (uint16_t)(i < n ? i : i - n); /* i = n, n + 1: the magic's two bytes */
        *addr = (uint16_t)(bank_addr(target) + k);
        *v = rec_byte(e, p, k, seq);
    } else {
        e->saving = 0;
        e->bank = target;
        e->seq = seq;
        return 0;
    }
    e->i = (uint8_t)(i + 1U);
    return 1;
}
