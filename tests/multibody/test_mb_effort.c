/* Multibody solver effort and force logging on whole missions (calm air). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "mb_mission.h"

/* Solver effort from the measured tension change (multibody.quiet_*): under canopy from a
 * door opening at 1.5 s at 150 m in calm air (about 37 s of descent), the adaptive effort
 * (multibody.quiet_rate = 0.03, opt-in) gives the steady descent within 0.5 % and the snatch
 * peak within 2 % of full effort all the time (quiet_rate = 0, the default), at 4 and at 8
 * segments (8 from 60 m). */
static void under_canopy(int segs, double alt, double quiet_rate, cs_summary *sum)
{
    cs_model m;
    mb_model(&m, alt, segs);
    m.scenario_failure_time_s = 1;
    m.scenario_deploy_time_s = 1.5;
    m.multibody_quiet_rate = quiet_rate;
    cs_sim *s = mb_run(&m, 0);
    cs_summary_init(sum);
    cs_sim_fill_summary(s, sum);
    cs_sim_destroy(s);
}

static void test_effort_answers(void **st)
{
    (void)st;
    const int segs[2] = {4, 8};
    const double alt[2] = {150, 60};
    for (int i = 0; i < 2; i++) {
        cs_summary full, adapt;
        under_canopy(segs[i], alt[i], 0, &full);
        under_canopy(segs[i], alt[i], 0.03, &adapt);
        double dd = adapt.steady_descent_mps / full.steady_descent_mps - 1;
        double dp = adapt.peak_line_tension_N / full.peak_line_tension_N - 1;
        printf("16 x %d from %.0f m: steady descent %.4f / %.4f m/s (%+.3f %%, tolerance 0.5 %%), "
               "snatch peak %.1f / %.1f N (%+.2f %%, tolerance 2 %%) adaptive / full effort\n",
               segs[i], alt[i], adapt.steady_descent_mps, full.steady_descent_mps, 100 * dd,
               adapt.peak_line_tension_N, full.peak_line_tension_N, 100 * dp);
        if (fabs(dd) > 0.005) fail_msg("steady descent changed by %g %%", 100 * dd);
        if (fabs(dp) > 0.02) fail_msg("snatch peak changed by %g %%", 100 * dp);
    }
}

/* Forces by source are logged as their mean over the substeps: the added mass's momentum
 * force, applied in the first substep of a step, reads the same peak with 2 and 4 substeps
 * (within 5 %; issue 14: it read 0.003 N against 13.3 N with 2 substeps). */
static double peak_added(int substeps)
{
    cs_model m;
    mb_model(&m, 40, 4);
    m.multibody_substeps = substeps;
    cs_sim *s = mb_run(&m, 1);
    size_t n;
    const cs_sim_row *r = cs_sim_rows(s, &n);
    double best = 0;
    for (size_t i = 0; i < n; i++) {
        const double *f = r[i].d.F_added;
        double v = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        if (v > best) best = v;
    }
    cs_sim_destroy(s);
    return best;
}

static void test_force_log(void **st)
{
    (void)st;
    double a = peak_added(2), b = peak_added(4);
    printf("peak logged added-mass force: %.2f N (2 substeps), %.2f N (4 substeps), tolerance 5 %%\n", a, b);
    assert_true(b > 1);
    if (fabs(a / b - 1) > 0.05) fail_msg("F_added %g vs %g N", a, b);
}

/* Long steps in the steady descent (multibody.quiet_step_ticks, sim.c mb_descent_ticks):
 * under canopy from a door opening at 1.5 s in calm air, steps of up to 10 sim.step_s while
 * the line tensions are steady (cs_mb_steady_step) against 1 ms steps throughout (the same
 * adaptive effort, quiet_step_ticks = 1), at 4 and 8 segments from 150 m and at 16 from 40 m
 * (5 ms steps: the nodes' transverse mode limits them): steady descent and landing speed
 * within 0.5 %, snatch peak within 2 %, landing point within 0.5 m, time to ground within
 * 0.5 %, the logged riser tension's spread over the steady descent (from 2 s after full
 * inflation) within twice the 1 ms run's + 0.5 N; and the long steps are taken (fewer than
 * 60 % of the 1 ms run's steps; 20 % from 150 m, 49 % from 40 m). A long step whose dynamics
 * step is not the one the clock advances fails the time to ground (2 % off: -1.6 %); 10 ms
 * steps at 16 segments (the stability limit off) fail the tension spread (62 N against
 * 1.8 N). */
