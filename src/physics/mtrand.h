/* Mersenne Twister MT19937 and the polar Box-Muller gaussian, inline, the same numbers as
 * GSL's gsl_rng_mt19937 (gsl_rng_set, gsl_rng_get, gsl_rng_uniform, gsl_rng_uniform_pos) and
 * gsl_ran_gaussian for the same seed: the sensor models draw three gaussians a step, and
 * GSL's calls through its generator table were a tenth of a SIL mission's instructions.
 * tests/test_mtrand.c checks the sequences against GSL. */
#ifndef CS_MTRAND_H
#define CS_MTRAND_H
#include <math.h>
#include <stdint.h>

#define CS_MT_N 624
#define CS_MT_M 397

typedef struct {
    uint32_t mt[CS_MT_N];
    int mti;
} cs_mt19937;

/* gsl_rng_set(r, seed) of gsl_rng_mt19937 (seed 0 means 4357, as GSL). */
void cs_mt_seed(cs_mt19937 *r, unsigned long seed);
/* The next block of CS_MT_N words (called by cs_mt_u32). */
void cs_mt_refill(cs_mt19937 *r);

/* gsl_rng_get */
static inline uint32_t cs_mt_u32(cs_mt19937 *r)
{
    if (r->mti >= CS_MT_N) cs_mt_refill(r);
    uint32_t k = r->mt[r->mti++];
    k ^= k >> 11;
    k ^= (k << 7) & 0x9d2c5680U;
    k ^= (k << 15) & 0xefc60000U;
    k ^= k >> 18;
    return k;
}

/* gsl_rng_uniform: [0, 1) */
static inline double cs_mt_uniform(cs_mt19937 *r) { return cs_mt_u32(r) / 4294967296.0; }

/* gsl_rng_uniform_pos: (0, 1) */
static inline double cs_mt_uniform_pos(cs_mt19937 *r)
{
    double x;
    do x = cs_mt_uniform(r);
    while (x == 0);
    return x;
}

/* gsl_ran_gaussian(r, sigma): polar Box-Muller, one value per accepted pair */
static inline double cs_mt_gaussian(cs_mt19937 *r, double sigma)
{
    double x, y, r2;
    do {
        x = -1 + 2 * cs_mt_uniform_pos(r);
        y = -1 + 2 * cs_mt_uniform_pos(r);
        r2 = x * x + y * y;
    } while (r2 > 1.0 || r2 == 0);
    return sigma * y * sqrt(-2.0 * log(r2) / r2);
}
#endif
