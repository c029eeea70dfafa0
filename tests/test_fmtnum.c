/* cs_fmt_fixed (src/output/fmtnum.c) against snprintf "%.Nf", byte for byte: random values
 * over 40 decades (both signs), exact rounding ties and their neighbours one ulp away, the
 * guard's edges (|v| 10^prec near 1e9), integers, negative zero, values that round to zero,
 * carries (0.99995 -> 1.0000), the largest and smallest doubles, NaN and the infinities, for
 * every precision 0..9 and one outside (12). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fmtnum.h"

static long g_checked;

static void check(double v, int prec)
{
    char a[CS_FMT_FIXED_MAX + 8], b[CS_FMT_FIXED_MAX + 8];
    memset(a, 'x', sizeof a);
    int na = cs_fmt_fixed(a, v, prec);
    int nb = snprintf(b, sizeof b, "%.*f", prec, v);
    if (na != nb || strcmp(a, b) != 0) {
        print_error("prec %d value %.17g: got \"%s\" (%d), printf \"%s\" (%d)\n", prec, v, a, na,
                    b, nb);
        fail();
    }
    g_checked++;
}

static uint64_t g_s = 0x9e3779b97f4a7c15ULL;
static uint64_t rnd(void) /* splitmix64 */
{
    uint64_t z = (g_s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
static double urand(void) { return (double)(rnd() >> 11) / 9007199254740992.0; }

static void test_random(void **st)
{
    (void)st;
    for (int prec = 0; prec <= 9; prec++)
        for (int i = 0; i < 30000; i++) {
            double v = pow(10, -20 + 40 * urand()) * (rnd() & 1 ? -1 : 1);
            check(v, prec);
            check(round(v * 1e4) / 1e4, prec); /* short decimals, as logged values often are */
        }
    /* the logged ranges: positions, speeds, quaternions, forces */
    for (int i = 0; i < 100000; i++) {
        double v = (urand() - 0.5) * 2e4;
        check(v, 4);
        check(v / 1e3, 5);
        check(v / 1e4, 6);
        check(v / 2e4, 7);
    }
}

static void test_ties(void **st)
{
    (void)st;
    for (int prec = 0; prec <= 9; prec++) {
        double sc = pow(10, prec);
        for (long k = -20000; k <= 20000; k++) {
            /* (k + 1/2) / 10^prec and the doubles around it; exact ties where representable */
            double t = (k + 0.5) / sc;
            check(t, prec);
            check(nextafter(t, INFINITY), prec);
            check(nextafter(t, -INFINITY), prec);
            check(k / sc, prec);
            check(nextafter(k / sc, INFINITY), prec);
            check(nextafter(k / sc, -INFINITY), prec);
        }
        for (int e = -12; e <= 3; e++) { /* binary fractions: exact ties in decimal */
            double t = ldexp(1.0, e) * 3;
            check(t, prec);
            check(-t, prec);
        }
        /* the guard's edge |v| 10^prec = 1e9 */
        double edge = 1e9 / sc;
        for (int d = -40; d <= 40; d++) {
            double v = edge + d * edge * 1e-12;
            check(v, prec);
            check(-v, prec);
            check(nextafter(edge, 0), prec);
        }
        check(0.99995, prec);
        check(9.99999999999, prec);
        check(-9.99999999999, prec);
        check(999999.99999, prec);
    }
}

static void test_special(void **st)
{
    (void)st;
    const double v[] = {0.0, -0.0, 1e-300, -1e-300, 5e-324, -5e-324, 1e-5, -1e-5, -4e-5,
                        -5e-5, -6e-5, 0.5, -0.5, 1.5, 2.5, 1e15, -1e15, 1e300, -1e300,
                        1.7976931348623157e308, -1.7976931348623157e308, NAN, -NAN, INFINITY,
                        -INFINITY, 4503599627370496.5, 9007199254740993.0};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        for (int prec = 0; prec <= 9; prec++) check(v[i], prec);
    check(1.23456789, 12); /* outside 0..9: snprintf */
    check(-0.0, 12);
    assert_true(g_checked > 0);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_random), cmocka_unit_test(test_ties),
                                   cmocka_unit_test(test_special)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
