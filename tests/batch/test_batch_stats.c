/* cs_batch units: Wilson interval (Newcombe 1998), ellipse axes of a constructed
 * covariance, Spearman by hand, percentiles, the seed generator, dispersion specs (bad
 * specs are input errors; truncation to the allowed range; per-key streams). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "batch.h"

#define Z95 1.959963984540054

/* Newcombe, "Two-sided confidence intervals for the single proportion: comparison of seven
 * methods", Stat. Med. 17 (1998) 857-872, Table II, method 3 (Wilson score, no continuity
 * correction), given to 4 decimals. */
static void test_wilson_newcombe(void **st)
{
    (void)st;
    static const struct {
        long k, n;
        double lo, hi;
    } t[] = {{81, 263, 0.2553, 0.3662}, {15, 148, 0.0624, 0.1605}, {0, 20, 0.0, 0.1611},
             {1, 29, 0.0061, 0.1718}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        double lo, hi;
        cs_wilson(t[i].k, t[i].n, Z95, &lo, &hi);
        assert_true(fabs(lo - t[i].lo) < 6e-5);
        assert_true(fabs(hi - t[i].hi) < 6e-5);
    }
    /* all successes: upper bound 1, lower bound n/(n+z^2) */
    double lo, hi;
    cs_wilson(50, 50, Z95, &lo, &hi);
    assert_true(fabs(hi - 1) < 1e-12);
    assert_true(fabs(lo - 50 / (50 + Z95 * Z95)) < 1e-12);
}

/* covariance R(theta) diag(a^2, b^2) R(theta)^T: the k-sigma ellipse has semi-axes k a, k b
 * and its major axis at theta */
static void test_ellipse_constructed(void **st)
{
    (void)st;
    const double th[] = {30, -60, 0, 89, 135};
    for (size_t i = 0; i < sizeof th / sizeof th[0]; i++) {
        double a = 5, b = 2, t = th[i] * M_PI / 180, c = cos(t), s = sin(t);
        double sxx = a * a * c * c + b * b * s * s, syy = a * a * s * s + b * b * c * c;
        double sxy = (a * a - b * b) * c * s;
        for (int k = 1; k <= 3; k++) {
            double A, B, ang;
            assert_int_equal(cs_cov_ellipse(sxx, sxy, syy, k, &A, &B, &ang), 0);
            assert_true(fabs(A - k * a) < 1e-9);
            assert_true(fabs(B - k * b) < 1e-9);
            double want = th[i] > 90 ? th[i] - 180 : th[i];
            assert_true(fabs(ang - want) < 1e-7);
        }
    }
}

static void test_spearman_by_hand(void **st)
{
    (void)st;
    /* no ties: d = -1, 1, -1, 1, 0; rho = 1 - 6*4/(5*24) = 0.8 */
    double x[] = {1, 2, 3, 4, 5}, y[] = {2, 1, 4, 3, 5};
    assert_true(fabs(cs_spearman(x, y, 5) - 0.8) < 1e-12);
    /* ties: ranks of x 1, 2.5, 2.5, 4; Pearson of ranks 4.5/sqrt(4.5*5) */
    double x2[] = {10, 20, 20, 30}, y2[] = {1, 2, 3, 4};
    assert_true(fabs(cs_spearman(x2, y2, 4) - 4.5 / sqrt(22.5)) < 1e-12);
    /* monotonic but non-linear: exactly 1 and -1 */
    double x3[] = {1, 2, 3, 4, 5, 6}, y3[] = {1, 8, 27, 64, 125, 216}, y4[] = {6, 5, 4, 3, 2, 1};
    assert_true(fabs(cs_spearman(x3, y3, 6) - 1) < 1e-12);
    assert_true(fabs(cs_spearman(x3, y4, 6) + 1) < 1e-12);
    /* NaN pairs are left out; a constant input has no correlation */
    double x5[] = {1, 2, NAN, 4, 5}, y5[] = {2, 1, 9, 3, 5}, c[] = {1, 1, 1, 1, 1};
    double want = 1 - 6.0 * (1 + 1 + 0 + 0) / (4 * 15); /* ranks x 1,2,3,4 y 2,1,3,4 */
    assert_true(fabs(cs_spearman(x5, y5, 5) - want) < 1e-12);
    assert_true(isnan(cs_spearman(c, y, 5)));
}

