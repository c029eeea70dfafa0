/* Canopy inflation law shared by every model (PHYSICS 2). */
#ifndef CS_INFLATION_H
#define CS_INFLATION_H
#include "model.h"

/* Fill time t_f = n * D0 / v [s] (paper eq. 7.12) for line-stretch speed v_mps. */
double cs_fill_time(const cs_model *m, double v_mps);

/* Drag-area fraction (C_D S)(t)/(C_D S)0 at time t_s after line stretch, fill time tf_s:
 * power law (t/t_f)^j, or Ludtke (1 - tau)(t/t_f)^j + tau; 1 after t_f, 0 before stretch. */
double cs_inflation_fraction(const cs_model *m, double t_s, double tf_s);

/* Pflanz's closed-form force reduction factor X1 without gravity for mass ratio A and
 * exponent j: ((j+2)/(2(j+1)))^2 (j(j+1)A/(j+2))^(j/(j+1)); valid for A < (j+2)/(j(j+1)).
 * Returns 1 (infinite mass) beyond the validity limit. */
double cs_pflanz_x1(double A, double j);

/* Mass ratio A = 2m/(rho (C_D S)0 v1 t_f) (the paper's eq. 7.2 ratio). */
double cs_mass_ratio(double mass_kg, double rho, double cds0_m2, double v1_mps, double tf_s);
#endif
