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
 * under canopy from a door opening at 1.5 s at 150 m in calm air, steps of 10 sim.step_s
 * while the line tensions are steady (cs_mb_steady) against 1 ms steps throughout (the same
 * adaptive effort, quiet_step_ticks = 1), at 4 and 8 segments: steady descent within 0.5 %,
 * snatch peak within 2 %, landing point within 0.5 m, time to ground within 0.5 %; and the
 * long steps are taken (fewer than 40 % of the 1 ms run's steps). A long step whose
 * dynamics step is not the 10 ms the clock advances fails the time to ground. */
static void count_step(void *ctx, const cs_sim *s)
{
    (void)s;
    ++*(long *)ctx;
}

static void long_run(int segs, int ticks, cs_summary *sum, double land[2], long *steps)
{
    cs_model m;
    mb_model(&m, 150, segs);
    m.scenario_failure_time_s = 1;
    m.scenario_deploy_time_s = 1.5;
    m.multibody_quiet_step_ticks = ticks;
    char err[512];
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.dynamics = "multibody";
    *steps = 0;
    o.on_step = count_step;
    o.step_ctx = steps;
    cs_sim *s = cs_sim_create(&m, &o, err, sizeof err);
    if (!s) fail_msg("%s", err);
    assert_int_equal(cs_sim_run(s), 0);
    cs_summary_init(sum);
    cs_sim_fill_summary(s, sum);
    const cs_sim_results *r = cs_sim_get_results(s);
    land[0] = r->td_pos[0];
    land[1] = r->td_pos[1];
    cs_sim_destroy(s);
}

static void test_descent_step(void **st)
{
    (void)st;
    for (int segs = 4; segs <= 8; segs += 4) {
        cs_summary a, b;
        double la[2], lb[2];
        long na, nb;
        long_run(segs, 1, &a, la, &na);
        long_run(segs, 10, &b, lb, &nb);
        double dd = b.steady_descent_mps / a.steady_descent_mps - 1;
        double dp = b.snatch_force_N / a.snatch_force_N - 1;
        double dt = b.time_to_ground_s / a.time_to_ground_s - 1;
        double dl = hypot(lb[0] - la[0], lb[1] - la[1]);
        printf("16 x %d, 10 ms steady steps / 1 ms: steady descent %.6f / %.6f m/s (%+.4f %%, "
               "tolerance 0.5 %%), snatch %.2f / %.2f N (%+.3f %%, 2 %%), time to ground %.4f / "
               "%.4f s (%+.4f %%, 0.5 %%), landing point %.4f m apart (0.5 m), steps %ld / %ld\n",
               segs, b.steady_descent_mps, a.steady_descent_mps, 100 * dd,
               b.snatch_force_N, a.snatch_force_N, 100 * dp, b.time_to_ground_s,
               a.time_to_ground_s, 100 * dt, dl, nb, na);
        if (fabs(dd) > 0.005) fail_msg("steady descent changed by %g %%", 100 * dd);
        if (fabs(dp) > 0.02) fail_msg("snatch peak changed by %g %%", 100 * dp);
        if (fabs(dt) > 0.005) fail_msg("time to ground changed by %g %%", 100 * dt);
        if (dl > 0.5) fail_msg("landing point moved %g m", dl);
        if (nb > 0.4 * na) fail_msg("no long steps: %ld steps against %ld", nb, na);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_effort_answers),
                                       cmocka_unit_test(test_force_log),
                                       cmocka_unit_test(test_descent_step)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
