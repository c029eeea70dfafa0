/* Parameter defaults, range validation and checksum, generated from rec_params.def. */
#include "recovery.h"

#include <stddef.h>

#include "rec_rom.h"

/* One row per parameter: field offset and size, range and default (uint8_t / uint16_t
 * fields only: every range fits 16 bits). Table-driven to keep the AVR image small. */
typedef struct {
    uint8_t off, size;
    uint16_t lo, hi, def;
} rec_prow;

static const rec_prow k_rows[] REC_ROM = {
#define REC_PARAM(type, name, def, lo, hi, unit, doc)                                              \
    {(uint8_t)offsetof(rec_params, name), (uint8_t)sizeof(type), lo, hi, def},
#include "rec_params_x.h"
#undef REC_PARAM
};

#define REC_NPARAM ((uint8_t)(sizeof k_rows / sizeof k_rows[0]))

uint8_t rec_param_n(void)
{
    return REC_NPARAM;
}

uint16_t rec_param_lo(uint8_t i)
{
    return rec_rom_u16(&k_rows[i].lo);
}

uint16_t rec_param_hi(uint8_t i)
{
    return rec_rom_u16(&k_rows[i].hi);
}

int32_t rec_param_get(const rec_params *p, uint8_t i)
{
    const uint8_t *b;
    if (i >= REC_NPARAM) return 0;
    b = (const uint8_t *)p + rec_rom_u8(&k_rows[i].off);
    return rec_rom_u8(&k_rows[i].size) == 1 ? (int32_t)b[0] : (int32_t)(*(const uint16_t *)b);
}

uint8_t rec_param_set(rec_params *p, uint8_t i, int32_t v)
{
    uint8_t *b;
    if (i >= REC_NPARAM) return 0;
    b = (uint8_t *)p + rec_rom_u8(&k_rows[i].off);
    if (rec_rom_u8(&k_rows[i].size) == 1)
        b[0] = (uint8_t)v;
    else
        *(uint16_t *)b = (uint16_t)v;
    return 1;
}

void rec_params_default(rec_params *p)
{
    uint8_t i;
    for (i = 0; i < REC_NPARAM; i++)
        rec_param_set(p, i, rec_rom_u16(&k_rows[i].def));
}

int16_t rec_params_validate(const rec_params *p)
{
    uint8_t i;
    for (i = 0; i < REC_NPARAM; i++) {
        int32_t v = rec_param_get(p, i);
        if (v < (int32_t)rec_param_lo(i) || v > (int32_t)rec_param_hi(i)) return (int16_t)i;
    }
    if (p->servo_open_us == p->servo_closed_us) return REC_PV_SERVO_SAME;
    if (p->rc_min_us >= p->rc_max_us) return REC_PV_RC_RANGE;
    if (!p->arm_speed_cms) return REC_PV_NO_ARMING;
    if (p->op_thresh_us &&
        (p->op_thresh_us >= p->rc_max_us || p->op_thresh_us < p->rc_min_us + p->op_hyst_us))
        return REC_PV_OP_ABOVE_RC;
    if (p->geo_radius_m && p->geo_hyst_m > p->geo_radius_m) return REC_PV_FENCE_HYST;
    return REC_PV_OK;
}

uint16_t rec_params_checksum(const rec_params *p)
{
    uint16_t s1 = 0x5A, s2 = 0xC3; /* non-zero seed: an all-zero EEPROM does not match */
    uint8_t i, k;
    for (i = 0; i < REC_NPARAM; i++) {
        uint32_t v = (uint32_t)rec_param_get(p, i);
        for (k = 0; k < rec_rom_u8(&k_rows[i].size); k++) { /* Fletcher-16, little endian */
            s1 = rec_mod255((uint16_t)(s1 + (v & 0xFFU)));
            s2 = rec_mod255((uint16_t)(s2 + s1));
            v >>= 8;
        }
    }
    return (uint16_t)((s2 << 8) | s1);
}

const char *rec_params_error(int16_t code)
{
    switch (code) {
    case REC_PV_SERVO_SAME:
        return REC_STR("servo_open_us equals servo_closed_us");
    case REC_PV_RC_RANGE:
        return REC_STR("rc_min_us must be below rc_max_us");
    case REC_PV_NO_ARMING:
        return REC_STR("arm_speed_cms = 0: no take-off cue can arm");
    case REC_PV_OP_ABOVE_RC:
        return REC_STR("op_thresh_us must lie in [rc_min_us + op_hyst_us, rc_max_us)");
    case REC_PV_FENCE_HYST:
        return REC_STR("geo_hyst_m larger than geo_radius_m");
    default:
        return REC_STR("");
    }
}

void rec_params_to_ee(const rec_params *p, rec_ee_header *h, uint16_t *sum)
{
    h->magic = REC_EE_MAGIC;
    h->version = REC_EE_VERSION;
    h->size = (uint8_t)sizeof *p;
    *sum = (uint16_t)(rec_params_checksum(p) ^ ((uint16_t)REC_EE_VERSION << 8) ^ h->size);
}

uint8_t rec_params_from_ee(rec_params *p, const rec_ee_header *h, uint16_t sum)
{
    rec_ee_header want;
    uint16_t want_sum;
    uint8_t r = REC_EE_OK;
    rec_params_to_ee(p, &want, &want_sum);
    if (h->magic != REC_EE_MAGIC)
        r = REC_EE_BLANK;
    else if (h->version != REC_EE_VERSION || h->size != want.size)
        r = REC_EE_VERSION_BAD;
    else if (sum != want_sum)
        r = REC_EE_SUM_BAD;
    else if (rec_params_validate(p) != REC_PV_OK)
        r = REC_EE_INVALID;
    if (r != REC_EE_OK) rec_params_default(p);
    return r;
}
