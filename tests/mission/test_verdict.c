/* The run's report: the recovery verdict (cs_mission_verdict), the one criterion of run and
 * scenarios: a canopy deployed too low to inflate (unsafe, "not fully inflated at touchdown"), a
 * safe default landing made unsafe by a low [safety] limit (the reason names the energy and the
 * limit), no deployment; the scenario rows' judgement (a missed fall is a failure, a
 * deploy row cannot pass without a deployment, outside rows are never a pass); absolute *_time_s keys; the logged rows carry the step-rate peaks;
 * the plots' event markers and time window; the nearest-command suggestion.
 * Tolerances: the log's peaks equal the summary's to 1e-12 relative (the same numbers,
 * copied); event times are exact (same clock). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
/* cmocka after the standard headers */
#include <cmocka.h>

#include "mission.h"
#include "scenarios.h"
#include "sim.h"
#include "sim_report.h"

static int has_reason(const cs_summary *s, const char *frag)
{
    for (int i = 0; i < s->n_verdict_reasons; i++)
        if (strstr(s->verdict_reasons[i], frag)) return 1;
    return 0;
}

static cs_mission_result fly(cs_model *m, const char *firmware)
{
    cs_mission_opts o;
    cs_mission_opts_default(&o);
    o.firmware = firmware;
    cs_mission_result r;
    assert_int_equal(cs_mission_run(m, &o, &r), 0);
    return r;
}

static void test_safe_default(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    assert_true(m.safety_impact_energy_max_J == 73); /* ASTM F3389 */
    cs_mission_result r = fly(&m, "none");
    assert_string_equal(r.summary.verdict, "safe");
    assert_int_equal(r.summary.n_verdict_reasons, 0);
    assert_true(r.summary.impact_energy_J < 73);
    /* the same landing with a limit below its energy */
    double e = r.summary.impact_energy_J;
    m.safety_impact_energy_max_J = 10;
    r = fly(&m, "none");
    assert_string_equal(r.summary.verdict, "unsafe");
    assert_int_equal(r.summary.n_verdict_reasons, 1);
    char want[128];
    snprintf(want, sizeof want, "impact energy %.3g J above the [safety] limit 10 J", e);
    if (!has_reason(&r.summary, want))
        fail_msg("want '%s', got '%s'", want, r.summary.verdict_reasons[0]);
}

static void test_never_inflated(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.scenario_altitude_m = 4; /* the timer deploys at 4 m: no room to inflate */
    cs_mission_result r = fly(&m, "none");
    assert_int_equal(r.summary.deployed, 1);
    assert_true(isnan(r.summary.full_inflation_altitude_m));
    assert_string_equal(r.summary.verdict, "unsafe");
    assert_true(has_reason(&r.summary, "not fully inflated at touchdown"));
    assert_true(has_reason(&r.summary, "above the [safety] limit 73 J"));
    assert_false(has_reason(&r.summary, "not deployed"));
}

static void test_not_deployed(void **st)
{
    (void)st;
    cs_summary s;
    cs_summary_init(&s);
    cs_model m;
    cs_model_default(&m);
    s.landed = 1;
    s.impact_energy_J = 700;
    assert_int_equal(cs_mission_verdict(&m, &s), CS_VERDICT_UNSAFE);
    assert_string_equal(s.verdict_reasons[0], "not deployed");
    assert_string_equal(s.verdict_reasons[1], "impact energy 700 J above the [safety] limit 73 J");
    /* not landed, no deployment: still flying, nothing to judge */
    s.landed = 0;
    assert_int_equal(cs_mission_verdict(&m, &s), CS_VERDICT_FLYING);
    assert_string_equal(s.verdict, "safe");
    assert_int_equal(s.n_verdict_reasons, 0);
    /* a diverged run is not a safe one */
    snprintf(s.status, sizeof s.status, "diverged");
    assert_int_equal(cs_mission_verdict(&m, &s), CS_VERDICT_UNSAFE);
}

/* A row as the matrix file gives it (src/vehicle/scenario_table.h). */
static cs_scen_row row(int expect, int wind, double wind_mps)
{
    cs_scen_row r;
    memset(&r, 0, sizeof r);
    snprintf(r.name, sizeof r.name, "r");
    r.expect = expect;
    r.wind = wind;
    r.wind_mps = wind_mps;
    r.operator_after_s = NAN;
    return r;
}