static void count_step(void *ctx, const cs_sim *s)
{
    (void)s;
    ++*(long *)ctx;
}

typedef struct {
    cs_summary sum;
    double land[2], T_spread;
    long steps;
} descent_run;

static void long_run(int segs, double alt, int ticks, descent_run *d)
{
    cs_model m;
    mb_model(&m, alt, segs);
    m.scenario_failure_time_s = 1;
    m.scenario_deploy_time_s = 1.5;
    m.multibody_quiet_step_ticks = ticks;
    char err[512];
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.dynamics = "multibody";
    o.keep_log = 1;
    d->steps = 0;
    o.on_step = count_step;
    o.step_ctx = &d->steps;
    cs_sim *s = cs_sim_create(&m, &o, err, sizeof err);
    if (!s) fail_msg("%s", err);
    assert_int_equal(cs_sim_run(s), 0);
    cs_summary_init(&d->sum);
    cs_sim_fill_summary(s, &d->sum);
    const cs_sim_results *r = cs_sim_get_results(s);
    d->land[0] = r->td_pos[0];
    d->land[1] = r->td_pos[1];
    size_t n;
    const cs_sim_row *row = cs_sim_rows(s, &n);
    double lo = 1e9, hi = -1e9, t0 = r->ev_t[CS_EV_FULL_INFLATION] + 2;
    for (size_t i = 0; i < n; i++)
        if (row[i].phase == CS_PH_DESCENT && row[i].t_s > t0) {
            if (row[i].d.line_tension_N < lo) lo = row[i].d.line_tension_N;
            if (row[i].d.line_tension_N > hi) hi = row[i].d.line_tension_N;
        }
    assert_true(hi >= lo);
    d->T_spread = hi - lo;
    cs_sim_destroy(s);
}

static void test_descent_step(void **st)
{
    (void)st;
    const int segs[3] = {4, 8, 16};
    const double alt[3] = {150, 150, 40};
    for (int i = 0; i < 3; i++) {
        descent_run a, b;
        long_run(segs[i], alt[i], 1, &a);
        long_run(segs[i], alt[i], 10, &b);
        double dd = b.sum.steady_descent_mps / a.sum.steady_descent_mps - 1;
        double dv = b.sum.landing_speed_mps / a.sum.landing_speed_mps - 1;
        double dp = b.sum.snatch_force_N / a.sum.snatch_force_N - 1;
        double dt = b.sum.time_to_ground_s / a.sum.time_to_ground_s - 1;
        double dl = hypot(b.land[0] - a.land[0], b.land[1] - a.land[1]);
        printf("16 x %d from %.0f m, long steps / 1 ms: steady descent %.6f / %.6f m/s (%+.4f %%, "
               "tolerance 0.5 %%), landing speed %+.4f %% (0.5 %%), snatch %.2f / %.2f N (%+.3f %%, "
               "2 %%), time to ground %.4f / %.4f s (%+.4f %%, 0.5 %%), landing point %.4f m apart "
               "(0.5 m), riser tension spread %.3f / %.3f N, steps %ld / %ld\n",
               segs[i], alt[i], b.sum.steady_descent_mps, a.sum.steady_descent_mps, 100 * dd,
               100 * dv, b.sum.snatch_force_N, a.sum.snatch_force_N, 100 * dp,
               b.sum.time_to_ground_s, a.sum.time_to_ground_s, 100 * dt, dl, b.T_spread,
               a.T_spread, b.steps, a.steps);
        if (fabs(dd) > 0.005) fail_msg("steady descent changed by %g %%", 100 * dd);
        if (fabs(dv) > 0.005) fail_msg("landing speed changed by %g %%", 100 * dv);
        if (fabs(dp) > 0.02) fail_msg("snatch peak changed by %g %%", 100 * dp);
        if (fabs(dt) > 0.005) fail_msg("time to ground changed by %g %%", 100 * dt);
        if (dl > 0.5) fail_msg("landing point moved %g m", dl);
        if (b.T_spread > 2 * a.T_spread + 0.5)
            fail_msg("riser tension spread %g N against %g N", b.T_spread, a.T_spread);
        if (b.steps > 0.6 * a.steps) fail_msg("no long steps: %ld steps against %ld", b.steps, a.steps);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_effort_answers),
                                       cmocka_unit_test(test_force_log),
                                       cmocka_unit_test(test_descent_step)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
