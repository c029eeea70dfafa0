/* Failures as physics makes them: a jammed elevator departs into a deep-stall fall (sink
 * > 8 m/s, accelerometer 0.3-1.2 g: not a free fall), a jammed aileron into a spiral dive,
 * a motor failure glides at the airframe's L/D, rates decay by aerodynamic damping, the
 * glide policy asks for deployment at guidance.min_glide_alt_m, a mission failure on a
 * waypoint happens there. */
#include "veh_util.h"

#include "airframe.h"

#define G0 9.81

/* Full sim, Slybird, loitering at 110 m, loss of control at 20 s; no deployment. Returns the
 * first time after the failure the sink rate exceeds sink_lim, and the range of the
 * specific force magnitude (g) from t_fail + skip to touchdown. */
static double loc_run(int surface, double sink_lim, double skip, double *fmin, double *fmax,
                      double *sink_end)
{
    cs_model m;
    veh_slybird(&m);
    m.scenario_flight_state = CS_FS_LOITER;
    m.scenario_altitude_m = 110;
    m.scenario_failure = CS_FAIL_LOSS_OF_CONTROL;
    m.scenario_failure_time_s = 20;
    m.scenario_deploy_time_s = 36000;
    m.airframe_jam_surface = surface;
    cs_sim *s = veh_sim(&m, 90);
    double t_hit = NAN;
    *fmin = 1e9, *fmax = 0;
    int rc;
    while ((rc = cs_sim_step(s)) == 0) {
        const cs_dyn_sample *d = cs_sim_state(s);
        double t = cs_sim_time(s);
        if (cs_sim_phase(s) == CS_PH_LANDED) break;
        if (t < 20) continue;
        if (isnan(t_hit) && -d->vel[2] > sink_lim) t_hit = t - 20;
        if (t >= 20 + skip && d->pos[2] > 0.5) {
            const double *f = d->spec_force_body;
            double a = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) / G0;
            if (a < *fmin) *fmin = a;
            if (a > *fmax) *fmax = a;
            *sink_end = -d->vel[2];
        }
    }
    cs_sim_destroy(s);
    return t_hit;
}

static void test_elevator_jam_falls(void **st)
{
    (void)st;
    double fmin, fmax, sink;
    double f0min, f0max;
    loc_run(CS_JAM_ELEVATOR, 8, 0, &f0min, &f0max, &sink);
    /* from 1 s after the jam: the pull-up of the first second is still flight (1.26 g) */
    double th = loc_run(CS_JAM_ELEVATOR, 8, 1, &fmin, &fmax, &sink);
    printf("elevator jammed -30 deg at 110 m: sink > 8 m/s after %.2f s, |f| %.2f..%.2f g from "
           "1 s after the jam (%.2f..%.2f g from the jam), sink before impact %.2f m/s\n", th,
           fmin, fmax, f0min, f0max, sink);
    assert_true(th < 4);
    assert_true(fmin > 0.3 && fmax < 1.2);
    assert_true(sink > 8 && sink < 11);
}

/* a jammed aileron rolls the aircraft into a spiral dive: steep, fast and loaded */
static void test_aileron_jam_spirals(void **st)
{
    (void)st;
    double fmin, fmax, sink;
    double th = loc_run(CS_JAM_AILERON, 12, 1, &fmin, &fmax, &sink);
    printf("aileron jammed at 110 m: sink > 12 m/s after %.2f s, |f| %.2f..%.2f g, sink before "
           "impact %.2f m/s\n", th, fmin, fmax, sink);
    assert_true(th < 4);
    assert_true(sink > 12);
    assert_true(fmax > 1.2); /* a spiral dive pulls g: not a stall */
}

/* Roll damping alone (airframe in a steady stream along the nose, C_n_p = C_l_r = 0): the
 * rate decays as p0 exp(-t/tau), tau = -4 Ixx / (C_l_p rho V S b^2) (34 ms); 1 % at 3 tau. */
static void test_roll_damping_analytic(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    m.airframe_cn_p = 0;
    m.airframe_cl_r = 0;
    m.airframe_cm0 = 0;
    cs_airframe a;
    memset(&a, 0, sizeof a);
    a.q[0] = 1;
    a.w[0] = 3;
    double V = 12, rho = 1.225, vel[3] = {V, 0, 0}, wind[3] = {0, 0, 0}, F[3], dt = 1e-4;
    /* stream along body x: alpha = -atan... keep it along the nose: vel along ground x with
     * identity attitude (body x = east); rolling about the stream leaves alpha, beta at 0 */
    for (int i = 0; i < 1000; i++) {
        cs_airframe_force(&m, &a, vel, wind, rho, 0, F);
        cs_airframe_rotate(&m, &a, dt);
    }
    double b = m.uav_wingspan_m, S = m.uav_wing_area_m2;
    double tau = -4 * m.airframe_ixx_kgm2 / (m.airframe_cl_p * rho * V * S * b * b);
    double p_ref = 3 * exp(-0.1 / tau);
    printf("roll damping: p(0.1 s) = %.5f rad/s, analytic %.5f (tau %.4f s)\n", a.w[0], p_ref, tau);
    assert_true(fabs(a.w[0] - p_ref) < 0.01 * p_ref);
}

/* The jam clears after 4 s: the rates the departure built up decay (pitch and roll damping
 * with the autopilot back on both surfaces) and the aircraft glides again. */