static void test_scenario_judge(void **st)
{
    (void)st;
    cs_scen_table t;
    memset(&t, 0, sizeof t);
    t.descent_max_mps = 6;
    t.wind_limit_mps = 2;
    t.turb_limit = 0;
    cs_scen_result x;
    memset(&x, 0, sizeof x);
    x.ran = x.status_ok = x.landed = 1;
    x.servo_open_s = NAN; /* as cs_scen_run_row leaves it: no servo-open command */
    snprintf(x.trigger, sizeof x.trigger, "none");
    x.impact_energy_J = 389;
    x.descent_mps = 14;
    x.impact_limit_J = 73;
    char why[600];
    /* a failure the firmware missed is a failed row with the reason */
    cs_scen_row r = row(CS_SCEN_EXPECT_DEPLOY, CS_SCEN_CALM, 0);
    assert_int_equal(cs_scen_judge(&t, &r, &x, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "missed"));
    assert_non_null(strstr(why, "389 J"));
    /* even a soft landing without a deployment cannot pass a deploy row */
    x.impact_energy_J = 5;
    x.descent_mps = 1;
    assert_int_equal(cs_scen_judge(&t, &r, &x, why, sizeof why), CS_SCEN_FAIL);
    /* deployed, inflated, within the model's limit: pass */
    x.deployed = x.inflated = 1;
    snprintf(x.trigger, sizeof x.trigger, "sink");
    x.impact_energy_J = 53.4;
    x.descent_mps = 4.41;
    assert_int_equal(cs_scen_judge(&t, &r, &x, why, sizeof why), CS_SCEN_PASS);
    /* the limit is the row model's [safety] impact_energy_max_J (33.9 J: FAA category 3) */
    x.impact_limit_J = 33.9;
    assert_int_equal(cs_scen_judge(&t, &r, &x, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "impact 53.4 J (limit 33.9 J)"));
    x.impact_limit_J = 73;
    /* not inflated before touchdown */
    x.inflated = 0;
    assert_int_equal(cs_scen_judge(&t, &r, &x, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "not fully inflated"));
    x.inflated = 1;
    /* a diverged run fails */
    x.status_ok = 0;
    snprintf(x.status, sizeof x.status, "diverged");
    assert_int_equal(cs_scen_judge(&t, &r, &x, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "diverged"));
    x.status_ok = 1;
    /* above the wind limit, or in turbulence beyond turbulence_limit: outside, never a pass */
    cs_scen_row w = row(CS_SCEN_EXPECT_DEPLOY, CS_SCEN_WIND, 5);
    assert_int_equal(cs_scen_judge(&t, &w, &x, why, sizeof why), CS_SCEN_OUTSIDE);
    assert_non_null(strstr(why, "wind 5 m/s above the vehicle's recovery limit 2 m/s"));
    cs_scen_row tb = row(CS_SCEN_EXPECT_DEPLOY, CS_SCEN_TURB, 2);
    assert_int_equal(cs_scen_judge(&t, &tb, &x, why, sizeof why), CS_SCEN_OUTSIDE);
    /* a nominal row is judged in any weather: a deployment there is a false one */
    cs_scen_row q = row(CS_SCEN_EXPECT_NO_DEPLOY, CS_SCEN_TURB, 8);
    assert_int_equal(cs_scen_judge(&t, &q, &x, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "false deployment by sink"));
    x.deployed = 0;
    assert_int_equal(cs_scen_judge(&t, &q, &x, why, sizeof why), CS_SCEN_PASS);
    /* a servo-open command or a relay cut without a door opening is a false release too */
    x.servo_open_s = 21.5;
    assert_int_equal(cs_scen_judge(&t, &q, &x, why, sizeof why), CS_SCEN_FAIL);
    x.servo_open_s = NAN;
    x.relay = 1;
    assert_int_equal(cs_scen_judge(&t, &q, &x, why, sizeof why), CS_SCEN_FAIL);
    x.relay = 0;
    /* below the envelope: outside whatever happened */
    cs_scen_row lo = row(CS_SCEN_EXPECT_OUTSIDE, CS_SCEN_CALM, 0);
    assert_int_equal(cs_scen_judge(&t, &lo, &x, why, sizeof why), CS_SCEN_OUTSIDE);
    assert_non_null(strstr(cs_scen_legend(), "dh = height lost from door open to full inflation"));
    /* the file beside the model */
    char path[256];
    cs_scen_matrix_path("models/slybird.ini", path, sizeof path);
    assert_string_equal(path, "models/slybird.scenarios");
    cs_scen_matrix_path("a/b", path, sizeof path);
    assert_string_equal(path, "a/b.scenarios");
}

