/* Fixed-point formatting, the same bytes as printf: see fmtnum.h. */
#include "fmtnum.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const double k_pow10[10] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

/* Why the guard is exact: for r = |v| 10^prec < 1e9 < 2^30 the product is rounded to
 * within half an ulp, 2^-23 < 1.2e-7, of the exact decimal scaling of the binary value that
 * printf rounds; r - floor(r) is exact. A fraction more than 1e-6 from 0.5 therefore rounds
 * the same way as printf's exact conversion (round half to even only matters at a tie, and
 * ties go to snprintf); a fraction near 0 or 1 gives the same rounded integer whichever
 * side of the integer the product fell. */
static inline __attribute__((always_inline)) int fixed(char *p, double v, int prec)
{
    double a = fabs(v), r = a * k_pow10[prec];
    if (!(r < 1e9)) return snprintf(p, CS_FMT_FIXED_MAX + 1, "%.*f", prec, v);
    double fl = (double)(uint32_t)r, fr = r - fl; /* r >= 0: truncation is floor */
    if (fabs(fr - 0.5) < 1e-6) return snprintf(p, CS_FMT_FIXED_MAX + 1, "%.*f", prec, v);
    /* r < 1e9: the rounded scaled value fits 32 bits; two digits at a time from a table */
    static const char d2[201] = "00010203040506070809101112131415161718192021222324252627282930"
                                "31323334353637383940414243444546474849505152535455565758596061"
                                "62636465666768697071727374757677787980818283848586878889909192"
                                "93949596979899";
    static const uint32_t k_ip10[10] = {1,      10,      100,      1000,      10000,
                                        100000, 1000000, 10000000, 100000000, 1000000000};
    uint32_t k = (uint32_t)fl + (fr > 0.5), ip = k / k_ip10[prec], fp = k - ip * k_ip10[prec];
    int nd = 1; /* integer digits */
    while (nd < 10 && ip >= k_ip10[nd]) nd++;
    int len = (signbit(v) ? 1 : 0) + nd + (prec > 0) + prec;
    char *q = p + len;
    *q = 0;
    for (int d = prec; d >= 2; d -= 2, fp /= 100) {
        q -= 2;
        memcpy(q, d2 + 2 * (fp % 100), 2);
    }
    if (prec & 1) *--q = (char)('0' + fp);
    if (prec > 0) *--q = '.';
    for (; ip >= 100; ip /= 100) {
        q -= 2;
        memcpy(q, d2 + 2 * (ip % 100), 2);
    }
    if (ip >= 10) {
        q -= 2;
        memcpy(q, d2 + 2 * ip, 2);
    } else {
        *--q = (char)('0' + ip);
    }
    if (q > p) p[0] = '-';
    return len;
}

/* one instance per precision: the digit loops unrolled, divisions by constants */
int cs_fmt_fixed(char *p, double v, int prec)
{
    switch (prec) {
    case 0: return fixed(p, v, 0);
    case 1: return fixed(p, v, 1);
    case 2: return fixed(p, v, 2);
    case 3: return fixed(p, v, 3);
    case 4: return fixed(p, v, 4);
    case 5: return fixed(p, v, 5);
    case 6: return fixed(p, v, 6);
    case 7: return fixed(p, v, 7);
    case 8: return fixed(p, v, 8);
    case 9: return fixed(p, v, 9);
    default: return snprintf(p, CS_FMT_FIXED_MAX + 1, "%.*f", prec, v);
    }
}
