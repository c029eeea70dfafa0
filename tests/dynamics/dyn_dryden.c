/* Dryden generator (MIL-F-8785C low altitude): standard deviation and correlation length of
 * u (e-folding lag L_u) and w (lag L_w where R/sigma^2 = (1 - 1/2) e^-1) within 10 % of the
 * formulas over a long sample. */
#include "dyn_util.h"
#include "turbulence.h"


#define N 2000000

/* lag [m] where the normalised autocorrelation of x first drops to target */
static double crossing(const double *x, size_t n, double var, double target, double ds,
                       double Lguess)
{
    int kmax = (int)(2.5 * Lguess / ds), stride = kmax / 200 > 0 ? kmax / 200 : 1;
    double prev = 1;
    for (int k = stride; k <= kmax; k += stride) {
        double s = 0;
        for (size_t i = 0; i + k < n; i += 2) s += x[i] * x[i + k];
        double r = s / ((n - k) / 2.0) / var;
        if (r <= target) {
            double f = (prev - target) / (prev - r);
            return (k - stride + f * stride) * ds;
        }
        prev = r;
    }
    return NAN;
}

static void check(int intensity, double h, double V, double dt)
{
    cs_turbulence t;
    assert_int_equal(cs_turb_init(&t, intensity, 12345, 1, 0), 0);
    double *u = malloc(N * sizeof *u), *w = malloc(N * sizeof *w);
    assert_non_null(u);
    assert_non_null(w);
    double g[3], su = 0, sw = 0, mu = 0, mw = 0;
    for (size_t i = 0; i < N; i++) {
        cs_turb_step(&t, dt, h, V, g);
        double c[3];
        cs_turb_components(&t, h, c);
        u[i] = c[0];
        w[i] = c[2];
        mu += u[i];
        mw += w[i];
    }
    mu /= N, mw /= N;
    for (size_t i = 0; i < N; i++) {
        u[i] -= mu, w[i] -= mw;
        su += u[i] * u[i], sw += w[i] * w[i];
    }
    su /= N, sw /= N;
    cs_dryden_scales sc;
    cs_dryden_scales_at(intensity, h, &sc);
    double ds = V * dt;
    double Lu = crossing(u, N, su, exp(-1), ds, sc.Lu_m);
    double Lw = crossing(w, N, sw, 0.5 * exp(-1), ds, sc.Lw_m);
    printf("h %.0f m: sigma_u %.3f (%.3f) sigma_w %.3f (%.3f) m/s, L_u %.1f (%.1f) L_w %.1f (%.1f) m\n",
           h, sqrt(su), sc.su_mps, sqrt(sw), sc.sw_mps, Lu, sc.Lu_m, Lw, sc.Lw_m);
    assert_true(rel(sqrt(su), sc.su_mps) < 0.10);
    assert_true(rel(sqrt(sw), sc.sw_mps) < 0.10);
    assert_true(rel(Lu, sc.Lu_m) < 0.10);
    assert_true(rel(Lw, sc.Lw_m) < 0.10);
    free(u);
    free(w);
    cs_turb_free(&t);
}

static void test_dryden(void **st)
{
    (void)st;
    check(CS_TURB_MODERATE, 30, 10, 0.02);
    check(CS_TURB_SEVERE, 100, 15, 0.05);
}

static void test_scales(void **st)
{
    (void)st;
    cs_dryden_scales s;
    cs_dryden_scales_at(CS_TURB_LIGHT, 6.096, &s); /* 20 ft */
    assert_true(fabs(s.sw_mps - 0.1 * 15 * 0.514444) < 1e-9);
    assert_true(fabs(s.Lw_m - 6.096) < 1e-9);
    double b = 0.177 + 0.000823 * 20;
    assert_true(fabs(s.su_mps - s.sw_mps / pow(b, 0.4)) < 1e-9);
    assert_true(fabs(s.Lu_m - 20 / pow(b, 1.2) * 0.3048) < 1e-9);
    cs_dryden_scales_at(CS_TURB_NONE, 30, &s);
    assert_true(s.su_mps == 0 && s.sw_mps == 0);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_scales), cmocka_unit_test(test_dryden)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
