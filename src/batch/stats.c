/* Monte Carlo statistics (PHYSICS.md 4c): Wilson score interval, landing ellipses from the
 * eigen-decomposition of the 2x2 covariance (GSL), percentiles (type 7, GSL) and Spearman
 * rank correlation (GSL, average ranks for ties). */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>

#include "batch.h"

void cs_wilson(long k, long n, double z, double *lo, double *hi)
{
    if (n <= 0) {
        *lo = 0;
        *hi = 1;
        return;
    }
    double p = (double)k / n, z2 = z * z, nn = (double)n;
    double den = 1 + z2 / nn;
    double c = (p + z2 / (2 * nn)) / den;
    double h = z / den * sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
    *lo = c - h < 0 ? 0 : c - h;
    *hi = c + h > 1 ? 1 : c + h;
}

int cs_cov_ellipse(double sxx, double sxy, double syy, double k, double *a, double *b,
                   double *ang)
{
    if (!isfinite(sxx) || !isfinite(sxy) || !isfinite(syy)) return -1;
    double d[4] = {sxx, sxy, sxy, syy};
    gsl_matrix_view mv = gsl_matrix_view_array(d, 2, 2);
    gsl_vector *eval = gsl_vector_alloc(2);
    gsl_matrix *evec = gsl_matrix_alloc(2, 2);
    gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(2);
    gsl_eigen_symmv(&mv.matrix, eval, evec, ws);
    gsl_eigen_symmv_sort(eval, evec, GSL_EIGEN_SORT_VAL_DESC);
    double l1 = gsl_vector_get(eval, 0), l2 = gsl_vector_get(eval, 1);
    double vx = gsl_matrix_get(evec, 0, 0), vy = gsl_matrix_get(evec, 1, 0);
    gsl_eigen_symmv_free(ws);
    gsl_matrix_free(evec);
    gsl_vector_free(eval);
    *a = k * sqrt(l1 > 0 ? l1 : 0);
    *b = k * sqrt(l2 > 0 ? l2 : 0);
    double t = atan2(vy, vx) * 180 / M_PI;
    if (t <= -90) t += 180;
    if (t > 90) t -= 180;
    *ang = t;
    return 0;
}

double cs_percentile_sorted(const double *x, size_t n, double p)
{
    if (n == 0) return NAN;
    return gsl_stats_quantile_from_sorted_data(x, 1, n, p / 100.0);
}

double cs_spearman(const double *x, const double *y, size_t n)
{
    double *a = malloc((n + 1) * sizeof *a), *b = malloc((n + 1) * sizeof *b),
           *w = malloc((2 * n + 1) * sizeof *w);
    double r = NAN;
    if (a && b && w) {
        size_t m = 0;
        for (size_t i = 0; i < n; i++)
            if (isfinite(x[i]) && isfinite(y[i])) a[m] = x[i], b[m] = y[i], m++;
        int varies_a = 0, varies_b = 0;
        for (size_t i = 1; i < m; i++) varies_a |= a[i] != a[0], varies_b |= b[i] != b[0];
        if (m >= 3 && varies_a && varies_b) r = gsl_stats_spearman(a, 1, b, 1, m, w);
    }
    free(a);
    free(b);
    free(w);
    return r;
}
