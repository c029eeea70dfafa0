/* The airframe as boxes in the body frame, and the routing of suspension lines around it:
 * a line is drawn from the hard point on the fuselage top and never through the wing or
 * fuselage (the simulated lines have no contact with the airframe, so a slack line or a
 * pack that falls past the aircraft would otherwise be drawn through it). No GL here. */
#include "render_internal.h"

#include <math.h>
#include <string.h>

/* x forward, y left, z up; the same boxes are drawn by scene.c. */
static const cs_airframe_box k_boxes[] = {
    {{0, 0, 0}, {0, 0, 0}, {0.5, 0.06, 0.065}, {0, 0, 0}, 0, 0},            /* fuselage */
    {{0.54, 0, 0}, {0, 0, 0}, {0.04, 0.04, 0.045}, {0, 0, 0}, 1, 0},        /* nose */
    {{0.05, 0, 0.035}, {0, 0, 0}, {0.11, 0, 0.012}, {0, 0.5, 0}, 2, 1},     /* wing */
    {{0.05, 0, 0.035}, {0, 0.5, 0}, {0.07, 0.012, 0.02}, {0, 0, 0}, 3, 0},  /* left tip */
    {{0.05, 0, 0.035}, {0, -0.5, 0}, {0.07, 0.012, 0.02}, {0, 0, 0}, 4, 0}, /* right tip */
    {{-0.44, 0, 0.02}, {0, 0, 0}, {0.06, 0, 0.01}, {0, 0.18, 0}, 2, 1},     /* tailplane */
    {{-0.44, 0, 0.13}, {0, 0, 0}, {0.06, 0.01, 0.1}, {0, 0, 0}, 5, 0},      /* fin */
};
#define NBOX ((int)(sizeof k_boxes / sizeof k_boxes[0]))

int cs_airframe_boxes(const cs_airframe_box **boxes)
{
    *boxes = k_boxes;
    return NBOX;
}

void cs_airframe_box_dims(const cs_airframe_box *b, double L, double S, double c[3], double h[3])
{
    for (int k = 0; k < 3; k++) {
        c[k] = b->cl[k] * L + b->cs[k] * S;
        h[k] = b->hl[k] * L + b->hs[k] * S;
    }
}

