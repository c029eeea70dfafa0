/* Halving the step changes landing speed, time to ground and drift by < 0.5 %. */
#include "dyn_util.h"


static void run(const cs_model *m, cs_summary *out)
{
    cs_sim_options o;
    cs_sim_options_default(&o);
    cs_sim *s = dyn_make(m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    cs_summary_init(out);
    cs_sim_fill_summary(s, out);
    cs_sim_destroy(s);
}

static void halving(double wind, int failure)
{
    cs_model m;
    cs_model_default(&m);
    m.wind_speed_mps = wind;
    m.scenario_failure = failure;
    m.scenario_altitude_m = 40;
    cs_summary a, b;
    m.sim_step_s = 1e-3;
    run(&m, &a);
    m.sim_step_s = 5e-4;
    run(&m, &b);
    printf("wind %.0f failure %d: landing %.5f / %.5f m/s, time %.5f / %.5f s, drift %.5f / "
           "%.5f m\n",
           wind, failure, a.landing_speed_mps, b.landing_speed_mps, a.time_to_ground_s,
           b.time_to_ground_s, a.drift_m, b.drift_m);
    assert_true(a.landed && b.landed);
    assert_true(rel(a.landing_speed_mps, b.landing_speed_mps) < 0.005);
    assert_true(rel(a.time_to_ground_s, b.time_to_ground_s) < 0.005);
    assert_true(rel(a.drift_m, b.drift_m) < 0.005);
}

static void test_step(void **st)
{
    (void)st;
    halving(0, CS_FAIL_BATTERY);
    halving(6, CS_FAIL_BATTERY);
    halving(3, CS_FAIL_MOTOR);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_step)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
