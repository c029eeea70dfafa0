/* Force laws shared by the 6-DOF models (lumped and multibody): the canopy's apparent
 * (added) mass and its momentum force, drag of a point body, and cross-flow drag of a line
 * element. Pure functions of the local air state: no ODE, no model state. */
#ifndef CS_FORCELAW_H
#define CS_FORCELAW_H

/* Apparent mass of the canopy [kg]: coeff * rho * (2/3) pi (Rp^3 f^1.5), the air in the
 * inflated hemisphere of radius Rp sqrt(f) (f: drag-area fraction, clamped at 0). */
double cs_added_mass(double coeff, double rho, double Rp, double f);

/* Momentum-growth force of a changing apparent mass: F = -(ma_new - ma_old)/dt * va [N],
 * va the air-relative velocity of the centre of pressure [m/s]. */
void cs_added_mass_force(double ma_new, double ma_old, double dt, const double va[3],
                         double F[3]);

/* Quadratic drag of a point body: F = -1/2 rho |va| va cd area [N]. (Callers holding a drag
 * area pass it as cd with area 1.) */
void cs_point_drag(double rho, double cd, double area, const double va[3], double F[3]);

/* Cross-flow drag of a line element of diameter d and length ls [m] (drag coefficient cd on
 * the flow normal to the element): va is the air-relative velocity [m/s], t the element's
 * direction (any length; |t| < 1e-9: the whole velocity counts as cross-flow). */
void cs_line_drag(double rho, double cd, double d, double ls, const double va[3],
                  const double t[3], double F[3]);
#endif
