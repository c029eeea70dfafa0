#include "pack.h"

#include <math.h>
#include <stdio.h>

#include "vec3.h"

void cs_pack_dir_body(const cs_model *m, double d[3])
{
    double a = m->parachute_eject_aft_deg * M_PI / 180;
    d[0] = -sin(a);
    d[1] = 0;
    d[2] = cos(a);
}

double cs_pack_cds(const cs_model *m)
{
    return m->multibody_pack_cda_m2 + m->parachute_pilot_cds_m2;
}

double cs_pack_mass(const cs_model *m)
{
    return m->parachute_mass_kg + m->parachute_lines_mass_kg;
}

void cs_pack_accel(const cs_model *m, double cds, double rho, const double va[3], double g,
                   double a[3])
{
    double V = sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
    double k = 0.5 * rho * cds * V / cs_pack_mass(m);
    for (int i = 0; i < 3; i++) a[i] = -k * va[i];
    a[2] -= g;
}

void cs_pack_step(const cs_model *m, double cds, double rho, const double wind[3], double g,
                  double p[3], double v[3], double dt)
{
    double va[3], a[3];
    for (int i = 0; i < 3; i++) va[i] = v[i] - wind[i];
    cs_pack_accel(m, cds, rho, va, g, a);
    for (int i = 0; i < 3; i++) {
        v[i] += 0.5 * dt * a[i];
        p[i] += dt * v[i];
    }
    for (int i = 0; i < 3; i++) va[i] = v[i] - wind[i];
    cs_pack_accel(m, cds, rho, va, g, a);
    for (int i = 0; i < 3; i++) v[i] += 0.5 * dt * a[i];
}

void cs_pack_flight(const cs_model *m, double V, double gamma, double rho, double ve,
                    double aft_deg, double cds, cs_pack_result *r)
{
    const double dt = 1e-3, g = m->env_gravity_mps2;
    const double Lt = m->parachute_line_length_m + m->parachute_riser_length_m;
    double a = aft_deg * M_PI / 180, cg = cos(gamma), sg = sin(gamma);
    double xb[3] = {cg, 0, sg}, zb[3] = {-sg, 0, cg}; /* body x, z: pitch = gamma */
    double u[3] = {V * cg, 0, V * sg}, wind[3] = {0, 0, 0};
    double p[3] = {0, 0, 0}, v[3];
    for (int i = 0; i < 3; i++) v[i] = u[i] + ve * (-sin(a) * xb[i] + cos(a) * zb[i]);
    r->stretches = r->fell_back = 0;
    r->t_stretch_s = r->v_rel_mps = r->v_radial_mps = NAN;
    r->max_sep_m = 0;
    for (int k = 1; k <= 10000; k++) {
        double t = k * dt;
        cs_pack_step(m, cds, rho, wind, g, p, v, dt);
        /* relative to the aircraft (at u t from the hatch) */
        double d[3] = {p[0] - u[0] * t, p[1] - u[1] * t, p[2] - u[2] * t};
        double sep = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (sep > r->max_sep_m) r->max_sep_m = sep;
        if (sep >= Lt) {
            double dv[3] = {v[0] - u[0], v[1] - u[1], v[2] - u[2]};
            r->stretches = 1;
            r->t_stretch_s = t;
            r->v_rel_mps = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
            r->v_radial_mps = (dv[0] * d[0] + dv[1] * d[1] + dv[2] * d[2]) / sep;
            return;
        }
        double zr = d[0] * zb[0] + d[2] * zb[2];
        if (zr < 0) {
            r->fell_back = 1;
            return;
        }
    }
}

double cs_pack_payout_time(const cs_model *m)
{
    cs_pack_result r;
    cs_pack_flight(m, m->scenario_speed_mps, m->scenario_flight_path_deg * M_PI / 180, 1.225,
                   m->parachute_eject_speed_mps, m->parachute_eject_aft_deg, cs_pack_cds(m), &r);
    if (r.stretches) return r.t_stretch_s;
    return (m->parachute_line_length_m + m->parachute_riser_length_m) /
           m->parachute_eject_speed_mps;
}

