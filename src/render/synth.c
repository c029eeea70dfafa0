/* A synthetic recorded run for the benchmark and tests: cruise, failure, deployment,
 * inflation and steady descent, with the columns the simulator logs. */
#include "render.h"
#include "render_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

static double smooth01(double x)
{
    if (x <= 0) return 0;
    if (x >= 1) return 1;
    return x * x * (3 - 2 * x);
}

#define SY_NLINES 16
#define SY_NSEG 4
static const double k_d0 = 2.68, k_eps = 0.8, k_L = 2.19;

/* scene.json and summary.json of the synthetic run. 0, or 1 (path names the file). */
static int write_meta(const char *dir, int with_lines, char *path, size_t pathsz)
{
    snprintf(path, pathsz, "%s/scene.json", dir);
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    fprintf(f,
            "{\"line_count\": %d, \"canopy_d0_m\": %g, \"canopy_eps\": %g, "
            "\"line_length_m\": %g, \"uav_span_m\": 1.2, \"uav_length_m\": 0.9, "
            "\"gore_count\": 16}\n",
            SY_NLINES, k_d0, k_eps, k_L);
    fclose(f);
    snprintf(path, pathsz, "%s/summary.json", dir);
    f = fopen(path, "w");
    if (!f) return 1;
    fprintf(f,
            "{\"model\": \"synthetic\", \"dynamics\": \"%s\", \"deploy_trigger\": "
            "\"freefall\", \"peak_line_tension_N\": 180.5}\n",
            with_lines ? "multibody" : "lumped");
    fclose(f);
    return 0;
}

/* The headers: trajectory.csv (the renderer's columns and the phase, from the trajectory
 * table, and one unknown) and lines.csv. */
static void write_headers(FILE *f, FILE *fl)
{
    if (fl) {
        fprintf(fl, "t_s");
        for (int i = 0; i < SY_NLINES; i++)
            for (int j = 0; j <= SY_NSEG; j++)
                fprintf(fl, ",line%d_p%d_x_m,line%d_p%d_y_m,line%d_p%d_z_m", i, j, i, j, i, j);
        fprintf(fl, "\n");
    }
    fprintf(f, "# synthetic run written by cs_render_write_synthetic_run\n");
#define CS_SY_R(name, sep) sep name
#define CS_SY_P(name, sep) sep name
#define CS_SY__(name, sep)
#define CS_TRAJ(id, sep, name, fmt, value, use) CS_SY_##use(name, sep)
    fputs(
#include "traj_schema.def"
        ",extra_unknown\n", f);
#undef CS_TRAJ
#undef CS_SY_R
#undef CS_SY_P
#undef CS_SY__
}

/* The scripted flight: cruise, failure, deployment, inflation, descent. */
typedef struct {
    double x, y, z, vx, vy, vz;
    double t_fail, t_dep, t_str, t_full;
} sy_state;

/* Phase, inflation, pitch, tension and canopy separation at t; advances the velocity. */
static const char *sy_phase(sy_state *st, double t, double dt, double *infl, double *pitch,
                            double *tension, double *sep)
{
    const char *phase;
    *infl = 0, *pitch = 0, *tension = 0, *sep = 0;
    if (t < st->t_fail) {
        phase = "cruise";
    } else if (t < st->t_dep) {
        phase = "failure";
        *pitch = 0.5 * smooth01((t - st->t_fail) / (st->t_dep - st->t_fail));
    } else if (t < st->t_str) {
        phase = "deploying";
        *pitch = 0.5;
        *sep = k_L * smooth01((t - st->t_dep) / (st->t_str - st->t_dep));
    } else if (t < st->t_full) {
        phase = "inflating";
        *infl = pow((t - st->t_str) / (st->t_full - st->t_str), 2);
        *pitch = 0.5 * (1 - *infl);
        *sep = k_L;
        *tension = 180 * sin(CS_PI * (t - st->t_str) / (st->t_full - st->t_str)) + 30;
    } else {
        phase = st->z > 0.01 ? "descent" : "landed";
        *infl = 1;
        *sep = k_L;
        *pitch = 0.08 * sin(2.5 * (t - st->t_full));
        *tension = 30 + 10 * exp(-(t - st->t_full));
    }
    if (st->z <= 0) phase = "landed";
    /* Velocity: cruise, then gravity, then drag towards a 5 m/s descent with 2 m/s drift. */
    if (t >= st->t_fail && st->z > 0) {
        double k_drag = 0.15 + 1.2 * *infl;
        st->vx += (2 - st->vx) * k_drag * dt;
        st->vz += (-9.81 - (*infl > 0 ? (st->vz + 5) * 2.0 * *infl * 6 : 0)) * dt;
        if (*infl > 0.5 && st->vz < -5) st->vz += (-5 - st->vz) * 0.5;
    }
    if (st->z <= 0) st->vx = st->vy = st->vz = 0;
    return phase;
}

