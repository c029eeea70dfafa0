/* Canopy aerodynamic coefficient tables (paper 7.5, fig. 7.8), interpolated with GSL. */
#ifndef CS_AERO_H
#define CS_AERO_H
#include <stddef.h>

#include "model.h"

/* Interpolators over parachute.alpha_deg for C_D/cd0, C_m and (optional) C_T, C_N.
 * Owned by the caller; cs_aero_free releases it. Holds GSL lookup caches: use one cs_aero
 * per thread. */
typedef struct cs_aero cs_aero;

/* Build from the model (steffen interpolation, monotone, no overshoot). NULL on error
 * (message in err: table lengths, too few points). */
cs_aero *cs_aero_create(const cs_model *m, char *err, size_t errsz);
void cs_aero_free(cs_aero *a);

/* Coefficients at angle alpha_deg (clamped to the table range; odd/even symmetry for
 * negative angles: C_D, C_T even, C_m, C_N odd). */
double cs_aero_cd(const cs_aero *a, double alpha_deg); /* absolute C_D = cd0 * table */
double cs_aero_cm(const cs_aero *a, double alpha_deg);
double cs_aero_ct(const cs_aero *a, double alpha_deg);
double cs_aero_cn(const cs_aero *a, double alpha_deg);

/* Canopy force and moment from the air-relative velocity (eq. 7.24-7.28).
 * va: velocity of the canopy centre of pressure relative to the air (ground frame), axis:
 * unit canopy axis skirt->apex (ground frame), ex, ey: the canopy frame's other two axes
 * (ground frame; ex x ey = -axis, the paper's z_b points from the apex to the payload).
 * rho [kg/m^3], frac: drag-area fraction, R0 nominal radius [m], S0 [m^2].
 * Outputs force and moment (ground frame, N and N m), and alpha_sp [deg]. */
void cs_aero_canopy(const cs_model *m, const cs_aero *a, const double va[3], const double axis[3],
                    const double ex[3], const double ey[3], double rho, double frac, double R0,
                    double S0, double force[3], double moment[3], double *alpha_sp_deg);
#endif
