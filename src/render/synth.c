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

int cs_render_write_synthetic_run(const char *dir, double duration_s, double rate_hz,
                                  int with_lines, char *err, size_t errsz)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        cs_set_err(err, errsz, "%s: cannot create: %s", dir, strerror(errno));
        return 1;
    }
    const int nlines = 16, nseg = 4;
    const double d0 = 2.68, eps = 0.8, L = 2.19;
    char path[1200];
    snprintf(path, sizeof path, "%s/scene.json", dir);
    FILE *f = fopen(path, "w");
    if (!f) goto fail;
    fprintf(f,
            "{\"line_count\": %d, \"canopy_d0_m\": %g, \"canopy_eps\": %g, "
            "\"line_length_m\": %g, \"uav_span_m\": 1.2, \"uav_length_m\": 0.9, "
            "\"gore_count\": 16}\n",
            nlines, d0, eps, L);
    fclose(f);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    f = fopen(path, "w");
    if (!f) goto fail;
    fprintf(f,
            "{\"model\": \"synthetic\", \"dynamics\": \"%s\", \"deploy_trigger\": "
            "\"freefall\", \"peak_line_tension_N\": 180.5}\n",
            with_lines ? "multibody" : "lumped");
    fclose(f);

    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    f = fopen(path, "w");
    FILE *fl = NULL;
    if (!f) goto fail;
    if (with_lines) {
        snprintf(path, sizeof path, "%s/lines.csv", dir);
        fl = fopen(path, "w");
        if (!fl) {
            fclose(f);
            goto fail;
        }
        fprintf(fl, "t_s");
        for (int i = 0; i < nlines; i++)
            for (int j = 0; j <= nseg; j++)
                fprintf(fl, ",line%d_p%d_x_m,line%d_p%d_y_m,line%d_p%d_z_m", i, j, i, j, i, j);
        fprintf(fl, "\n");
    }
    fprintf(f, "# synthetic run written by cs_render_write_synthetic_run\n");
    /* the renderer's columns and the phase, from the trajectory table, and one unknown */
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
    int n = (int)floor(duration_s * rate_hz + 1e-9) + 1;
    double x = 0, y = 0, z = 120, vx = 18, vy = 0, vz = 0;
    /* Event times scale with the duration up to 10 s; longer runs just descend longer. */
    const double ts = duration_s < 10 ? duration_s : 10;
    const double t_fail = 0.2 * ts, t_dep = 0.25 * ts, t_str = 0.3 * ts, t_full = 0.4 * ts;
    for (int k = 0; k < n; k++) {
        double t = k / rate_hz, dt = 1 / rate_hz;
        const char *phase;
        double infl = 0, pitch = 0, tension = 0, sep = 0;
        if (t < t_fail) {
            phase = "cruise";
        } else if (t < t_dep) {
            phase = "failure";
            pitch = 0.5 * smooth01((t - t_fail) / (t_dep - t_fail));
        } else if (t < t_str) {
            phase = "deploying";
            pitch = 0.5;
            sep = L * smooth01((t - t_dep) / (t_str - t_dep));
        } else if (t < t_full) {
            phase = "inflating";
            infl = pow((t - t_str) / (t_full - t_str), 2);
            pitch = 0.5 * (1 - infl);
            sep = L;
            tension = 180 * sin(CS_PI * (t - t_str) / (t_full - t_str)) + 30;
        } else {
            phase = z > 0.01 ? "descent" : "landed";
            infl = 1;
            sep = L;
            pitch = 0.08 * sin(2.5 * (t - t_full));
            tension = 30 + 10 * exp(-(t - t_full));
        }
        if (z <= 0) phase = "landed";
        /* Velocity: cruise, then gravity, then drag towards a 5 m/s descent with 2 m/s drift. */
        if (t >= t_fail && z > 0) {
            double k_drag = 0.15 + 1.2 * infl;
            vx += (2 - vx) * k_drag * dt;
            vz += (-9.81 - (infl > 0 ? (vz + 5) * 2.0 * infl * 6 : 0)) * dt;
            if (infl > 0.5 && vz < -5) vz += (-5 - vz) * 0.5;
        }
        if (z <= 0) vx = vy = vz = 0;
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
        double cx = x + ax * sep, cy = y + ay * sep, cz = z + az * sep;
        double r = sep > 0 ? 0.5 * d0 * sqrt(infl) : 0;
        double qw = cos(pitch / 2), qy = sin(pitch / 2);
        const double v[CS_C_COUNT] = {
            [CS_C_T] = t,   [CS_C_X] = x,   [CS_C_Y] = y,       [CS_C_Z] = z,
            [CS_C_VX] = vx, [CS_C_VY] = vy, [CS_C_VZ] = vz,     [CS_C_QW] = qw,
            [CS_C_QY] = qy, [CS_C_CX] = cx, [CS_C_CY] = cy,     [CS_C_CZ] = cz,
            [CS_C_AX] = ax, [CS_C_AY] = ay, [CS_C_AZ] = az,     [CS_C_INFL] = infl,
            [CS_C_RADIUS] = r, [CS_C_TENSION] = tension};
#define CS_SY_R(id, sep, fmt) fprintf(f, sep fmt, v[CS_C_##id]);
#define CS_SY_P(id, sep, fmt) fprintf(f, sep fmt, phase);
#define CS_SY__(id, sep, fmt)
#define CS_TRAJ(id, sep, name, fmt, value, use) CS_SY_##use(id, sep, fmt)
#include "traj_schema.def"
#undef CS_TRAJ
        fputs(",7\n", f);
#undef CS_SY_R
#undef CS_SY_P
#undef CS_SY__
        if (fl) {
            fprintf(fl, "%.4f", t);
            double e1[3] = {0, 1, 0}, e2[3];
            e2[0] = ay * e1[2] - az * e1[1];
            e2[1] = az * e1[0] - ax * e1[2];
            e2[2] = ax * e1[1] - ay * e1[0];
            double cf[3] = {x, y, z + 0.06};
            double rr = r > 0.05 ? r : 0.05;
            for (int i = 0; i < nlines; i++) {
                double th = 2 * CS_PI * i / nlines;
                double sk[3] = {cx + (e1[0] * cos(th) + e2[0] * sin(th)) * rr,
                                cy + (e1[1] * cos(th) + e2[1] * sin(th)) * rr,
                                cz + (e1[2] * cos(th) + e2[2] * sin(th)) * rr};
                if (sep <= 0) sk[0] = cf[0], sk[1] = cf[1], sk[2] = cf[2];
                for (int j = 0; j <= nseg; j++) {
                    double s = (double)j / nseg, sag = 0.03 * sin(CS_PI * s) * (sep > 0);
                    fprintf(fl, ",%.4f,%.4f,%.4f", cf[0] + (sk[0] - cf[0]) * s,
                            cf[1] + (sk[1] - cf[1]) * s, cf[2] + (sk[2] - cf[2]) * s - sag);
                }
            }
            fprintf(fl, "\n");
        }
        x += vx * dt;
        y += vy * dt;
        z += vz * dt;
        if (z < 0) z = 0;
    }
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