/* One lines.csv row: straight lines from the payload to the skirt, with a little sag. */
static void write_lines_row(FILE *fl, double t, const sy_state *st, const double c[3],
                            const double a[3], double r, double sep)
{
    fprintf(fl, "%.4f", t);
    double e1[3] = {0, 1, 0}, e2[3];
    e2[0] = a[1] * e1[2] - a[2] * e1[1];
    e2[1] = a[2] * e1[0] - a[0] * e1[2];
    e2[2] = a[0] * e1[1] - a[1] * e1[0];
    double cf[3] = {st->x, st->y, st->z + 0.06};
    double rr = r > 0.05 ? r : 0.05;
    for (int i = 0; i < SY_NLINES; i++) {
        double th = 2 * CS_PI * i / SY_NLINES;
        double sk[3] = {c[0] + (e1[0] * cos(th) + e2[0] * sin(th)) * rr,
                        c[1] + (e1[1] * cos(th) + e2[1] * sin(th)) * rr,
                        c[2] + (e1[2] * cos(th) + e2[2] * sin(th)) * rr};
        if (sep <= 0) sk[0] = cf[0], sk[1] = cf[1], sk[2] = cf[2];
        for (int j = 0; j <= SY_NSEG; j++) {
            double s = (double)j / SY_NSEG, sag = 0.03 * sin(CS_PI * s) * (sep > 0);
            fprintf(fl, ",%.4f,%.4f,%.4f", cf[0] + (sk[0] - cf[0]) * s,
                    cf[1] + (sk[1] - cf[1]) * s, cf[2] + (sk[2] - cf[2]) * s - sag);
        }
    }
    fprintf(fl, "\n");
}

/* One row of trajectory.csv (and lines.csv) at t. */
static void write_row(FILE *f, FILE *fl, sy_state *st, double t, double dt)
{
    double infl, pitch, tension, sep;
    const char *phase = sy_phase(st, t, dt, &infl, &pitch, &tension, &sep);
    double vx = st->vx, vy = st->vy, vz = st->vz;
    double sp = sqrt(vx * vx + vy * vy + vz * vz);
    double ax = 0, ay = 0, az = 1;
    if (sep > 0) {
        double up = smooth01(infl);
        ax = -vx / (sp > 1e-6 ? sp : 1) * (1 - up);
        ay = 0;
        az = (-vz / (sp > 1e-6 ? sp : 1)) * (1 - up) + up;
        double an = sqrt(ax * ax + ay * ay + az * az);
        if (an < 1e-9) ax = ay = 0, az = an = 1;
        ax /= an;
        ay /= an;
        az /= an;
    }
    double cx = st->x + ax * sep, cy = st->y + ay * sep, cz = st->z + az * sep;
    double r = sep > 0 ? 0.5 * k_d0 * sqrt(infl) : 0;
    double qw = cos(pitch / 2), qy = sin(pitch / 2);
    const double v[CS_C_COUNT] = {
        [CS_C_T] = t,   [CS_C_X] = st->x, [CS_C_Y] = st->y,  [CS_C_Z] = st->z,
        [CS_C_VX] = vx, [CS_C_VY] = vy,   [CS_C_VZ] = vz,    [CS_C_QW] = qw,
        [CS_C_QY] = qy, [CS_C_CX] = cx,   [CS_C_CY] = cy,    [CS_C_CZ] = cz,
        [CS_C_AX] = ax, [CS_C_AY] = ay,   [CS_C_AZ] = az,    [CS_C_INFL] = infl,
        [CS_C_RADIUS] = r, [CS_C_TENSION] = tension};
#define CS_SY_R(id, sep, fmt) fprintf(f, sep fmt, v[CS_C_##id]);
#define CS_SY_P(id, sep, fmt) fprintf(f, sep fmt, phase);
#define CS_SY__(id, sep, fmt)
#define CS_TRAJ(id, sep, name, fmt, value, use) CS_SY_##use(id, sep, fmt)
#include "traj_schema.def"
#undef CS_TRAJ
#undef CS_SY_R
#undef CS_SY_P
#undef CS_SY__
    fputs(",7\n", f);
    if (fl) {
        const double c[3] = {cx, cy, cz}, a[3] = {ax, ay, az};
        write_lines_row(fl, t, st, c, a, r, sep);
    }
    st->x += vx * dt;
    st->y += vy * dt;
    st->z += vz * dt;
    if (st->z < 0) st->z = 0;
}

int cs_render_write_synthetic_run(const char *dir, double duration_s, double rate_hz,
                                  int with_lines, char *err, size_t errsz)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        cs_set_err(err, errsz, "%s: cannot create: %s", dir, strerror(errno));
        return 1;
    }
    char path[1200];
    FILE *f = NULL, *fl = NULL;
    if (write_meta(dir, with_lines, path, sizeof path)) goto fail;
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    f = fopen(path, "w");
    if (!f) goto fail;
    if (with_lines) {
        snprintf(path, sizeof path, "%s/lines.csv", dir);
        fl = fopen(path, "w");
        if (!fl) {
            fclose(f);
            goto fail;
        }
    }
    write_headers(f, fl);
    int n = (int)floor(duration_s * rate_hz + 1e-9) + 1;
    /* Event times scale with the duration up to 10 s; longer runs just descend longer. */
    const double ts = duration_s < 10 ? duration_s : 10;
    sy_state st = {0, 0, 120, 18, 0, 0, 0.2 * ts, 0.25 * ts, 0.3 * ts, 0.4 * ts};
    for (int k = 0; k < n; k++) write_row(f, fl, &st, k / rate_hz, 1 / rate_hz);
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    if (fl) {
        bad |= ferror(fl);
        if (fclose(fl) != 0) bad = 1;
    }
    if (bad) goto fail;
    return 0;
fail:
    cs_set_err(err, errsz, "%s: cannot write: %s", path, strerror(errno));
    return 1;
}
