#include "plot.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>

static void range(const cs_series *s, int ns, int which, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < ns; k++) {
        const double *v = which == 0 ? s[k].x : which == 1 ? s[k].y : s[k].z;
        for (size_t i = 0; i < s[k].n; i++) {
            if (!isfinite(v[i])) continue;
            if (v[i] < *lo) *lo = v[i];
            if (v[i] > *hi) *hi = v[i];
        }
    }
    if (!isfinite(*lo)) *lo = 0, *hi = 1;
    if (*hi - *lo < 1e-9) {
        *lo -= 0.5;
        *hi += 0.5;
    } else {
        double pad = 0.04 * (*hi - *lo);
        *lo -= pad;
        *hi += pad;
    }
}

static const int k_colors[CS_PLOT_MAX_SERIES][3] = {
    {31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {255, 127, 14}, {148, 103, 189}, {0, 0, 0}};

static void start(const char *tmp)
{
    plsdev("pngcairo");
    plsfnam(tmp);
    plsetopt("geometry", "900x600");
    plscolbg(255, 255, 255);
    plinit();
    plscol0(15, 0, 0, 0);
    for (int i = 0; i < CS_PLOT_MAX_SERIES; i++)
        plscol0(1 + i, k_colors[i][0], k_colors[i][1], k_colors[i][2]);
    plschr(0, 1.1);
}

static int finish(const char *tmp, const char *path)
{
    plend();
    return rename(tmp, path) == 0 ? 0 : -1;
}

static void legend(const cs_series *s, int ns)
{
    if (ns < 2) return;
    PLINT opt[CS_PLOT_MAX_SERIES], col[CS_PLOT_MAX_SERIES], lst[CS_PLOT_MAX_SERIES],
        tcol[CS_PLOT_MAX_SERIES];
    PLFLT lw[CS_PLOT_MAX_SERIES];
    const char *txt[CS_PLOT_MAX_SERIES];
    for (int i = 0; i < ns; i++) {
        opt[i] = PL_LEGEND_LINE;
        col[i] = 1 + i;
        tcol[i] = 15;
        lst[i] = 1;
        lw[i] = 2;
        txt[i] = s[i].label ? s[i].label : "";
    }
    PLFLT w, h;
    plcol0(15);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0.02,
             0.02, 0.1, 0, 15, 1, 0, 0, ns, opt, 1.0, 1.0, 2.0, 1.0, tcol, txt, NULL, NULL,
             NULL, NULL, col, lst, lw, NULL, NULL, NULL, NULL);
}

int cs_plot_xy(const char *path, const char *title, const char *xl, const char *yl,
               const cs_series *s, int ns, int equal)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    start(tmp);
    double x0, x1, y0, y1;
    range(s, ns, 0, &x0, &x1);
    range(s, ns, 1, &y0, &y1);
    plcol0(15);
    plenv(x0, x1, y0, y1, equal ? 1 : 0, 2);
    pllab(xl, yl, title);
    for (int k = 0; k < ns && k < CS_PLOT_MAX_SERIES; k++) {
        PLFLT *xx = malloc(sizeof(PLFLT) * (s[k].n + 1)), *yy = malloc(sizeof(PLFLT) * (s[k].n + 1));
        if (!xx || !yy) {
            free(xx);
            free(yy);
            plend();
            return -1;
        }
        for (size_t i = 0; i < s[k].n; i++) {
            xx[i] = s[k].x[i];
            yy[i] = s[k].y[i];
        }
        plcol0(1 + k);
        plwidth(2);
        plline((PLINT)s[k].n, xx, yy);
        free(xx);
        free(yy);
    }
    plwidth(1);
    legend(s, ns);
    return finish(tmp, path);
}

int cs_plot_3d(const char *path, const char *title, const cs_series *s, int ns)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    start(tmp);
    double x0, x1, y0, y1, z0, z1;
    range(s, ns, 0, &x0, &x1);
    range(s, ns, 1, &y0, &y1);
    range(s, ns, 2, &z0, &z1);
    /* keep x and y on a common scale */
    double span = fmax(x1 - x0, y1 - y0), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - span / 2;
    x1 = cx + span / 2;
    y0 = cy - span / 2;
    y1 = cy + span / 2;
    plcol0(15);
    pladv(0);
    plvpor(0.0, 1.0, 0.0, 0.9);
    plwind(-1.0, 1.0, -0.9, 1.1);
    plw3d(1.0, 1.0, 1.2, x0, x1, y0, y1, z0, z1, 30, -50);
    plbox3("bnstu", "east x [m]", 0, 0, "bnstu", "north y [m]", 0, 0, "bcdmnstuv",
           "altitude z [m]", 0, 0);
    plmtex("t", 1.0, 0.5, 0.5, title);
    for (int k = 0; k < ns && k < CS_PLOT_MAX_SERIES; k++) {
        size_t n = s[k].n;
        PLFLT *xx = malloc(sizeof(PLFLT) * (n + 1)), *yy = malloc(sizeof(PLFLT) * (n + 1)),
              *zz = malloc(sizeof(PLFLT) * (n + 1));
        if (!xx || !yy || !zz) {
            free(xx);
            free(yy);
            free(zz);
            plend();
            return -1;
        }
        for (size_t i = 0; i < n; i++) {
            xx[i] = s[k].x[i];
            yy[i] = s[k].y[i];
            zz[i] = s[k].z[i];
        }
        plcol0(1 + k);
        plwidth(2);
        plline3((PLINT)n, xx, yy, zz);
        free(xx);
        free(yy);
        free(zz);
    }
    plwidth(1);
    legend(s, ns);
    return finish(tmp, path);
}
