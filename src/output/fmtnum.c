/* Fixed-point formatting, the same bytes as printf: see fmtnum.h. */
#include "fmtnum.h"

#include <math.h>
#include <stdio.h>

static const double k_pow10[10] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

/* Why the guard is exact: for r = |v| 10^prec < 1e9 < 2^30 the product is rounded to
 * within half an ulp, 2^-23 < 1.2e-7, of the exact decimal scaling of the binary value that
 * printf rounds; r - floor(r) is exact. A fraction more than 1e-6 from 0.5 therefore rounds
 * the same way as printf's exact conversion (round half to even only matters at a tie, and
 * ties go to snprintf); a fraction near 0 or 1 gives the same rounded integer whichever
 * side of the integer the product fell. */
int cs_fmt_fixed(char *p, double v, int prec)
{
    if (prec < 0 || prec > 9) return snprintf(p, CS_FMT_FIXED_MAX + 1, "%.*f", prec, v);
    double a = fabs(v), r = a * k_pow10[prec];
    if (!(r < 1e9)) return snprintf(p, CS_FMT_FIXED_MAX + 1, "%.*f", prec, v);
    double fl = floor(r), fr = r - fl;
    if (fabs(fr - 0.5) < 1e-6) return snprintf(p, CS_FMT_FIXED_MAX + 1, "%.*f", prec, v);
    unsigned long long k = (unsigned long long)fl + (fr > 0.5);
    char tmp[24];
    int n = 0, len = 0;
    if (signbit(v)) p[len++] = '-';
    for (int d = 0; d < prec; d++, k /= 10) tmp[n++] = (char)('0' + k % 10);
    if (prec > 0) tmp[n++] = '.';
    do {
        tmp[n++] = (char)('0' + k % 10);
        k /= 10;
    } while (k);
    while (n) p[len++] = tmp[--n];
    p[len] = 0;
    return len;
}
