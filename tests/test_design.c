/* Phase I: the paper's printed figures within 1 %; shell inertia against the hemisphere;
 * the appendix's inertia as coded; the minimum deployment altitude is a root. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <cmocka.h>

#include "design.h"
#include "twodof.h"

static cs_model g_m;
static cs_design g_d;

static int setup(void **st)
{
    (void)st;
    char err[512];
    if (cs_model_load(&g_m, "models/slybird.ini", err, sizeof err)) return -1;
    return cs_design_compute(&g_m, &g_d);
}

#define NEAR_PCT(got, want, pct)                                                               \
    do {                                                                                       \
        if (fabs((got) / (want)-1) > (pct) / 100.0)                                            \
            fail_msg("%s = %g, paper %g (tolerance %g %%)", #got, (double)(got),              \
                     (double)(want), (double)(pct));                                           \
    } while (0)

static void test_paper_figures(void **st)
{
    (void)st;
    NEAR_PCT(g_d.cds0_m2, 4.504, 1);
    NEAR_PCT(g_d.cds0_ft2, 48.48, 1);
    NEAR_PCT(g_d.d0_m, 2.68, 1);
    NEAR_PCT(g_d.d0_ft, 8.8, 1);
    NEAR_PCT(g_d.line_length_ft, 7.2, 1);
    NEAR_PCT(g_d.fill_time_s, 1.8, 1);
    NEAR_PCT(g_d.q_Pa, 88.2, 1);
    NEAR_PCT(g_d.q_psf, 1.8522, 1);
    NEAR_PCT(g_d.opening_force_lbf, 9.87, 1);
    NEAR_PCT(g_d.paper_opening_force_N, 43.9, 1);
    NEAR_PCT(g_d.paper_line_strength_N, 16.45, 1);
    NEAR_PCT(g_d.line_strength_lbf, 3.7015, 1);
    NEAR_PCT(g_d.paper_impact_force_N, 180, 1);
}

static void test_corrected_are_larger(void **st)
{
    (void)st;
    /* gravity raises the opening force; snatch governs; mg adds to impact */
    assert_true(g_d.opening_force_N > 1.3 * g_d.twodof_nograv_force_N);
    assert_true(g_d.snatch_force_N > g_d.opening_force_N);
    assert_true(fabs(g_d.impact_force_N - (180 + 4.5 * 9.81)) < 0.5);
    assert_true(fabs(g_d.impact_energy_J - 0.5 * 4.5 * 16) < 0.2);
    /* the no-gravity integration is Pflanz's closed form */
    NEAR_PCT(g_d.twodof_nograv_force_N, g_d.pflanz_force_N, 0.5);
    assert_true(g_d.n_warnings >= 5);
}

static void test_hemisphere_shell(void **st)
{
    (void)st;
    double zc, Ia, It;
    cs_shell_inertia(2.0, 1.5, 1.0, &zc, &Ia, &It);
    NEAR_PCT(zc, 0.75, 0.01);              /* R/2 */
    NEAR_PCT(Ia, 2.0 / 3 * 2 * 2.25, 0.01);  /* 2/3 m R^2 */
    NEAR_PCT(It, 5.0 / 12 * 2 * 2.25, 0.01); /* 5/12 m R^2 about the centroid */
    /* flatter shells: centroid lower, axial inertia smaller */
    double zc8, Ia8, It8;
    cs_shell_inertia(2.0, 1.5, 0.8, &zc8, &Ia8, &It8);
    assert_true(zc8 < zc && Ia8 < Ia);
}

static void test_appendix_as_coded(void **st)
{
    (void)st;
    /* hand evaluation of the appendix Matlab code */
    NEAR_PCT(g_d.appendix.Ixx_kgm2, 0.79034, 0.05);
    NEAR_PCT(g_d.appendix.Izz_kgm2, 0.56012, 0.05);
}

static void test_table71_parallel_axis(void **st)
{
    (void)st;
    /* about the CG the transverse inertia is dominated by payload and canopy arms */
    const cs_inertia *t = &g_d.table_7_1;
    assert_true(t->cg_z_m < 0 && t->cg_z_m > -g_m.parachute_line_length_m - 0.2);
    double M = cs_model_total_mass(&g_m);
    NEAR_PCT(t->Ixx_kgm2, t->Ixx_O_kgm2 - M * t->cg_z_m * t->cg_z_m, 1e-6);
    assert_true(t->Ixx_kgm2 > 1.0 && t->Ixx_kgm2 < 5.0);
}

static void test_min_deploy_root(void **st)
{
    (void)st;
    assert_true(isfinite(g_d.min_deploy_altitude_m));
    cs_model m = g_m;
    m.scenario_altitude_m = g_d.min_deploy_altitude_m;
    cs_2dof_input in;
    cs_2dof_input_default(&m, &in);
    in.keep_samples = 0;
    in.stop_at_ground = 0;
    cs_2dof_result r;
    assert_int_equal(cs_2dof_run(&m, &in, &r), 0);
    assert_true(fabs(r.full_inflation_altitude_m) < 0.01);
    /* the full-inflation altitude at the model's 15 m deployment */
    assert_true(fabs(g_d.full_inflation_altitude_m -
                     (15 - (g_d.min_deploy_altitude_m - 0))) < 0.3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_figures),   cmocka_unit_test(test_corrected_are_larger),
        cmocka_unit_test(test_hemisphere_shell), cmocka_unit_test(test_appendix_as_coded),
        cmocka_unit_test(test_table71_parallel_axis), cmocka_unit_test(test_min_deploy_root),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
