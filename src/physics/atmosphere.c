#include "atmosphere.h"

#include <math.h>

void cs_atm_isa(double h, cs_atm_state *o)
{
    double T = 288.15 - 0.0065 * h;
    o->T_K = T;
    o->p_Pa = 101325.0 * pow(T / 288.15, 5.25588);
    o->rho_kgpm3 = o->p_Pa / (287.05287 * T);
}

double cs_atm_density(const cs_model *m, double alt_agl_m)
{
    if (m->env_atmosphere == CS_ATM_CONSTANT) return m->env_density_kgpm3;
    double z = m->env_field_elevation_m + (alt_agl_m > 0 ? alt_agl_m : 0);
    /* the ISA is tabulated in geopotential altitude H = r0 z / (r0 + z) (US Standard
     * Atmosphere 1976, r0 = 6356766 m); z is geometric (0.08 % lower at 5 km) */
    double h = 6356766.0 * z / (6356766.0 + z);
    if (h > 11000) h = 11000;
    cs_atm_state s;
    cs_atm_isa(h, &s);
    return s.rho_kgpm3;
}
