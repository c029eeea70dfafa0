#include "guidance.h"

#include <math.h>
#include <string.h>

#define D2R (M_PI / 180.0)

/* z of a x b with the sign flipped: positive when b points to the RIGHT of a (ENU) */
static double cross_r(const double a[2], const double b[2]) { return a[1] * b[0] - a[0] * b[1]; }
static double dot2(const double a[2], const double b[2]) { return a[0] * b[0] + a[1] * b[1]; }
static double clampd(double x, double lo, double hi) { return x < lo ? lo : x > hi ? hi : x; }

double cs_l1_distance(double period_s, double damping, double vg)
{
    double d = period_s * damping * vg / M_PI;
    return d > 1 ? d : 1;
}

double cs_l1_track(const double pos[2], const double vg[2], const double a[2], const double b[2],
                   double period_s, double damping)
{
    double V = sqrt(dot2(vg, vg));
    double L1 = cs_l1_distance(period_s, damping, V);
    double ab[2] = {b[0] - a[0], b[1] - a[1]}, n = sqrt(dot2(ab, ab));
    if (n < 1e-6) return 0;
    ab[0] /= n, ab[1] /= n;
    double ap[2] = {pos[0] - a[0], pos[1] - a[1]};
    double nu2 = atan2(cross_r(vg, ab), dot2(vg, ab));
    double s1 = clampd(cross_r(ap, ab) / L1, -0.7071, 0.7071);
    double nu = clampd(asin(s1) + nu2, -M_PI / 2, M_PI / 2);
    return 4 * damping * damping * V * V / L1 * sin(nu);
}

double cs_l1_loiter(const double pos[2], const double vg[2], const double c[2], double R, int dir,
                    double period_s, double damping, int *circle)
{
    double V = sqrt(dot2(vg, vg));
    double L1 = cs_l1_distance(period_s, damping, V);
    double K = 4 * damping * damping;
    double r[2] = {pos[0] - c[0], pos[1] - c[1]}, d = sqrt(dot2(r, r));
    double u[2] = {1, 0};
    if (d > 1e-6) u[0] = r[0] / d, u[1] = r[1] / d;
    /* capture: L1 toward the centre */
    double xv = cross_r(u, vg), lv = -dot2(vg, u);
    double nu = clampd(atan2(xv, lv), -M_PI / 2, M_PI / 2);
    double a_cap = K * V * V / L1 * sin(nu);
    /* circle: PD on the radial error plus the centripetal term */
    double om = 2 * M_PI / period_s, kx = om * om, kv = 2 * damping * om;
    double e = d - R, vr = dot2(vg, u);
    double pd = kx * e + kv * vr;
    double vt = xv * dir;
    if (lv > 0 && vt < 0) pd = fmax(pd, 0); /* flying the wrong way: do not turn back outward */
    double ctr = vt * vt / fmax(0.5 * R, R + e);
    double a_circ = dir * (pd + ctr);
    /* capture only from outside the circle while it asks for less turn than the circle law
     * (ArduPilot AP_L1_Control::update_loiter) */
    int use_circ = !(e > 0 && dir * a_cap < dir * a_circ);
    if (circle) *circle = use_circ;
    return use_circ ? a_circ : a_cap;
}

void cs_tecs(const cs_model *m, double h, double h_cmd, double wz, double V, double V_cmd,
             double D, double T_avail, double mass, double *thrust, double *gamma_cmd)
{
    double g = m->env_gravity_mps2, gmax = m->guidance_climb_max_deg * D2R;
    /* climb-rate demand over ground, less the vertical wind the air path need not fly */
    double hdot = m->guidance_height_gain * (h_cmd - h) - wz;
    double gam_h = clampd(asin(clampd(hdot / fmax(V, 3), -1, 1)), -gmax, gmax);
    double vdot = clampd(m->guidance_speed_gain * (V_cmd - V), -0.3 * g, 0.3 * g);
    double T = D + mass * g * sin(gam_h) + mass * vdot;
    T = clampd(T, 0, T_avail);
    *thrust = T;
    /* the flight path spends what the thrust leaves after the speed demand */
    double gc = asin(clampd((T - D - mass * vdot) / (mass * g), -1, 1));
    /* idle thrust and too much energy (an updraft, a headwind gust): up to 4 m/s over the
     * speed demand the height demand keeps priority and the surplus goes into speed, rather
     * than zooming the aircraft up to shed it */
    if (T <= 0 && V < V_cmd + 4 && gc > gam_h) gc = gam_h;
    *gamma_cmd = gc;
}

