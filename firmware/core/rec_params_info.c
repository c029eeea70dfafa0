/* Host-only parameter table (names, units, docs, ranges) generated from rec_params.def.
 * Not linked into the AVR image: its strings would cost flash and RAM. */
#include "recovery.h"

#include <stddef.h>

static const rec_param_info rec_param_rows[] = {
#define REC_PARAM(type, name, def, lo, hi, unit, doc) {#name, unit, doc, def, lo, hi},
#include "rec_params_x.h"
#undef REC_PARAM
};

uint16_t rec_param_count(void)
{
    return (uint16_t)(sizeof rec_param_rows / sizeof rec_param_rows[0]);
}

const rec_param_info *rec_param_table(uint16_t i)
{
    return i < rec_param_count() ? &rec_param_rows[i] : NULL;
}
