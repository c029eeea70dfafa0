/* src/physics/mtrand.h against GSL: for several seeds (0, 1, the sensors' stream of seed 1,
 * large ones) 2 million words of cs_mt_u32 equal gsl_rng_get of gsl_rng_mt19937 (several
 * refills), and interleaved cs_mt_uniform / cs_mt_gaussian (sigmas 1, 0.004, 30) equal
 * gsl_rng_uniform / gsl_ran_gaussian bit for bit (the sensor models' draws). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "mtrand.h"

static const unsigned long k_seeds[] = {0, 1, 1000010UL, 4357, 526943087UL, 4294967295UL,
                                        123456789012UL};

static void test_words(void **st)
{
    (void)st;
    for (size_t s = 0; s < sizeof k_seeds / sizeof k_seeds[0]; s++) {
        gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(g, k_seeds[s]);
        static cs_mt19937 r;
        cs_mt_seed(&r, k_seeds[s]);
        for (int i = 0; i < 2000000; i++) {
            uint32_t a = cs_mt_u32(&r);
            unsigned long b = gsl_rng_get(g);
            if (a != b) fail_msg("seed %lu word %d: %u != %lu", k_seeds[s], i, a, b);
        }
        gsl_rng_free(g);
    }
}

static void test_gaussian(void **st)
{
    (void)st;
    const double sig[3] = {1, 0.004, 30};
    for (size_t s = 0; s < sizeof k_seeds / sizeof k_seeds[0]; s++) {
        gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(g, k_seeds[s]);
        static cs_mt19937 r;
        cs_mt_seed(&r, k_seeds[s]);
        for (int i = 0; i < 300000; i++) {
            double a, b;
            if (i % 7 == 3) {
                a = cs_mt_uniform(&r);
                b = gsl_rng_uniform(g);
            } else {
                a = cs_mt_gaussian(&r, sig[i % 3]);
                b = gsl_ran_gaussian(g, sig[i % 3]);
            }
            if (memcmp(&a, &b, sizeof a)) fail_msg("seed %lu draw %d: %.17g != %.17g", k_seeds[s], i, a, b);
        }
        gsl_rng_free(g);
    }
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_words), cmocka_unit_test(test_gaussian)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
