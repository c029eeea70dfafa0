/* Plots with PLplot's pngcairo driver: line charts with units, written atomically. */
#ifndef CS_PLOT_H
#define CS_PLOT_H
#include <stddef.h>

#define CS_PLOT_MAX_SERIES 6
typedef struct {
    const double *x, *y, *z; /* z only for 3-D plots */
    size_t n;
    const char *label;
} cs_series;

/* 2-D line plot of up to CS_PLOT_MAX_SERIES series. equal_axes keeps 1:1 scale. 0 ok. */
int cs_plot_xy(const char *path, const char *title, const char *xlabel, const char *ylabel,
               const cs_series *s, int ns, int equal_axes);
/* 3-D trajectory plot. 0 ok. */
int cs_plot_3d(const char *path, const char *title, const cs_series *s, int ns);
#endif
