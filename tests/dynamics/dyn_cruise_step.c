/* The long steps of steady flight (sim.c step_ticks: 2 sim.step_s in the unguided cruise and
 * the autopilot's glide after a battery or motor failure, until the board decides) against
 * fixed 1 ms steps (cs_sim_options.fixed_step), whole lumped missions of the default Slybird:
 * with the timer trigger, landing speed, impact energy, deploy altitude, drift and time to
 * ground within 0.5 %, the door-open time identical, and the long steps really taken (fewer
 * than 80 % of the fixed run's steps). With SIL firmware (5 sim.step_s in the powered cruise
 * and the glide until the board's outputs move, the pins held over the step, the firmware run
 * to its end; PIL takes the same steps): the trigger's decision and the door-open time within
 * 20 ms (one firmware loop),
 * landing speed within 0.5 %, landing point within 1 m, and fewer than 80 % of the steps. */
#include "dyn_util.h"
#include "fwlink_trigger.h"

typedef struct {
    cs_summary sum;
    long steps;
    double door_t, det_t, td[3];
} outcome;

static void count(void *ctx, const cs_sim *s)
{
    (void)s;
    (*(long *)ctx)++;
}

static void run(const cs_model *m, const char *fw, int fixed, outcome *out)
{
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.keep_log = 0;
    o.fixed_step = fixed;
    out->steps = 0;
    o.on_step = count;
    o.step_ctx = &out->steps;
    cs_trigger trig;
    char err[512];
    if (fw) {
        assert_int_equal(cs_fw_trigger_create(m, fw, &trig, err, sizeof err), 0);
        o.trigger = &trig;
    }
    cs_sim *s = dyn_make(m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    cs_summary_init(&out->sum);
    cs_sim_fill_summary(s, &out->sum);
    const cs_sim_results *r = cs_sim_get_results(s);
    out->door_t = r->ev_t[CS_EV_DOOR_OPEN];
    out->det_t = r->ev_t[CS_EV_DETECTION];
    memcpy(out->td, r->td_pos, sizeof out->td);
    cs_sim_destroy(s);
    if (fw) cs_fw_trigger_destroy(&trig);
}

static void compare(const cs_model *m, const char *fw, double door_tol_s)
{
    outcome a, b;
    run(m, fw, 1, &a);
    run(m, fw, 0, &b);
    const cs_summary *x = &a.sum, *y = &b.sum;
    if (fw) {
        double dx = a.td[0] - b.td[0], dy = a.td[1] - b.td[1];
        printf("%s: steps %ld / %ld; landing %.6f / %.6f m/s, point moved %.3f m, decision "
               "%.4f / %.4f s, door %.4f / %.4f s\n",
               fw, a.steps, b.steps, x->landing_speed_mps, y->landing_speed_mps,
               sqrt(dx * dx + dy * dy), a.det_t, b.det_t, a.door_t, b.door_t);
        assert_true(x->landed && y->landed);
        assert_int_equal(x->deployed, y->deployed);
        assert_true(b.steps < 0.8 * a.steps);
        assert_true(rel(x->landing_speed_mps, y->landing_speed_mps) < 0.005);
        assert_true(sqrt(dx * dx + dy * dy) < 1.0);
        if (!x->deployed) return;
        assert_true(fabs(a.det_t - b.det_t) <= door_tol_s + 1e-9);
        assert_true(fabs(a.door_t - b.door_t) <= door_tol_s + 1e-9);
        return;
    }
    printf("%s: steps %ld / %ld; landing %.6f / %.6f m/s, energy %.5f / %.5f J, deploy alt "
           "%.5f / %.5f m, drift %.5f / %.5f m, door %.4f / %.4f s\n",
           fw ? fw : "timer", a.steps, b.steps, x->landing_speed_mps, y->landing_speed_mps,
           x->impact_energy_J, y->impact_energy_J, x->deploy_altitude_m, y->deploy_altitude_m,
           x->drift_m, y->drift_m, a.door_t, b.door_t);
    assert_true(x->landed && y->landed);
    assert_true(b.steps < 0.8 * a.steps);
    assert_true(rel(x->landing_speed_mps, y->landing_speed_mps) < 0.005);
    assert_true(rel(x->impact_energy_J, y->impact_energy_J) < 0.005);
    assert_int_equal(x->deployed, y->deployed);
    if (!x->deployed) return; /* a glide to the ground (no deployment): speed and energy */
    assert_true(rel(x->deploy_altitude_m, y->deploy_altitude_m) < 0.005);
    assert_true(rel(x->drift_m, y->drift_m) < 0.005);
    assert_true(rel(x->time_to_ground_s, y->time_to_ground_s) < 0.005);
    assert_true(fabs(a.door_t - b.door_t) <= door_tol_s + 1e-9);
}

static void model(cs_model *m, double wind, int turb, int failure)
{
    char err[512];
    assert_int_equal(cs_model_load(m, "models/slybird.ini", err, sizeof err), 0);
    m->wind_speed_mps = wind;
    m->wind_turbulence = turb;
    m->scenario_failure = failure;
}

static void test_timer(void **st)
{
    (void)st;
    cs_model m;
    model(&m, 4, CS_TURB_LIGHT, CS_FAIL_BATTERY);
    m.scenario_failure_time_s = 8.3;
    m.scenario_deploy_time_s = 14.0;
    compare(&m, NULL, 0);
    model(&m, 0, CS_TURB_NONE, CS_FAIL_MOTOR);
    m.scenario_deploy_time_s = 12.5;
    compare(&m, NULL, 0);
    model(&m, 6, CS_TURB_MODERATE, CS_FAIL_BATTERY);
    m.scenario_deploy_time_s = 15.0;
    compare(&m, NULL, 0);
}

static void test_sil_battery(void **st)
{
    (void)st;
    cs_model m;
    model(&m, 0, CS_TURB_NONE, CS_FAIL_BATTERY);
    compare(&m, "sil", 0.020);
    model(&m, 5, CS_TURB_LIGHT, CS_FAIL_BATTERY);
    m.scenario_failure_time_s = 11.7;
    compare(&m, "sil", 0.020);
}

static void test_sil_motor(void **st)
{
    (void)st;
    cs_model m;
    model(&m, 3, CS_TURB_NONE, CS_FAIL_MOTOR);
    compare(&m, "sil", 0.020);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_timer), cmocka_unit_test(test_sil_battery),
                                   cmocka_unit_test(test_sil_motor)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
