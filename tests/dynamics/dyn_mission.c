/* Mission matrix (flight state x failure) with the timer trigger, the divergence guard, and
 * the files the mission runner writes. */
#include <unistd.h>

#include "dyn_util.h"
#include "mission.h"
#include "outdir.h"

static void test_matrix(void **st)
{
    (void)st;
    for (int fs = CS_FS_HAND_LAUNCH; fs <= CS_FS_APPROACH; fs++)
        for (int fl = CS_FAIL_NONE; fl <= CS_FAIL_GPS_LOSS; fl++) {
            cs_model m;
            cs_model_default(&m);
            m.scenario_flight_state = fs;
            m.scenario_failure = fl;
            m.scenario_altitude_m = 50;
            m.scenario_deploy_time_s = fs == CS_FS_HAND_LAUNCH ? 6 : 2;
            m.scenario_failure_time_s = m.scenario_deploy_time_s - 0.5;
            m.wind_speed_mps = 3;
            cs_sim_options o;
            cs_sim_options_default(&o);
            cs_sim *s = dyn_make(&m, &o);
            int r = cs_sim_run(s);
            cs_summary su;
            cs_summary_init(&su);
            cs_sim_fill_summary(s, &su);
            printf("state %d failure %d: deploy %.1f m, full inflation %s, landing %.2f m/s, "
                   "%.1f J, drift %.1f m, peak %.0f N\n",
                   fs, fl, su.deploy_altitude_m, isnan(su.full_inflation_time_s) ? "no" : "yes",
                   su.landing_speed_mps, su.impact_energy_J, su.drift_m, su.peak_opening_force_N);
            assert_int_equal(r, 0);
            assert_true(su.deployed);
            assert_true(su.landed);
            assert_true(isfinite(su.landing_speed_mps) && su.landing_speed_mps < 30);
            assert_string_equal(su.deploy_trigger, "timer");
            assert_true(fabs(su.deploy_time_s - m.scenario_deploy_time_s) < 1e-9);
            if (fl != CS_FAIL_NONE) assert_true(fabs(su.failure_time_s - m.scenario_failure_time_s) < 2e-3);
            if (fs != CS_FS_HAND_LAUNCH) assert_true(su.deploy_altitude_m > 20);
            /* events in mission order */
            size_t n;
            const cs_sim_event *e = cs_sim_events(s, &n);
            for (size_t i = 1; i < n; i++) assert_true(e[i].t_s >= e[i - 1].t_s);
            cs_sim_destroy(s);
        }
}

static void test_motor_tumbles(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.scenario_failure = CS_FAIL_TUMBLE; /* the prescribed tumble (motor now glides) */
    m.scenario_altitude_m = 60;
    m.scenario_deploy_time_s = 3;
    cs_sim_options o;
    cs_sim_options_default(&o);
    cs_sim *s = dyn_make(&m, &o);
    double maxq = 0;
    while (cs_sim_step(s) == 0 && cs_sim_time(s) < 2.9) {
        const cs_dyn_sample *d = cs_sim_state(s);
        if (fabs(d->omega_body[1]) > maxq) maxq = fabs(d->omega_body[1]);
    }
    printf("motor failure: max pitch rate %.0f deg/s\n", maxq * 180 / M_PI);
    assert_true(maxq > 3);
    cs_sim_destroy(s);
}

static void test_battery_sags(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.scenario_failure = CS_FAIL_BATTERY;
    m.scenario_failure_time_s = 1;
    m.scenario_deploy_time_s = 30;
    m.scenario_altitude_m = 100;
    cs_sim_options o;
    cs_sim_options_default(&o);
    cs_sim *s = dyn_make(&m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    size_t n;
    const cs_sim_row *r = cs_sim_rows(s, &n);
    double v0 = r[10].battery_v, vmin = v0, tstop = NAN;
    for (size_t i = 0; i < n; i++) {
        if (r[i].battery_v < vmin) vmin = r[i].battery_v;
        if (isnan(tstop) && r[i].t_s > 1 && r[i].thrust_N == 0) tstop = r[i].t_s;
    }
    printf("battery: %.2f V -> %.2f V, motor stops at %.2f s\n", v0, vmin, tstop);
    assert_true(vmin < 0.8 * v0);
    assert_true(tstop > 1 && tstop < 20);
    cs_sim_destroy(s);
}

static void test_divergence(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.parachute_cd0 = NAN; /* the canopy force becomes NaN at line stretch */
    cs_sim_options o;
    cs_sim_options_default(&o);
    cs_sim *s = dyn_make(&m, &o);
    assert_int_equal(cs_sim_run(s), 1);
    cs_summary su;
    cs_summary_init(&su);
    cs_sim_fill_summary(s, &su);
    printf("diverged: %s\n", su.message);
    assert_string_equal(su.status, "diverged");
    assert_non_null(strstr(su.message, "canopy"));
    assert_non_null(strstr(su.message, "t = "));
    size_t n;
    cs_sim_rows(s, &n);
    assert_true(n > 10); /* partial log kept */
    cs_sim_destroy(s);
}

static void test_outputs(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    char dir[256], err[256];
    snprintf(dir, sizeof dir, "/tmp/dyn_mission_%d", (int)getpid());
    cs_outdir o;
    assert_int_equal(cs_outdir_begin(&o, dir, 1, err, sizeof err), 0);
    cs_mission_opts mo;
    cs_mission_opts_default(&mo);
    mo.out_dir = o.stage_dir;
    mo.files = CS_MF_TRAJECTORY | CS_MF_PLOTS;
    cs_mission_result res;
    assert_int_equal(cs_mission_run(&m, &mo, &res), 0);
    const cs_summary s = res.summary;
    mo.dynamics = "multibody-x";
    assert_int_equal(cs_mission_run(&m, &mo, &res), 2);
    char p[1300];
    cs_outdir_path(&o, "trajectory.csv", p, sizeof p);
    FILE *f = fopen(p, "r");
    assert_non_null(f);
    char hdr[4096];
    assert_non_null(fgets(hdr, sizeof hdr, f));
    fclose(f);
    const char *cols[] = {"t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps", "speed_mps",
                          "roll_deg", "pitch_deg", "yaw_deg", "p_dps", "q_dps", "r_dps", "qw", "qx",
                          "qy", "qz", "canopy_x_m", "canopy_y_m", "canopy_z_m", "canopy_ax",
                          "canopy_ay", "canopy_az", "inflation", "canopy_radius_m", "phase",
                          "line_tension_N", "F_canopy_x_N", "F_payload_x_N", "F_gravity_z_N",
                          "F_added_x_N", "accel_g"};
    for (size_t i = 0; i < sizeof cols / sizeof cols[0]; i++) {
        char k[64];
        snprintf(k, sizeof k, "%s,", cols[i]);
        if (!strstr(hdr, k) && !strstr(hdr, cols[i])) fail_msg("missing column %s", cols[i]);
    }
    const char *files[] = {"events.csv", "scene.json", "plots/speed.png", "plots/top_view.png",
                           "plots/trajectory_3d.png", "plots/loads.png"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        cs_outdir_path(&o, files[i], p, sizeof p);
        if (!cs_path_exists(p)) fail_msg("missing %s", files[i]);
    }
    assert_true(s.real_time_factor > 0 && s.wall_time_s > 0);
    cs_outdir_abort(&o);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_matrix), cmocka_unit_test(test_motor_tumbles),
                                   cmocka_unit_test(test_battery_sags),
                                   cmocka_unit_test(test_divergence), cmocka_unit_test(test_outputs)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