static int stretches(const cs_model *m, double ve, double aft, double cds)
{
    cs_pack_result r;
    cs_pack_flight(m, m->design_deploy_speed_mps, 0, m->design_density_kgpm3, ve, aft, cds, &r);
    return r.stretches;
}

/* The smallest value of one ejection setting (which: 0 the ejection speed, 2 the pack drag
 * area; q = {speed, aft angle, drag area} the others) at which the lines stretch, searched in
 * [lo, hi]: NAN if they do not at hi; else 40 halvings of the interval, keeping the end where
 * they stretch. Stretching is a yes/no outcome (the pack reaches the line length or falls
 * back), not a continuous function with a root, hence a bisection on the predicate. */
static double stretch_threshold(const cs_model *m, const double q[3], int which, double lo,
                                double hi)
{
    double x[3] = {q[0], q[1], q[2]};
    x[which] = hi;
    if (!stretches(m, x[0], x[1], x[2])) return NAN;
    for (int i = 0; i < 40; i++) {
        double mid = 0.5 * (lo + hi);
        x[which] = mid;
        if (stretches(m, x[0], x[1], x[2])) hi = mid;
        else lo = mid;
    }
    return hi;
}

int cs_pack_check(const cs_model *m, char *buf, size_t n)
{
    const double V = m->design_deploy_speed_mps, rho = m->design_density_kgpm3;
    const double ve = m->parachute_eject_speed_mps, aft = m->parachute_eject_aft_deg;
    const double cds = cs_pack_cds(m);
    const double Lt = m->parachute_line_length_m + m->parachute_riser_length_m;
    cs_pack_result r;
    cs_pack_flight(m, V, 0, rho, ve, aft, cds, &r);
    if (r.stretches) {
        snprintf(buf, n,
                 "ejection %.1f m/s at %.0f deg aft of vertical (pack drag area %.3f m^2) "
                 "stretches the %.2f m of lines and riser %.2f s after ejection at %.1f m/s "
                 "relative to the aircraft (level flight at %.1f m/s)",
                 ve, aft, cds, Lt, r.t_stretch_s, r.v_rel_mps, V);
        return 0;
    }
    /* what would: the slowest ejection along the same direction, the best direction at the
     * same speed, the smallest pilot chute */
    const double q[3] = {ve, aft, cds};
    double v_need = stretch_threshold(m, q, 0, ve, 60);
    double best_a = NAN;
    for (double a = -30; a <= 90.01; a += 5)
        if (stretches(m, ve, a, cds) && (isnan(best_a) || fabs(a - aft) < fabs(best_a - aft)))
            best_a = a;
    double c_need = stretch_threshold(m, q, 2, cds, 2.0) - m->multibody_pack_cda_m2;
    char sv[48], sa[48], sc[56];
    if (isnan(v_need)) snprintf(sv, sizeof sv, "no speed up to 60 m/s");
    else snprintf(sv, sizeof sv, "eject at >= %.1f m/s", v_need);
    if (isnan(best_a)) snprintf(sa, sizeof sa, "no direction");
    else snprintf(sa, sizeof sa, "%.0f deg aft", best_a);
    if (isnan(c_need)) snprintf(sc, sizeof sc, "no pilot chute up to 2 m^2");
    else snprintf(sc, sizeof sc, "a pilot chute of >= %.3f m^2", c_need);
    snprintf(buf, n,
             "ejection cannot stretch the lines: at %.1f m/s, %.0f deg aft, from level flight "
             "at %.1f m/s the pack gets %.2f m from the hatch (lines + riser %.2f m)%s; would: "
             "%s, or %s, or %s (parachute.eject_speed_mps, eject_aft_deg, pilot_cds_m2)",
             ve, aft, V, r.max_sep_m, Lt, r.fell_back ? " before falling back below it" : "", sv,
             sa, sc);
    return 1;
}
