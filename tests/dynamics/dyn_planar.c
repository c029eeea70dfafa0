/* Zero wind, zero initial sideslip: the motion stays in its plane (lateral drift < 1 mm). */
#include "dyn_util.h"


static void planar(int failure, int state)
{
    cs_model m;
    cs_model_default(&m);
    m.wind_speed_mps = 0;
    m.scenario_heading_deg = 90; /* east: the plane is x-z, lateral is y */
    m.scenario_failure = failure;
    m.scenario_flight_state = state;
    m.scenario_altitude_m = 60;
    m.scenario_deploy_time_s = 2;
    cs_sim_options o;
    cs_sim_options_default(&o);
    cs_sim *s = dyn_make(&m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    size_t n;
    const cs_sim_row *r = cs_sim_rows(s, &n);
    double ymax = 0, cy = 0;
    for (size_t i = 0; i < n; i++) {
        if (fabs(r[i].d.pos[1]) > ymax) ymax = fabs(r[i].d.pos[1]);
        if (fabs(r[i].d.canopy_pos[1]) > cy) cy = fabs(r[i].d.canopy_pos[1]);
    }
    printf("failure %d state %d: %zu rows, max |y| payload %.3g m, canopy %.3g m, landed at x = "
           "%.2f m\n",
           failure, state, n, ymax, cy, r[n - 1].d.pos[0]);
    assert_true(cs_sim_phase(s) == CS_PH_LANDED);
    assert_true(ymax < 1e-3);
    assert_true(cy < 1e-3);
    cs_sim_destroy(s);
}

static void test_planar(void **st)
{
    (void)st;
    planar(CS_FAIL_BATTERY, CS_FS_CRUISE);
    planar(CS_FAIL_MOTOR, CS_FS_CRUISE);
    planar(CS_FAIL_NONE, CS_FS_CLIMB);
    planar(CS_FAIL_OPERATOR, CS_FS_APPROACH);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_planar)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