static void test_jam_release_damps(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    m.env_atmosphere = CS_ATM_CONSTANT;
    m.scenario_altitude_m = 200;
    m.scenario_failure = CS_FAIL_LOSS_OF_CONTROL;
    m.scenario_failure_time_s = 1;
    m.airframe_jam_release_s = 4;
    veh_free f;
    veh_free_init(&m, &f);
    double wind[3] = {0, 0, 0}, dt = 1e-3, wpeak = 0, wend = 0, sink_end = 0;
    while (f.t < 20) {
        veh_free_step(&m, &f, wind, 1.225, dt);
        double w = sqrt(f.u.af.w[0] * f.u.af.w[0] + f.u.af.w[1] * f.u.af.w[1] +
                        f.u.af.w[2] * f.u.af.w[2]);
        if (f.t < 5 && w > wpeak) wpeak = w;
        if (f.t > 19) wend = fmax(wend, w), sink_end = -f.vel[2];
    }
    printf("jam released: peak rate %.2f rad/s during the jam, %.4f rad/s 14 s after the "
           "release, sink %.2f m/s\n", wpeak, wend, sink_end);
    assert_true(f.u.loc && !f.u.jam_active);
    assert_true(wpeak > 0.5);
    assert_true(wend < 0.02 * wpeak);
    assert_true(sink_end < 3);
}

/* Motor failure in wings-level cruise: the autopilot holds 12 m/s and the aircraft glides at
 * the airframe's L/D at that speed, C_L/C_D with C_L = 2 m g cos(gamma)/(rho V^2 S),
 * C_D = cd0 + k C_L^2 (Slybird: 7.8); 1 %. */
static void test_motor_glide_ld(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    m.env_atmosphere = CS_ATM_CONSTANT;
    m.scenario_altitude_m = 150;
    m.scenario_failure = CS_FAIL_MOTOR;
    m.scenario_failure_time_s = 2;
    m.scenario_deploy_time_s = 36000;
    cs_sim *s = veh_sim(&m, 30);
    double sh = 0, sv = 0, smax = 0;
    while (cs_sim_step(s) == 0) {
        const cs_dyn_sample *d = cs_sim_state(s);
        double t = cs_sim_time(s);
        if (t > 12) {
            sh += hypot(d->vel[0], d->vel[1]);
            sv += -d->vel[2];
            double V = sqrt(d->vel[0] * d->vel[0] + d->vel[1] * d->vel[1] + d->vel[2] * d->vel[2]);
            if (fabs(V - 12) > smax) smax = fabs(V - 12);
        }
    }
    cs_sim_destroy(s);
    double ld = sh / sv, gam = atan(1 / ld);
    double mass = cs_model_total_mass(&m), k = 1 / (4 * m.uav_cd0 * m.uav_glide_ratio * m.uav_glide_ratio);
    double cl = 2 * mass * G0 * cos(gam) / (1.225 * 144 * m.uav_wing_area_m2);
    double ld_ref = cl / (m.uav_cd0 + k * cl * cl);
    printf("motor failure: glide L/D %.3f (analytic %.3f at 12 m/s), airspeed within %.3f m/s\n",
           ld, ld_ref, smax);
    assert_true(fabs(ld - ld_ref) < 0.01 * ld_ref);
    assert_true(smax < 0.2);
}

/* Guided flight, motor lost at 100 m: the autopilot glides home; at guidance.min_glide_alt_m
 * (30 m) it asks for deployment (RC deploy), not before. */
static void test_glide_policy_min_alt(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    m.env_atmosphere = CS_ATM_CONSTANT;
    m.scenario_flight_state = CS_FS_LOITER;
    m.scenario_altitude_m = 100;
    m.scenario_failure = CS_FAIL_MOTOR;
    m.scenario_failure_time_s = 30;
    veh_free f;
    veh_free_init(&m, &f);
    double wind[3] = {0, 0, 0}, z_deploy = NAN, rmax = 0;
    while (f.t < 200 && f.pos[2] > 5) {
        veh_free_step(&m, &f, wind, 1.225, 1e-3);
        if (f.u.rc_deploy && isnan(z_deploy)) z_deploy = f.pos[2];
        if (f.t > 30) rmax = fmax(rmax, hypot(f.pos[0], f.pos[1]));
    }
    printf("powerless glide from 100 m: deployment asked at %.2f m; max %.0f m from home\n",
           z_deploy, rmax);
    assert_true(z_deploy <= 30 && z_deploy > 29);
    assert_true(rmax < 120); /* kept circling home */
}

/* Mission: the failure on reaching waypoint 2 happens within the waypoint radius of it. */
static void test_failure_on_waypoint(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    m.scenario_flight_state = CS_FS_MISSION;
    m.scenario_altitude_m = 80;
    m.scenario_failure = CS_FAIL_MOTOR;
    m.guidance_failure_waypoint = 2;
    m.guidance_min_glide_alt_m = 0;
    veh_free f;
    veh_free_init(&m, &f);
    double wind[3] = {0, 0, 0};
    while (f.t < 300 && !f.u.failed) veh_free_step(&m, &f, wind, 1.2, 1e-3);
    const double *wp = &m.mission_waypoints.v[3];
    double d = hypot(f.pos[0] - wp[0], f.pos[1] - wp[1]);
    printf("failure at waypoint 2 (%.0f,%.0f): t = %.1f s, %.1f m from it, altitude %.1f m "
           "(demand %.0f)\n", wp[0], wp[1], f.t, d, f.pos[2], wp[2]);
    assert_true(f.u.failed);
    assert_true(d < m.guidance_wp_radius_m + 1);
    assert_true(fabs(f.pos[2] - wp[2]) < 10);
}

int main(void)
{
    const struct CMUnitTest t[] = {
        cmocka_unit_test(test_elevator_jam_falls),   cmocka_unit_test(test_aileron_jam_spirals),
        cmocka_unit_test(test_roll_damping_analytic), cmocka_unit_test(test_jam_release_damps),
        cmocka_unit_test(test_motor_glide_ld),        cmocka_unit_test(test_glide_policy_min_alt),
        cmocka_unit_test(test_failure_on_waypoint)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
