/* Mean wind profile (PHYSICS 3). Turbulence lives in turbulence.h. */
#ifndef CS_WIND_H
#define CS_WIND_H
#include "model.h"

/* Mean wind speed [m/s] at altitude alt_agl_m: constant, power law W_ref (h/h_ref)^(1/7),
 * or log law W_ref ln(h/z0)/ln(h_ref/z0); zero at and below z0. */
double cs_wind_mean_speed(const cs_model *m, double alt_agl_m);

/* Mean wind velocity vector (east, north, up) [m/s] at altitude and time (includes the
 * (1-cos) gust along the mean direction). Direction is where the wind blows FROM. */
void cs_wind_mean(const cs_model *m, double alt_agl_m, double t_s, double out[3]);
#endif
