#include "wind.h"

#include <math.h>

double cs_wind_mean_speed(const cs_model *m, double h)
{
    double w = m->wind_speed_mps, href = m->wind_ref_height_m;
    switch (m->wind_profile) {
    case CS_WIND_POWER:
        if (h <= 0) return 0;
        return w * pow(h / href, 1.0 / 7.0);
    case CS_WIND_LOG: {
        double z0 = m->wind_roughness_m;
        if (h <= z0) return 0;
        return w * log(h / z0) / log(href / z0);
    }
    default: return w;
    }
}

void cs_wind_mean(const cs_model *m, double h, double t, double out[3])
{
    double s = cs_wind_mean_speed(m, h);
    if (m->wind_gust_mps > 0) {
        double tg = t - m->wind_gust_start_s, d = m->wind_gust_duration_s;
        if (tg >= 0 && tg <= d) s += 0.5 * m->wind_gust_mps * (1 - cos(2 * M_PI * tg / d));
    }
    /* blowing FROM direction_deg (true): velocity points the opposite way */
    double dir = m->wind_direction_deg * M_PI / 180.0;
    out[0] = -s * sin(dir);
    out[1] = -s * cos(dir);
    out[2] = 0;
}
