/* The long steps of the steady descent (sim.c descent_ticks: CS_DESCENT_TICKS sim.step_s
 * once fully inflated in air without turbulence or gust, with the timer trigger) against
 * fixed 1 ms steps (cs_sim_options.fixed_step), whole lumped missions from door open to
 * touchdown + settle: the Slybird from 300 m in calm air (the bench case), in a 6 m/s
 * sheared wind, at its lightest and heaviest take-off mass, the 10 kg fixture vehicle and a
 * small fast canopy. Tolerances: steady descent speed and landing speed within 0.5 %,
 * landing point within 0.5 m, time to ground within 0.5 %, and the long steps really taken
 * (fewer than 40 % of the fixed run's steps). With turbulence no long step in the descent. */
#include "dyn_util.h"

typedef struct {
    cs_summary sum;
    long steps, long_descent; /* steps; those of the descent longer than one base step */
    double last_t, land[3];
} outcome;

static void count(void *ctx, const cs_sim *s)
{
    outcome *o = ctx;
    double t = cs_sim_time(s);
    o->steps++;
    if (cs_sim_phase(s) == CS_PH_DESCENT && t - o->last_t > 1.5 * cs_sim_model(s)->sim_step_s)
        o->long_descent++;
    o->last_t = t;
}

static void run(const cs_model *m, int fixed, outcome *out)
{
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.keep_log = 0;
    o.fixed_step = fixed;
    out->steps = out->long_descent = 0;
    out->last_t = 0;
    o.on_step = count;
    o.step_ctx = out;
    cs_sim *s = dyn_make(m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    cs_summary_init(&out->sum);
    cs_sim_fill_summary(s, &out->sum);
    memcpy(out->land, cs_sim_get_results(s)->td_pos, sizeof out->land);
    cs_sim_destroy(s);
}

static void compare(const char *what, const cs_model *m)
{
    outcome a, b;
    run(m, 1, &a);
    run(m, 0, &b);
    const cs_summary *x = &a.sum, *y = &b.sum;
    double dl = hypot(a.land[0] - b.land[0], a.land[1] - b.land[1]);
    printf("%s: steps %ld / %ld; steady descent %.6f / %.6f m/s, landing %.6f / %.6f m/s, "
           "landing point %.3f m apart, time to ground %.4f / %.4f s\n",
           what, a.steps, b.steps, x->steady_descent_mps, y->steady_descent_mps,
           x->landing_speed_mps, y->landing_speed_mps, dl, x->time_to_ground_s,
           y->time_to_ground_s);
    assert_true(x->landed && y->landed);
    assert_int_equal(a.long_descent, 0);
    if (m->wind_turbulence != CS_TURB_NONE) { /* no long steps in the descent */
        assert_int_equal(b.long_descent, 0);
        return;
    }
    assert_true(b.long_descent > 0 && b.steps < 0.4 * a.steps);
    assert_true(rel(y->steady_descent_mps, x->steady_descent_mps) < 0.005);
    assert_true(rel(y->landing_speed_mps, x->landing_speed_mps) < 0.005);
    assert_true(rel(y->time_to_ground_s, x->time_to_ground_s) < 0.005);
    assert_true(dl < 0.5);
}

static void model(cs_model *m, const char *path, double alt)
{
    char err[512];
    assert_int_equal(cs_model_load(m, path, err, sizeof err), 0);
    m->scenario_altitude_m = alt;
    m->scenario_flight_state = CS_FS_CRUISE;
    m->scenario_failure_time_s = 1;
    m->scenario_deploy_time_s = 1.5;
    m->scenario_duration_s = 200;
}

static void test_slybird(void **st)
{
    (void)st;
    cs_model m;
    model(&m, "models/slybird.ini", 300);
    compare("slybird 300 m calm", &m);
    model(&m, "models/slybird.ini", 150);
    m.wind_speed_mps = 6;
    m.wind_direction_deg = 200;
    compare("slybird 150 m, 6 m/s wind", &m);
    model(&m, "models/slybird.ini", 100);
    m.uav_mass_kg = 3.5;
    compare("slybird 100 m, 3.5 kg", &m);
    model(&m, "models/slybird.ini", 100);
    m.uav_mass_kg = 5.0;
    compare("slybird 100 m, 5.0 kg", &m);
    model(&m, "models/slybird.ini", 100);
    m.parachute_diameter_m = 1.6; /* a small canopy: fast descent, quick dynamics */
    compare("slybird 100 m, 1.6 m canopy", &m);
    model(&m, "models/slybird.ini", 100);
    m.wind_speed_mps = 4;
    m.wind_turbulence = CS_TURB_LIGHT;
    compare("slybird 100 m, light turbulence", &m);
}

static void test_uav10(void **st)
{
    (void)st;
    cs_model m;
    model(&m, "tests/fixtures/uav10.ini", 150);
    compare("uav10 150 m calm", &m);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_slybird), cmocka_unit_test(test_uav10)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