static void test_percentile(void **st)
{
    (void)st;
    double x[] = {1, 2, 3, 4, 5};
    assert_true(fabs(cs_percentile_sorted(x, 5, 50) - 3) < 1e-12);
    assert_true(fabs(cs_percentile_sorted(x, 5, 95) - 4.8) < 1e-12); /* 1 + 0.95*4 = 4.8 */
    assert_true(fabs(cs_percentile_sorted(x, 5, 100) - 5) < 1e-12);
}

static void test_seed(void **st)
{
    (void)st;
    /* SplitMix64 (Steele, Lea, Flood 2014) seeded 0: first output 0xe220a8397b1dcdaf */
    assert_true(cs_splitmix64(0) == 0xe220a8397b1dcdafull);
    assert_true(cs_batch_sample_seed(1, 0) != cs_batch_sample_seed(1, 1));
    assert_true(cs_batch_sample_seed(1, 5) != cs_batch_sample_seed(2, 5));
    assert_true(cs_batch_sim_seed(UINT64_MAX) == 2147483647);
}

static void test_bad_specs(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    static const char *bad[][2] = {
        {"wind.speed_mps", "normal -1"},       {"wind.speed_mps", "normal 0"},
        {"wind.speed_mps", "uniform 0 100"},   {"wind.speed_mps", "uniform 5 1"},
        {"wind.speed_mps", "gauss 1"},         {"wind.speed_mps", ""},
        {"wind.speed_mps", "normal 200 1"},    {"wind.turbulence", "normal 1"},
        {"wind.turbulence", "choice none gale"}, {"nope.key", "normal 1"},
        {"parachute.alpha_deg", "normal 1"},   {"sim.seed", "uniform 1 5"},
        {"wind", "normal 1"},                  {"parachute.line_count", "uniform 3.5 8"},
        {"wind.speed_mps", "normal 1 2 3"}};
    char err[1024];
    cs_disp d;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = 0;
        assert_int_equal(cs_disp_parse(&d, bad[i][0], bad[i][1], &m, "here:7", err, sizeof err), 2);
        assert_non_null(strstr(err, "here:7"));
        assert_non_null(strstr(err, bad[i][0]));
        assert_non_null(strstr(err, "allowed"));
    }
    assert_int_equal(cs_disp_parse(&d, "wind.speed_mps", "uniform 0 100", &m, "x", err, sizeof err), 2);
    assert_non_null(strstr(err, "0 .. 60 m/s")); /* the key's allowed range */
    static const char *good[][2] = {{"wind.speed_mps", "normal 1"},
                                    {"wind.speed_mps", "normal 3 1.5"},
                                    {"wind.speed_mps", "uniform 0 8"},
                                    {"wind.turbulence", "choice none light moderate"},
                                    {"parachute.line_count", "choice 12 16 24"},
                                    {"parachute.line_count", "uniform 12 24"}};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++)
        assert_int_equal(cs_disp_parse(&d, good[i][0], good[i][1], &m, "x", err, sizeof err), 0);
    cs_disp_set s;
    memset(&s, 0, sizeof s);
    assert_int_equal(cs_disp_add_arg(&s, "wind.speed_mps", &m, err, sizeof err), 2);
    assert_int_equal(cs_disp_add_arg(&s, "wind.speed_mps=uniform 0 8", &m, err, sizeof err), 0);
    assert_int_equal(cs_disp_add_arg(&s, "wind.speed_mps=uniform 1 2", &m, err, sizeof err), 0);
    assert_int_equal(s.n, 1); /* the same key replaced */
}

/* normal 2 about a model value of 0 with the range 0 .. 60: the draws are the half-normal,
 * mean sigma*sqrt(2/pi) = 1.5958 (standard error 0.6028*2/sqrt(4000) = 0.019; 5 of them) */
