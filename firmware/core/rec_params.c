/* Parameter defaults, range validation and checksum, generated from rec_params.def. */
#include "recovery.h"

void rec_params_default(rec_params *p)
{
#define REC_PARAM(type, name, def, lo, hi, unit, doc) p->name = (type)(def);
#include "rec_params.def"
#undef REC_PARAM
}

static uint8_t in_range(int32_t v, int32_t lo, int32_t hi)
{
    return v >= lo && v <= hi;
}

int16_t rec_params_validate(const rec_params *p)
{
    int16_t i = 0;
#define REC_PARAM(type, name, def, lo, hi, unit, doc)                                              \
    if (!in_range((int32_t)p->name, (int32_t)(lo), (int32_t)(hi))) return i;                       \
    i++;
#include "rec_params.def"
#undef REC_PARAM
    if (p->servo_open_us == p->servo_closed_us) return -2;
    if (p->rc_min_us >= p->rc_max_us) return -3;
    return -1;
}

static void fletcher(uint16_t *s1, uint16_t *s2, uint32_t v, uint8_t nbytes)
{
    uint8_t i;
    for (i = 0; i < nbytes; i++) {
        *s1 = (uint16_t)((*s1 + (v & 0xFFU)) % 255U);
        *s2 = (uint16_t)((*s2 + *s1) % 255U);
        v >>= 8;
    }
}

uint16_t rec_params_checksum(const rec_params *p)
{
    uint16_t s1 = 0x5A, s2 = 0xC3; /* non-zero seed: an all-zero EEPROM does not match */
#define REC_PARAM(type, name, def, lo, hi, unit, doc)                                              \
    fletcher(&s1, &s2, (uint32_t)p->name, (uint8_t)sizeof(p->name));
#include "rec_params.def"
#undef REC_PARAM
    return (uint16_t)((s2 << 8) | s1);
}