/* Columns of the body-to-ground rotation of q = (w, x, y, z). */
static void body_axes(const double q[4], double ex[3], double ey[3], double ez[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    ex[0] = 1 - 2 * (y * y + z * z), ex[1] = 2 * (x * y + w * z), ex[2] = 2 * (x * z - w * y);
    ey[0] = 2 * (x * y - w * z), ey[1] = 1 - 2 * (x * x + z * z), ey[2] = 2 * (y * z + w * x);
    ez[0] = 2 * (x * z + w * y), ez[1] = 2 * (y * z - w * x), ez[2] = 1 - 2 * (x * x + y * y);
}

static void to_body(const cs_frame_state *fs, const double ax[3][3], const double p[3], double b[3])
{
    double d[3] = {p[0] - fs->pos[0], p[1] - fs->pos[1], p[2] - fs->pos[2]};
    for (int k = 0; k < 3; k++)
        b[k] = ax[k][0] * d[0] + ax[k][1] * d[1] + ax[k][2] * d[2];
}

static void to_ground(const cs_frame_state *fs, const double ax[3][3], const double b[3],
                      double p[3])
{
    for (int k = 0; k < 3; k++)
        p[k] = fs->pos[k] + ax[0][k] * b[0] + ax[1][k] * b[1] + ax[2][k] * b[2];
}

void cs_airframe_hard_point(const cs_run_data *rd, const cs_frame_state *fs, double out[3])
{
    double ax[3][3];
    body_axes(fs->q, ax[0], ax[1], ax[2]);
    double c[3], h[3];
    cs_airframe_box_dims(&k_boxes[0], rd->scene.uav_length_m, rd->scene.uav_span_m, c, h);
    /* the lug stands 1.5 cm above the skin, clear of the routing margin */
    double b[3] = {0, 0, c[2] + h[2] + 0.015};
    to_ground(fs, ax, b, out);
}

typedef struct {
    double c[NBOX][3], h[NBOX][3]; /* boxes grown by the margin */
    double hr[NBOX][3]; /* boxes grown by half the margin: what a segment may not cross */
    double far_b[3];    /* the line's far end (body frame): the side it leaves by */
    double *out;
    int m, cap;
} router;

/* Pushes a body-frame point out of every (grown) box it is in, sideways towards the line's
 * far end, or up out of a thin plate when that is shorter. */
static void push_out(const router *r, double pb[3])
{
    for (int pass = 0; pass < 4; pass++) {
        int moved = 0;
        for (int bi = 0; bi < NBOX; bi++) {
            const double *c = r->c[bi], *h = r->h[bi];
            if (fabs(pb[0] - c[0]) >= h[0] || fabs(pb[1] - c[1]) >= h[1] ||
                fabs(pb[2] - c[2]) >= h[2])
                continue;
            double sx = r->far_b[0] >= c[0] ? 1 : -1, sy = r->far_b[1] >= c[1] ? 1 : -1;
            double dx = c[0] + sx * h[0] - pb[0], dy = c[1] + sy * h[1] - pb[1];
            double dz = c[2] + h[2] - pb[2];
            double best = fabs(dx) < fabs(dy) ? fabs(dx) : fabs(dy);
            if (k_boxes[bi].thin && pb[2] > c[2] && dz < best)
                pb[2] += dz * 1.001;
            else if (fabs(dx) < fabs(dy))
                pb[0] += dx * 1.001;
            else
                pb[1] += dy * 1.001;
            moved = 1;
        }
        if (!moved) break;
    }
}

/* Does segment a-b cross a box grown by half the margin? (slab test) */
static int seg_hits(const router *r, const double a[3], const double b[3])
{
    for (int bi = 0; bi < NBOX; bi++) {
        double t0 = 0, t1 = 1;
        int hit = 1;
        for (int k = 0; k < 3 && hit; k++) {
            double lo = r->c[bi][k] - r->hr[bi][k], hi = r->c[bi][k] + r->hr[bi][k];
            double d = b[k] - a[k];
            if (fabs(d) < 1e-12) {
                if (a[k] <= lo || a[k] >= hi) hit = 0;
                continue;
            }
            double u0 = (lo - a[k]) / d, u1 = (hi - a[k]) / d;
            if (u0 > u1) {
                double tmp = u0;
                u0 = u1;
                u1 = tmp;
            }
            if (u0 > t0) t0 = u0;
            if (u1 < t1) t1 = u1;
            if (t0 >= t1) hit = 0;
        }
        if (hit) return 1;
    }
    return 0;
}

static void emit(router *r, const double p[3])
{
    if (r->m < r->cap) {
        memcpy(r->out + 3 * r->m, p, 3 * sizeof(double));
        r->m++;
    }
}

/* Emits the points strictly between a and b that take the segment around the airframe. */
static void refine(router *r, const double a[3], const double b[3], int depth)
{
    if (depth >= 12 || !seg_hits(r, a, b)) return;
    double mid[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
    push_out(r, mid);
    refine(r, a, mid, depth + 1);
    emit(r, mid);
    refine(r, mid, b, depth + 1);
}

int cs_airframe_route(const cs_run_data *rd, const cs_frame_state *fs, const double *pts, int n,
                      double margin_m, double *out, int cap)
{
    if (n <= 0 || cap <= 0) return 0;
    const double L = rd->scene.uav_length_m, S = rd->scene.uav_span_m;
    double ax[3][3];
    body_axes(fs->q, ax[0], ax[1], ax[2]);
    router r;
    for (int i = 0; i < NBOX; i++) {
        cs_airframe_box_dims(&k_boxes[i], L, S, r.c[i], r.h[i]);
        for (int k = 0; k < 3; k++) {
            r.hr[i][k] = r.h[i][k] + 0.5 * margin_m;
            r.h[i][k] += margin_m;
        }
    }
    /* The side a line leaves each box by is fixed for the whole line (towards its far end),
     * so that consecutive points never jump across the airframe. */
    to_body(fs, ax, pts + 3 * (n - 1), r.far_b);
    r.out = out;
    r.m = 0;
    r.cap = cap;
    double prev[3], cur[3];
    for (int i = 0; i < n; i++) {
        to_body(fs, ax, pts + 3 * i, cur);
        push_out(&r, cur);
        if (i > 0) refine(&r, prev, cur, 0);
        emit(&r, cur);
        memcpy(prev, cur, sizeof prev);
    }
    for (int j = 0; j < r.m; j++) {
        double b[3];
        memcpy(b, out + 3 * j, sizeof b);
        to_ground(fs, ax, b, out + 3 * j);
    }
    return r.m;
}