static void test_truncation_and_streams(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.wind_speed_mps = 0;
    cs_disp_set s;
    memset(&s, 0, sizeof s);
    char err[1024];
    assert_int_equal(cs_disp_add_arg(&s, "wind.speed_mps=normal 2", &m, err, sizeof err), 0);
    assert_int_equal(cs_disp_add_arg(&s, "parachute.line_count=uniform 12 14", &m, err, sizeof err), 0);
    static cs_model out;
    double v[CS_BATCH_MAX_DISP], sum = 0, lmin = 99, lmax = 0, lsum = 0;
    const int N = 4000;
    for (int i = 0; i < N; i++) {
        assert_int_equal(cs_disp_apply(&s, &m, cs_batch_sample_seed(7, (uint64_t)i), &out, v, err,
                                       sizeof err), 0);
        assert_true(v[0] >= 0 && v[0] <= 60);
        assert_true(out.wind_speed_mps == v[0]); /* applied exactly (round-trip text) */
        assert_int_equal(out.parachute_line_count, (int)v[1]);
        assert_int_equal(out.sim_seed, cs_batch_sim_seed(cs_batch_sample_seed(7, (uint64_t)i)));
        sum += v[0];
        lmin = fmin(lmin, v[1]), lmax = fmax(lmax, v[1]), lsum += v[1];
    }
    assert_true(fabs(sum / N - 2 * sqrt(2 / M_PI)) < 0.1);
    assert_true(lmin == 12 && lmax == 14);
    assert_true(fabs(lsum / N - 13) < 0.1);
    /* a key's draw does not depend on the other keys dispersed with it */
    cs_disp_set s1;
    memset(&s1, 0, sizeof s1);
    assert_int_equal(cs_disp_add_arg(&s1, "parachute.line_count=uniform 12 14", &m, err, sizeof err), 0);
    double v1[CS_BATCH_MAX_DISP];
    for (int i = 0; i < 50; i++) {
        uint64_t sd = cs_batch_sample_seed(7, (uint64_t)i);
        cs_disp_apply(&s, &m, sd, &out, v, err, sizeof err);
        cs_disp_apply(&s1, &m, sd, &out, v1, err, sizeof err);
        assert_true(v[1] == v1[0]);
    }
}

/* cs_disp_format's binary search gives the linear search's text (the shortest %.Pg, P in
 * 6 .. 17, that reads back) for random bit patterns of every magnitude, draws in 0 .. 60,
 * short decimals, integers, subnormals, zeros, inf and NaN: 400,000 values. */
static void linear_shortest(double v, char *buf, size_t n)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) return;
    }
}

static void test_format_shortest(void **st)
{
    (void)st;
    cs_disp d;
    memset(&d, 0, sizeof d); /* no parameter: a number */
    uint64_t x = 88172645463325252ull;
    int checked = 0;
    for (int i = 0; i < 400000; i++) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        double v;
        switch (i % 5) {
        case 0: memcpy(&v, &x, sizeof v); break;                 /* any bit pattern */
        case 1: v = 60.0 * (double)(x >> 11) / 9007199254740992.0; break; /* a uniform draw */
        case 2: v = (double)(int64_t)(x % 2000001) / 1000.0 - 1000; break; /* short decimals */
        case 3: v = (double)(int64_t)(x >> 20) - (double)(1ll << 43); break; /* integers */
        default: v = ldexp((double)(x >> 12), -1074 + (int)(x % 2100)); break; /* down to subnormal */
        }
        if (i < 6) v = (double[]){0.0, -0.0, 1.0 / 0.0, -1.0 / 0.0, 0.0 / 0.0, 5e-324}[i];
        char a[64], b[64];
        cs_disp_format(&d, v, a, sizeof a);
        linear_shortest(v, b, sizeof b);
        if (strcmp(a, b)) fail_msg("%.17g: '%s', linear search '%s'", v, a, b);
        checked++;
    }
    assert_int_equal(checked, 400000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wilson_newcombe),   cmocka_unit_test(test_ellipse_constructed),
        cmocka_unit_test(test_spearman_by_hand),  cmocka_unit_test(test_percentile),
        cmocka_unit_test(test_seed),              cmocka_unit_test(test_bad_specs),
        cmocka_unit_test(test_truncation_and_streams), cmocka_unit_test(test_format_shortest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
