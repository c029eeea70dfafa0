#include "inflation.h"

#include <math.h>

double cs_fill_time(const cs_model *m, double v)
{
    if (v < 0.1) v = 0.1;
    return m->parachute_fill_constant * m->parachute_diameter_m / v;
}

double cs_inflation_fraction(const cs_model *m, double t, double tf)
{
    if (t <= 0) return m->parachute_inflation_law == CS_INFL_LUDTKE ? m->parachute_ludtke_tau : 0;
    if (t >= tf) return 1.0;
    double f = pow(t / tf, m->parachute_inflation_exponent);
    if (m->parachute_inflation_law == CS_INFL_LUDTKE) {
        double tau = m->parachute_ludtke_tau;
        f = (1 - tau) * f + tau;
    }
    return f;
}

double cs_pflanz_x1(double A, double j)
{
    if (A >= (j + 2) / (j * (j + 1))) return 1.0;
    double c = (j + 2) / (2 * (j + 1));
    return c * c * pow(j * (j + 1) * A / (j + 2), j / (j + 1));
}

double cs_mass_ratio(double mass, double rho, double cds0, double v1, double tf)
{
    return 2 * mass / (rho * cds0 * v1 * tf);
}
