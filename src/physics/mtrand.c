/* MT19937 as GSL's gsl_rng_mt19937: see mtrand.h. */
#include "mtrand.h"

void cs_mt_seed(cs_mt19937 *r, unsigned long s)
{
    if (s == 0) s = 4357; /* GSL's default seed */
    r->mt[0] = (uint32_t)(s & 0xffffffffUL);
    int i;
    for (i = 1; i < CS_MT_N; i++)
        r->mt[i] = (uint32_t)(1812433253UL * (r->mt[i - 1] ^ (r->mt[i - 1] >> 30)) + (unsigned)i);
    r->mti = i;
}

void cs_mt_refill(cs_mt19937 *r)
{
    uint32_t *mt = r->mt;
#define CS_MT_MAGIC(y) (((y) & 0x1) ? 0x9908b0dfU : 0)
    int kk;
    for (kk = 0; kk < CS_MT_N - CS_MT_M; kk++) {
        uint32_t y = (mt[kk] & 0x80000000U) | (mt[kk + 1] & 0x7fffffffU);
        mt[kk] = mt[kk + CS_MT_M] ^ (y >> 1) ^ CS_MT_MAGIC(y);
    }
    for (; kk < CS_MT_N - 1; kk++) {
        uint32_t y = (mt[kk] & 0x80000000U) | (mt[kk + 1] & 0x7fffffffU);
        mt[kk] = mt[kk + (CS_MT_M - CS_MT_N)] ^ (y >> 1) ^ CS_MT_MAGIC(y);
    }
    uint32_t y = (mt[CS_MT_N - 1] & 0x80000000U) | (mt[0] & 0x7fffffffU);
    mt[CS_MT_N - 1] = mt[CS_MT_M - 1] ^ (y >> 1) ^ CS_MT_MAGIC(y);
#undef CS_MT_MAGIC
    r->mti = 0;
}