static void test_absolute_times_and_logged_peaks(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    cs_sim_options so;
    cs_sim_options_default(&so);
    char err[256];
    cs_sim *sim = cs_sim_create(&m, &so, err, sizeof err);
    assert_non_null(sim);
    assert_int_equal(cs_sim_run(sim), 0);
    cs_summary s;
    cs_summary_init(&s);
    cs_sim_fill_summary(sim, &s);
    /* every *_time_s is mission time: ordered events, the peak after line stretch */
    assert_true(s.failure_time_s <= s.deploy_time_s);
    assert_true(s.deploy_time_s < s.line_stretch_time_s);
    assert_true(s.line_stretch_time_s < s.peak_opening_time_s);
    assert_true(s.peak_opening_time_s <= s.sim_time_s);
    assert_true(s.peak_opening_after_stretch_s == s.peak_opening_time_s - s.line_stretch_time_s);
    assert_true(s.full_inflation_time_s > s.line_stretch_time_s);
    /* the 100 Hz log carries the 1 ms step's peaks */
    size_t n;
    const cs_sim_row *rows = cs_sim_rows(sim, &n);
    double T = 0, F = 0;
    for (size_t i = 0; i < n; i++) {
        const double *f = rows[i].d.F_canopy;
        if (rows[i].d.line_tension_N > T) T = rows[i].d.line_tension_N;
        if (rows[i].t_s >= s.line_stretch_time_s) {
            double fm = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
            if (fm > F) F = fm;
        }
    }
    assert_true(fabs(T - s.peak_line_tension_N) <= 1e-12 * s.peak_line_tension_N);
    assert_true(fabs(F - s.peak_opening_force_N) <= 1e-12 * s.peak_opening_force_N);
    cs_sim_destroy(sim);
}

static void test_plot_markers(void **st)
{
    (void)st;
    cs_summary s;
    cs_summary_init(&s);
    const char *names[] = {"failure",       "detection",    "motor_cut",      "door_open",
                           "pack_ejection", "line_stretch", "full_inflation", "touchdown"};
    const double t[] = {6.0, 15.121, 15.121, 15.841, 15.841, 16.257, 18.086, 18.8008};
    for (int i = 0; i < 8; i++) {
        s.events[i].t_s = t[i];
        snprintf(s.events[i].name, sizeof s.events[i].name, "%s", names[i]);
    }
    s.n_events = 8;
    s.failure_time_s = 6.0;
    cs_plot_marker mk[CS_PLOT_MAX_MARKERS];
    double t0, t1;
    int n = cs_report_markers(&s, 20.8, mk, CS_PLOT_MAX_MARKERS, &t0, &t1);
    assert_int_equal(n, 6); /* motor cut and pack ejection are not marked */
    assert_string_equal(mk[0].label, "failure 6.00 s");
    assert_string_equal(mk[1].label, "detection 15.12 s");
    assert_string_equal(mk[2].label, "door open 15.84 s");
    assert_string_equal(mk[3].label, "line stretch 16.26 s");
    assert_string_equal(mk[4].label, "full inflation 18.09 s");
    assert_string_equal(mk[5].label, "touchdown 18.80 s");
    assert_true(mk[3].t == 16.257);
    assert_true(t0 == 4.0 && t1 == 20.8); /* from 2 s before the failure */
    /* a failure at 1 s: the window does not start before 0 */
    s.failure_time_s = s.events[0].t_s = 1.0;
    cs_report_markers(&s, 20.8, mk, CS_PLOT_MAX_MARKERS, &t0, &t1);
    assert_true(t0 == 0.0);
    /* a 2-DOF summary (no events): from the keys, the clock starting at deployment */
    cs_summary_init(&s);
    s.deployed = s.landed = 1;
    s.deploy_time_s = 0;
    s.line_stretch_time_s = 0.42;
    s.full_inflation_time_s = 2.25;
    s.time_to_ground_s = 2.9;
    n = cs_report_markers(&s, 3.0, mk, CS_PLOT_MAX_MARKERS, &t0, &t1);
    assert_int_equal(n, 4);
    assert_string_equal(mk[0].label, "door open 0.00 s");
    assert_string_equal(mk[3].label, "touchdown 2.90 s");
    assert_true(t0 == 0.0);
    /* at most max markers */
    assert_int_equal(cs_report_markers(&s, 3.0, mk, 2, &t0, &t1), 2);
    /* planar views: 1:1 up to 4:1 */
    assert_true(cs_plot_keep_equal(200, 60));
    assert_false(cs_plot_keep_equal(200, 15));
    assert_false(cs_plot_keep_equal(2, 200));
}

static void test_nearest_command(void **st)
{
    (void)st;
    const char *cmds[] = {"design", "run", "compare", "scenarios", "render", "params"};
    assert_int_equal(cs_levenshtein("desgin", "design"), 2);
    assert_string_equal(cs_nearest_word("desgin", cmds, 6), "design");
    assert_string_equal(cs_nearest_word("scenario", cmds, 6), "scenarios");
    assert_string_equal(cs_nearest_word("rn", cmds, 6), "run");
    assert_null(cs_nearest_word("fly", cmds, 6));
    assert_null(cs_nearest_word("simulate", cmds, 6));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_safe_default),
        cmocka_unit_test(test_never_inflated),
        cmocka_unit_test(test_not_deployed),
        cmocka_unit_test(test_scenario_judge),
        cmocka_unit_test(test_absolute_times_and_logged_peaks),
        cmocka_unit_test(test_plot_markers),
        cmocka_unit_test(test_nearest_command),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