void cs_guidance_init(const cs_model *m, cs_guidance *g, const double pos[3])
{
    memset(g, 0, sizeof *g);
    int n = m->mission_waypoints.n / 3;
    if (n > CS_WP_MAX) n = CS_WP_MAX;
    g->n_wp = n;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++) g->wp[i][k] = m->mission_waypoints.v[3 * i + k];
    g->leg_from[0] = pos[0];
    g->leg_from[1] = pos[1];
    g->v_cmd = m->scenario_speed_mps;
    g->h_cmd = m->scenario_altitude_m;
    if (m->scenario_flight_state == CS_FS_MISSION && n > 0) g->h_cmd = g->wp[0][2];
    g->climbing_out = m->guidance_start == CS_GSTART_HAND_LAUNCH;
}

void cs_guidance_wind(const cs_model *m, cs_guidance *g, const double wind[3], double dt)
{
    double k = dt > 0 ? 1 - exp(-dt / 20.0) : 0;
    if (!g->wind_init) {
        g->wind_est[0] = wind[0], g->wind_est[1] = wind[1];
        g->wind_init = 1;
    }
    g->wind_est[0] += k * (wind[0] - g->wind_est[0]);
    g->wind_est[1] += k * (wind[1] - g->wind_est[1]);
    double w = sqrt(dot2(g->wind_est, g->wind_est));
    g->v_cmd = clampd(w + m->guidance_wind_margin_mps, m->scenario_speed_mps,
                      fmax(m->scenario_speed_mps, m->guidance_speed_max_mps));
}

int cs_guidance_update(const cs_model *m, cs_guidance *g, const double pos[3],
                       const double vel[3], double *lat_acc)
{
    const double home[2] = {0, 0};
    double vg[2] = {vel[0], vel[1]};
    int hit = 0;
    if (g->climbing_out && pos[2] > g->h_cmd - 2) g->climbing_out = 0;
    if (m->scenario_flight_state == CS_FS_MISSION && g->n_wp > 0) {
        const double *b = g->wp[g->next];
        double ab[2] = {b[0] - g->leg_from[0], b[1] - g->leg_from[1]};
        double pb[2] = {b[0] - pos[0], b[1] - pos[1]};
        double n = sqrt(dot2(ab, ab));
        double along = n > 1e-6 ? (dot2(ab, ab) - dot2(pb, ab)) / n : n;
        /* accepted within the waypoint radius or the turn radius at this ground speed and
         * the bank limit (ArduPilot's turn distance), or once passed */
        double vg2 = dot2(vg, vg);
        double acc = fmax(m->guidance_wp_radius_m,
                          vg2 / (m->env_gravity_mps2 * tan(m->uav_bank_max_deg * D2R)));
        if (sqrt(dot2(pb, pb)) < acc || along >= n) {
            hit = 1;
            g->reached++;
            g->leg_from[0] = b[0];
            g->leg_from[1] = b[1];
            g->next = (g->next + 1) % g->n_wp;
            b = g->wp[g->next];
        }
        g->h_cmd = b[2];
        *lat_acc = cs_l1_track(pos, vg, g->leg_from, b, m->guidance_l1_period_s,
                               m->guidance_l1_damping);
    } else {
        *lat_acc = cs_l1_loiter(pos, vg, home, m->guidance_loiter_radius_m, 1,
                                m->guidance_l1_period_s, m->guidance_l1_damping, &g->mode_circle);
    }
    g->lat_acc = *lat_acc;
    return hit;
}
