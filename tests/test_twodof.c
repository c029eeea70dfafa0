/* 2-DOF opening-shock model against analytic solutions:
 *  - terminal velocity sqrt(2mg/(rho CdS0)) within 0.01 %;
 *  - constant drag area in vertical flight: closed-form coth history within 0.05 %;
 *  - Pflanz's closed form without gravity for j = 1 and j = 2 within 0.5 %
 *    (peak force and the speed ratio at the peak);
 *  - halving the step changes the peak force by < 0.1 %. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <cmocka.h>

#include "atmosphere.h"
#include "inflation.h"
#include "twodof.h"

static void base(cs_model *m)
{
    char err[512];
    assert_int_equal(cs_model_load(m, "models/slybird.ini", err, sizeof err), 0);
    m->env_atmosphere = CS_ATM_CONSTANT;
    m->sim_payload_drag = 0;
}

static void test_terminal_velocity(void **st)
{
    (void)st;
    cs_model m;
    base(&m);
    cs_2dof_input in;
    cs_2dof_input_default(&m, &in);
    in.altitude_m = 2000;
    in.t_max_s = 40;
    in.stop_at_ground = 0;
    in.keep_samples = 0;
    cs_2dof_result r;
    assert_int_equal(cs_2dof_run(&m, &in, &r), 0);
    double vt = sqrt(2 * cs_model_total_mass(&m) * m.env_gravity_mps2 /
                     (m.env_density_kgpm3 * cs_model_cds0(&m)));
    assert_true(fabs(r.steady_descent_mps / vt - 1) < 1e-4);
    cs_2dof_free(&r);
}

static void test_constant_area_closed_form(void **st)
{
    (void)st;
    cs_model m;
    base(&m);
    cs_2dof_input in;
    cs_2dof_input_default(&m, &in);
    in.flight_path_deg = -90; /* vertical: the closed form applies after full inflation */
    in.speed_mps = 20;
    in.altitude_m = 3000;
    in.payout_s = 0;
    in.t_max_s = 10;
    in.stop_at_ground = 0;
    cs_2dof_result r;
    assert_int_equal(cs_2dof_run(&m, &in, &r), 0);
    double g = m.env_gravity_mps2, k = m.env_density_kgpm3 * cs_model_cds0(&m) /
                                          (2 * cs_model_total_mass(&m));
    double vt = sqrt(g / k);
    /* start of the constant-area phase */
    size_t i0 = 0;
    while (i0 < r.n_samples && r.samples[i0].t_s < r.tf_s) i0++;
    assert_true(i0 < r.n_samples);
    double t0 = r.samples[i0].t_s, v0 = -r.samples[i0].vz_mps;
    int checked = 0;
    for (size_t i = i0; i < r.n_samples; i += 10) {
        double t = r.samples[i].t_s - t0, v;
        if (v0 > vt) /* v = vt coth(g t / vt + acoth(v0/vt)) */
            v = vt / tanh(g * t / vt + atanh(vt / v0));
        else
            v = vt * tanh(g * t / vt + atanh(v0 / vt));
        double got = -r.samples[i].vz_mps;
        if (fabs(got / v - 1) > 5e-4) fail_msg("t=%g: %g vs closed form %g", t, got, v);
        checked++;
    }
    assert_true(checked > 50);
    cs_2dof_free(&r);
}

static void pflanz_case(double j)
{
    cs_model m;
    base(&m);
    m.parachute_inflation_exponent = j;
    m.env_gravity_mps2 = 0;
    cs_2dof_input in;
    cs_2dof_input_default(&m, &in);
    in.gravity = 0;
    in.payout_s = 0;
    in.speed_mps = 12;
    in.t_max_s = 4;
    in.stop_at_ground = 0;
    in.keep_samples = 0;
    in.step_s = 1e-4;
    cs_2dof_result r;
    assert_int_equal(cs_2dof_run(&m, &in, &r), 0);
    double A = r.mass_ratio, x1 = cs_pflanz_x1(A, j);
    assert_true(A < (j + 2) / (j * (j + 1)));
    double q1 = 0.5 * m.env_density_kgpm3 * 144;
    double f_closed = x1 * q1 * cs_model_cds0(&m);
    if (fabs(r.peak_force_N / f_closed - 1) > 5e-3)
        fail_msg("j=%g: peak %g N vs Pflanz %g N", j, r.peak_force_N, f_closed);
    double vr = r.speed_at_peak_mps / 12, vr_closed = (j + 2) / (2 * (j + 1));
    if (fabs(vr / vr_closed - 1) > 5e-3) fail_msg("j=%g: v/v1 %g vs %g", j, vr, vr_closed);
    cs_2dof_free(&r);
}

static void test_pflanz_j1(void **st)
{
    (void)st;
    pflanz_case(1);
}

static void test_pflanz_j2(void **st)
{
    (void)st;
    pflanz_case(2);
}

static void test_step_halving(void **st)
{
    (void)st;
    cs_model m;
    char err[512];
    assert_int_equal(cs_model_load(&m, "models/slybird.ini", err, sizeof err), 0);
    double f[2];
    for (int k = 0; k < 2; k++) {
        cs_2dof_input in;
        cs_2dof_input_default(&m, &in);
        in.step_s = k ? 0.0005 : 0.001;
        in.keep_samples = 0;
        cs_2dof_result r;
        assert_int_equal(cs_2dof_run(&m, &in, &r), 0);
        f[k] = r.peak_force_N;
        assert_true(r.landed);
        cs_2dof_free(&r);
    }
    if (fabs(f[1] / f[0] - 1) > 1e-3) fail_msg("peak %g vs %g", f[0], f[1]);
}

static void test_ludtke_starts_at_tau(void **st)
{
    (void)st;
    cs_model m;
    base(&m);
    m.parachute_inflation_law = CS_INFL_LUDTKE;
    m.parachute_ludtke_tau = 0.1;
    assert_true(fabs(cs_inflation_fraction(&m, 1e-9, 1.0) - 0.1) < 1e-6);
    assert_true(fabs(cs_inflation_fraction(&m, 0.5, 1.0) - (0.9 * 0.25 + 0.1)) < 1e-12);
    assert_true(cs_inflation_fraction(&m, 2, 1.0) == 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_terminal_velocity), cmocka_unit_test(test_constant_area_closed_form),
        cmocka_unit_test(test_pflanz_j1),         cmocka_unit_test(test_pflanz_j2),
        cmocka_unit_test(test_step_halving),      cmocka_unit_test(test_ludtke_starts_at_tau),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
