/* Atmosphere: ISA troposphere (PHYSICS 3) or constant density. */
#ifndef CS_ATMOSPHERE_H
#define CS_ATMOSPHERE_H
#include "model.h"

/* ISA troposphere at geopotential altitude h_msl_m (m above MSL): T [K], p [Pa], rho [kg/m^3].
 * T = 288.15 - 0.0065 h, p = 101325 (T/288.15)^5.25588, rho = p/(287.05287 T). */
typedef struct {
    double T_K, p_Pa, rho_kgpm3;
} cs_atm_state;
void cs_atm_isa(double h_msl_m, cs_atm_state *out);

/* Air density [kg/m^3] at geometric altitude alt_agl_m above the ground (field elevation
 * added, converted to geopotential for the ISA), per the model's atmosphere. */
double cs_atm_density(const cs_model *m, double alt_agl_m);
#endif
