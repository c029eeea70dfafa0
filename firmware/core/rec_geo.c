/* Geodesy and unit conversions of the recovery core. */
#include "recovery.h"

#include <math.h>

#define REC_EARTH_RADIUS_M 6371000.0f
#define REC_E7_TO_RAD (3.14159265358979f / 1.8e9f)

uint32_t rec_haversine_m(int32_t lat1_e7, int32_t lon1_e7, int32_t lat2_e7, int32_t lon2_e7)
{
    /* half-differences in int32 without overflow (|lon| <= 180e7); the haversine is
     * symmetric under a 360 degree shift, so no normalisation is needed */
    float dlat_h = 0.5f * (float)(lat2_e7 - lat1_e7) * REC_E7_TO_RAD;
    float dlon_h =
        ((float)(lon2_e7 / 2 - lon1_e7 / 2) + 0.5f * (float)(lon2_e7 % 2 - lon1_e7 % 2)) *
        REC_E7_TO_RAD;
    float s1 = sinf(dlat_h), s2 = sinf(dlon_h);
    float a = s1 * s1 +
              cosf((float)lat1_e7 * REC_E7_TO_RAD) * cosf((float)lat2_e7 * REC_E7_TO_RAD) * s2 * s2;
    float d =
        2.0f * REC_EARTH_RADIUS_M * asinf(sqrtf(fminf(a, 1.0f))); /* a <= 1 despite rounding */
    return (uint32_t)(d + 0.5f);
}

static uint32_t isqrt32(uint32_t v)
{
    uint32_t r = 0, bit = (uint32_t)1 << 30;
    while (bit > v)
        bit >>= 2;
    while (bit) {
        if (v >= r + bit) {
            v -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    return r;
}

uint16_t rec_freefall_ms(uint16_t height_cm)
{
    /* t_ms = sqrt(2 h / g) * 1000 = sqrt(h_cm * 2e4 / 9.80665) = sqrt(h_cm * 2039.432) */
    uint32_t sq = (uint32_t)height_cm * 2039432UL / 1000UL;
    uint32_t r = isqrt32(sq);
    if (sq - r * r > r) /* round to nearest */
        r++;
    return (uint16_t)r;
}

uint16_t rec_batt_mv(const rec_params *p, uint16_t adc)
{
    return rec_batt_mv_ref(p, adc, p->adc_vref_mv);
}

uint16_t rec_batt_mv_ref(const rec_params *p, uint16_t adc, uint16_t vref_mv)
{
    uint32_t pin_mv = ((uint32_t)adc * vref_mv) >> 10;
    uint32_t mv = pin_mv * p->batt_div_milli / 1000UL;
    return mv > 0xFFFFUL ? 0xFFFFU : (uint16_t)mv;
}

int16_t rec_acc_mg(uint16_t adc, uint16_t zero, uint16_t cpg_x10)
{
    int32_t mg;
    if (cpg_x10 == 0) return 0; /* unvalidated parameters: no division by zero */
    mg = ((int32_t)adc - (int32_t)zero) * 10000L / (int32_t)cpg_x10;
    if (mg > 32767L) mg = 32767L;
    if (mg < -32767L) mg = -32767L;
    return (int16_t)mg;
}

uint16_t rec_vref_mv(const rec_params *p, uint16_t adc_bg)
{
    uint32_t v;
    if (!adc_bg) return p->adc_vref_mv;
    v = ((uint32_t)p->bandgap_mv * 1024UL + adc_bg / 2U) / adc_bg;
    return v < 2700UL || v > 5500UL ? p->adc_vref_mv : (uint16_t)v;
}

uint8_t rec_cells_for_mv(uint16_t mv)
{
    uint16_t n;
    if (mv < 2500U) return 0;
    n = (uint16_t)((mv + 4249U) / 4250U);
    return (uint8_t)(n > 6U ? 6U : n);
}

uint16_t rec_angle_deg(const int16_t a[3], const int16_t b[3])
{
    /* float on the 10 Hz tumble step only: |a x b| and a . b in int32, angle by atan2 */
    int32_t cx = (int32_t)a[1] * b[2] - (int32_t)a[2] * b[1];
    int32_t cy = (int32_t)a[2] * b[0] - (int32_t)a[0] * b[2];
    int32_t cz = (int32_t)a[0] * b[1] - (int32_t)a[1] * b[0];
    int32_t d = (int32_t)a[0] * b[0] + (int32_t)a[1] * b[1] + (int32_t)a[2] * b[2];
    float c = sqrtf((float)cx * (float)cx + (float)cy * (float)cy + (float)cz * (float)cz);
    if (c == 0.0f && d == 0) return 0;
    return (uint16_t)(atan2f(c, (float)d) * (180.0f / 3.14159265f) + 0.5f);
}
