#include "airframe.h"

#include <math.h>
#include <string.h>

static void quat_to_R(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

void cs_airframe_euler(const double q[4], double *pitch, double *bank)
{
    double R[9];
    quat_to_R(q, R);
    /* columns: body x = (R0,R3,R6), y = (R1,R4,R7), z = (R2,R5,R8) */
    double s = R[6];
    *pitch = asin(s > 1 ? 1 : s < -1 ? -1 : s);
    *bank = atan2(R[7], R[8]);
}

static double stall_blend(double a, double a0)
{
    const double M = 30;
    double e1 = exp(-M * (a - a0)), e2 = exp(M * (a + a0));
    return (1 + e1 + e2) / ((1 + e1) * (1 + e2));
}

void cs_airframe_coeffs(const cs_model *m, double a, double b, const double h[3], double de,
                        double da, double C[6])
{
    double k = 1 / (4 * m->uav_cd0 * m->uav_glide_ratio * m->uav_glide_ratio);
    double a0 = (m->uav_cl_max - m->airframe_cl0) / m->airframe_cl_alpha;
    double s = stall_blend(a, a0);
    double cl_lin = m->airframe_cl0 + m->airframe_cl_alpha * a;
    double cd_lin = m->uav_cd0 + k * cl_lin * cl_lin;
    double sa = sin(a), ca = cos(a), cn = m->airframe_cn_flat;
    C[0] = (1 - s) * cl_lin + s * cn * sa * ca;
    C[1] = (1 - s) * cd_lin + s * (m->uav_cd0 + cn * sa * sa);
    C[2] = m->airframe_cy_beta * b;
    C[3] = m->airframe_cl_beta * b + m->airframe_cl_p * h[0] + m->airframe_cl_r * h[2] +
           m->airframe_cl_da * da;
    C[4] = m->airframe_cm0 + m->airframe_cm_alpha * sa + m->airframe_cm_q * h[1] +
           m->airframe_cm_de * de;
    C[5] = m->airframe_cn_beta * b + m->airframe_cn_p * h[0] + m->airframe_cn_r * h[2] +
           m->airframe_cn_da * da;
}

void cs_airframe_force(const cs_model *m, cs_airframe *a, const double vel[3],
                       const double wind[3], double rho, double thrust, double F[3])
{
    double R[9], va[3] = {vel[0] - wind[0], vel[1] - wind[1], vel[2] - wind[2]}, vb[3];
    quat_to_R(a->q, R);
    for (int i = 0; i < 3; i++) vb[i] = R[i] * va[0] + R[3 + i] * va[1] + R[6 + i] * va[2];
    /* aerodynamic axes: x fwd, y right, z down */
    double u = vb[0], v = -vb[1], w = -vb[2];
    double V = sqrt(u * u + v * v + w * w);
    double S = m->uav_wing_area_m2, span = m->uav_wingspan_m, c = S / span;
    double Fa[3] = {thrust, 0, 0}, Ma[3] = {0, 0, 0};
    a->V = V;
    if (V > 1e-3) {
        double al = atan2(w, u), be = asin(v / V);
        a->alpha = al, a->beta = be;
        double Vh = V > 1 ? V : 1;
        double p = a->w[0], q = -a->w[1], r = -a->w[2];
        double hat[3] = {p * span / (2 * Vh), q * c / (2 * Vh), r * span / (2 * Vh)};
        double C[6];
        cs_airframe_coeffs(m, al, be, hat, a->de, a->da, C);
        double qS = 0.5 * rho * V * V * S;
        double vh[3] = {u / V, v / V, w / V};
        double ln = sqrt(u * u + w * w);
        double lift[3] = {0, 0, 0};
        if (ln > 1e-9) lift[0] = w / ln, lift[2] = -u / ln;
        for (int i = 0; i < 3; i++) Fa[i] += qS * (C[0] * lift[i] - C[1] * vh[i]);
        Fa[1] += qS * C[2];
        Ma[0] = qS * span * C[3];
        Ma[1] = qS * c * C[4];
        Ma[2] = qS * span * C[5];
    }
    /* back to project body axes, then ground */
    double fb[3] = {Fa[0], -Fa[1], -Fa[2]};
    a->M_body[0] = Ma[0], a->M_body[1] = -Ma[1], a->M_body[2] = -Ma[2];
    for (int i = 0; i < 3; i++) F[i] = R[3 * i] * fb[0] + R[3 * i + 1] * fb[1] + R[3 * i + 2] * fb[2];
}

void cs_airframe_rotate(const cs_model *m, cs_airframe *a, double dt)
{
    double I[3] = {m->airframe_ixx_kgm2, m->airframe_iyy_kgm2, m->airframe_izz_kgm2};
    double *w = a->w, Iw[3] = {I[0] * w[0], I[1] * w[1], I[2] * w[2]};
    double gyro[3] = {w[1] * Iw[2] - w[2] * Iw[1], w[2] * Iw[0] - w[0] * Iw[2],
                      w[0] * Iw[1] - w[1] * Iw[0]};
    for (int i = 0; i < 3; i++) w[i] += dt * (a->M_body[i] - gyro[i]) / I[i];
    double n = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (n * dt < 1e-12) return;
    double h = 0.5 * n * dt, s = sin(h) / n;
    double d[4] = {cos(h), w[0] * s, w[1] * s, w[2] * s}, *q = a->q, o[4];
    o[0] = q[0] * d[0] - q[1] * d[1] - q[2] * d[2] - q[3] * d[3];
    o[1] = q[0] * d[1] + q[1] * d[0] + q[2] * d[3] - q[3] * d[2];
    o[2] = q[0] * d[2] - q[1] * d[3] + q[2] * d[0] + q[3] * d[1];
    o[3] = q[0] * d[3] + q[1] * d[2] - q[2] * d[1] + q[3] * d[0];
    double qn = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
    for (int i = 0; i < 4; i++) q[i] = o[i] / qn;
}
