/* Dryden turbulence, MIL-F-8785C low altitude (PHYSICS 3), from a seeded GSL stream. */
#ifndef CS_TURBULENCE_H
#define CS_TURBULENCE_H
#include "model.h"

/* Scales at altitude h (MIL-F-8785C low altitude, h clamped to 10..1000 ft):
 * L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2 (ft, returned in m),
 * sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w/(0.177 + 0.000823 h)^0.4 (m/s);
 * W20 = 15/30/45 kt for light/moderate/severe; all zero for none. */
typedef struct {
    double Lu_m, Lv_m, Lw_m, su_mps, sv_mps, sw_mps;
} cs_dryden_scales;
void cs_dryden_scales_at(int intensity, double alt_agl_m, cs_dryden_scales *out);

/* Generator state (caller-owned). u is the first-order Dryden longitudinal filter
 * (autocorrelation e^(-x/L_u)); v and w are the second-order transverse filters
 * sigma sqrt(L/(pi V)) (1 + sqrt3 L s/V)/(1 + L s/V)^2, realised as sqrt3 z1 + (1 - sqrt3) z2
 * of two cascaded unit first-order lags, scaled to variance sigma^2. */
typedef struct {
    void *rng; /* gsl_rng (mt19937) */
    int intensity;
    double z[3][2]; /* unit-variance states: [u,v,w][first lag, second lag] */
    double dir[2];  /* horizontal unit vector of the longitudinal axis (east, north) */
    double out[3];  /* current gust velocity (east, north, up) [m/s] */
} cs_turbulence;

/* Seeded with seed (gsl_rng_mt19937); dir_east/north: longitudinal axis (normalised here;
 * zero vector = east). 0 ok, -1 allocation failure. */
int cs_turb_init(cs_turbulence *t, int intensity, unsigned long seed, double dir_east,
                 double dir_north);
void cs_turb_free(cs_turbulence *t);
/* Advance by dt [s] at altitude alt_agl_m and airspeed V_mps (clamped >= 1 m/s: frozen
 * turbulence, Taylor); writes the gust velocity (east, north, up) into out and t->out. */
void cs_turb_step(cs_turbulence *t, double dt, double alt_agl_m, double V_mps, double out[3]);
/* Raw unit components (u longitudinal, v lateral, w vertical) scaled by sigma, for tests. */
void cs_turb_components(const cs_turbulence *t, double alt_agl_m, double uvw[3]);
#endif
