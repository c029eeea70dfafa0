/* The vehicle handled on the ground. See handling.h. */
#include "handling.h"

#include <math.h>
#include <string.h>

#include "deploy.h"

void cs_handling_init(cs_handling *h, const cs_model *m)
{
    memset(h, 0, sizeof *h);
    h->m_kg = cs_model_total_mass(m);
    h->g = m->env_gravity_mps2;
    /* the lowest point of the contact boxes, level attitude */
    double c[2][3], hs[2][3];
    cs_deploy_boxes(m, c, hs);
    h->bottom_m = fmax(hs[0][2] - c[0][2], hs[1][2] - c[1][2]);
    h->k = CS_GROUND_K;
    h->c = 2 * CS_GROUND_ZETA * sqrt(h->k * h->m_kg);
    double tf = m->scenario_failure_time_s;
    int f = m->scenario_failure;
    h->jolt_t = f == CS_FAIL_JOLT ? tf : NAN;
    h->drop_t = f == CS_FAIL_DROP ? tf : m->scenario_drop_s > 0 ? m->scenario_drop_s : NAN;
    h->unplug_t = f == CS_FAIL_UNPLUG ? tf : m->scenario_unplug_s > 0 ? m->scenario_unplug_s : NAN;
    h->drop_h = m->scenario_drop_height_m;
    h->jolt_g = m->scenario_jolt_g;
    h->jolt_s = m->scenario_jolt_duration_s;
    h->mu = m->scenario_ground_friction;
    /* at rest: the contact carries the weight */
    h->z = h->bottom_m - h->m_kg * h->g / h->k;
    h->N = h->m_kg * h->g;
    h->f[2] = h->g;
    h->mode = CS_HAND_REST;
    h->release_t = h->contact_t = h->contact_v = NAN;
    /* level, body axes = ground axes */
    h->q0[0] = h->q[0] = 1;
    h->fb[2] = h->g;
    h->flip_t = m->scenario_flip_s > 0 ? m->scenario_flip_s : NAN;
    h->carry_t = m->scenario_carry_s > 0 ? m->scenario_carry_s : NAN;
    h->carry_dir[0] = 1; /* away from home at the origin: east */
    h->carry_len = m->scenario_carry_distance_m;
    h->carry_v = m->scenario_carry_speed_mps;
    h->drive_t = f == CS_FAIL_DRIVE ? tf : NAN;
    h->drive_v = m->scenario_drive_speed_mps;
    h->drive_a = m->scenario_drive_accel_mps2;
    h->drive_th = atan(m->scenario_drive_grade);
    h->road_g = m->scenario_road_vibration_g;
    h->bump_g = m->scenario_road_bump_g;
    h->vib_t0 = h->vib_t1 = NAN;
}

/* v = R(q)^T f: a ground-axes vector in the body axes of attitude q (body -> ground) */
static void to_body(const double q[4], const double f[3], double v[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                      {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                      {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; i++) v[i] = R[0][i] * f[0] + R[1][i] * f[1] + R[2][i] * f[2];
}

/* c = a b (Hamilton product) */
static void qmul(const double a[4], const double b[4], double c[4])
{
    c[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    c[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    c[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    c[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

void cs_handling_landed(cs_handling *h, const cs_model *m, double t0, const double pos[3],
                        const double quat[4], const double home[3], double idle_end_s)
{
    cs_handling_init(h, m);
    /* only the events a landed aircraft meets, on the clock of the touchdown */
    h->jolt_t = h->drop_t = h->drive_t = NAN;
    h->unplug_t = m->scenario_unplug_s > 0 ? t0 + m->scenario_unplug_s : NAN;
    h->flip_t = m->scenario_flip_s > 0 ? t0 + m->scenario_flip_s : NAN;
    h->carry_t = m->scenario_carry_s > 0 ? t0 + m->scenario_carry_s : NAN;
    /* the CG rests where it touched down (z = 0): the contact carries the weight there */
    h->bottom_m = h->m_kg * h->g / h->k;
    h->x = pos[0];
    h->y = pos[1];
    h->z = 0;
    memcpy(h->q0, quat, sizeof h->q0);
    memcpy(h->q, quat, sizeof h->q);
    double dx = pos[0] - home[0], dy = pos[1] - home[1], d = sqrt(dx * dx + dy * dy);
    if (d > 1) {
        h->carry_dir[0] = dx / d;
        h->carry_dir[1] = dy / d;
    }
    if (m->scenario_idle_vibration_g > 0 && idle_end_s > t0) {
        h->vib_g = m->scenario_idle_vibration_g;
        h->vib_hz = m->scenario_idle_vibration_hz;
        h->vib_t0 = t0;
        h->vib_t1 = idle_end_s;
    }
    to_body(h->q, h->f, h->fb);
}

int cs_handling_unplugged(const cs_handling *h, double t)
{
    return !isnan(h->unplug_t) && t >= h->unplug_t - 1e-9;
}

/* Contact normal force at height z, vertical speed vz (pushes only). */
static double contact_N(const cs_handling *h, double z, double vz)
{
    double pen = h->bottom_m - z;
    if (pen <= 0) return 0;
    double N = h->k * pen - h->c * vz;
    return N > 0 ? N : 0;
}

/* The attitude (rest, or pitched with the road; turned over by the flip), the idle
 * vibration, and the specific force in body axes, at t1. */
static void finish(cs_handling *h, double t1)
{
    double base[4] = {h->q0[0], h->q0[1], h->q0[2], h->q0[3]};
    if (h->mode == CS_HAND_DRIVE) { /* nose up the grade: about -y (x east toward z up) */
        base[0] = cos(0.5 * h->drive_th), base[1] = 0, base[2] = -sin(0.5 * h->drive_th);
        base[3] = 0;
    }
    memcpy(h->q, base, sizeof h->q);
    if (!isnan(h->flip_t) && t1 > h->flip_t) {
        double u = (t1 - h->flip_t) / CS_FLIP_S;
        double a = u >= 1 ? M_PI : M_PI * u; /* turned by a about body x, at a constant rate */
        double qx[4] = {cos(0.5 * a), sin(0.5 * a), 0, 0};
        qmul(base, qx, h->q);
    }
    if (!isnan(h->vib_t0) && t1 >= h->vib_t0 && t1 < h->vib_t1)
        h->f[2] += h->vib_g * h->g * sin(2 * M_PI * h->vib_hz * (t1 - h->vib_t0));
    to_body(h->q, h->f, h->fb);
}

/* carry: the walker's speed profile (half-cosine start and stop), horizontal, the step
 * bounce on the vertical; put down at the end */
static void carry_step(cs_handling *h, double t1, double dt)
{
    double V = h->carry_v, Tr = CS_CARRY_RAMP_S, Tc = (h->carry_len - V * Tr) / V;
    if (Tc < 0) Tc = 0;
    double u = t1 - h->carry_t, v, a;
    if (u < Tr) {
        v = 0.5 * V * (1 - cos(M_PI * u / Tr));
        a = 0.5 * V * M_PI / Tr * sin(M_PI * u / Tr);
    } else if (u < Tr + Tc) {
        v = V, a = 0;
    } else if (u < 2 * Tr + Tc) {
        double w = u - Tr - Tc;
        v = 0.5 * V * (1 + cos(M_PI * w / Tr));
        a = -0.5 * V * M_PI / Tr * sin(M_PI * w / Tr);
    } else {
        v = a = 0;
        h->mode = CS_HAND_REST; /* put down where the walk ended */
        h->carry_t = NAN;
    }
    h->vx = v * h->carry_dir[0];
    h->vy = v * h->carry_dir[1];
    h->x += h->vx * dt;
    h->y += h->vy * dt;
    h->vz = 0;
    h->N = h->m_kg * h->g;
    h->f[0] = a * h->carry_dir[0];
    h->f[1] = a * h->carry_dir[1];
    h->f[2] = h->g;
    if (h->mode == CS_HAND_CARRY) h->f[2] += CS_WALK_G * h->g * sin(2 * M_PI * CS_WALK_HZ * u);
}

/* drive: the bumps' intervals (s), cycled */
static const double k_bump_gap[] = {3.1, 5.7, 2.6, 7.9, 4.3, 6.2, 3.8};
#define CS_N_BUMP_GAP (sizeof k_bump_gap / sizeof k_bump_gap[0])

/* The road's vertical specific force (beyond 1 g) u s after the car drove off [g]. */
static double road_g(const cs_handling *h, double u)
{
    /* three tones of equal amplitude: rms sqrt(3/2) times the amplitude */
    double a = h->road_g / sqrt(1.5);
    double r = a * (sin(2 * M_PI * 1.7 * u) + sin(2 * M_PI * 4.3 * u + 1) +
                    sin(2 * M_PI * 11.9 * u + 2));
    if (h->bump_g > 0) {
        double P = 0;
        for (size_t i = 0; i < CS_N_BUMP_GAP; i++) P += k_bump_gap[i];
        double w = fmod(u, P), b = 0;
        for (size_t i = 0; i < CS_N_BUMP_GAP; i++) {
            b += k_bump_gap[i];
            if (w >= b && w < b + CS_BUMP_S) r += h->bump_g * sin(M_PI * (w - b) / CS_BUMP_S);
        }
    }
    return r;
}

/* drive: from rest at drive_a up to drive_v along the grade (east and up) */
static void drive_step(cs_handling *h, double t1, double dt)
{
    double u = t1 - h->drive_t, v = h->drive_a * u, a = h->drive_a;
    if (v >= h->drive_v) v = h->drive_v, a = 0;
    double c = cos(h->drive_th), sn = sin(h->drive_th);
    h->vx = v * c;
    h->vz = v * sn;
    h->x += h->vx * dt;
    h->z += h->vz * dt;
    h->N = h->m_kg * h->g;
    h->f[0] = a * c;
    h->f[1] = 0;
    h->f[2] = h->g + a * sn + (v > 0 ? road_g(h, u) * h->g : 0);
}

void cs_handling_step(cs_handling *h, double t, double dt)
{
    double t1 = t + dt;
    if (h->mode == CS_HAND_REST && !isnan(h->drive_t) && t1 > h->drive_t + 1e-12)
        h->mode = CS_HAND_DRIVE;
    if (h->mode == CS_HAND_DRIVE) {
        drive_step(h, t1, dt);
        finish(h, t1);
        return;
    }
    if (h->mode == CS_HAND_REST && !isnan(h->carry_t) && t1 > h->carry_t + 1e-12)
        h->mode = CS_HAND_CARRY;
    if (h->mode == CS_HAND_CARRY) {
        carry_step(h, t1, dt);
        finish(h, t1);
        return;
    }
    /* the drop's schedule: lift, hold, release */
    if (h->mode == CS_HAND_REST && !isnan(h->drop_t) && t1 > h->drop_t + 1e-12) {
        h->mode = CS_HAND_LIFT;
        h->z_lift0 = h->z;
        h->vx = 0;
    }
    if ((h->mode == CS_HAND_LIFT || h->mode == CS_HAND_HOLD) && t1 >= h->drop_t + CS_LIFT_S + CS_HOLD_S - 1e-12) {
        h->mode = CS_HAND_FREE;
        h->release_t = h->drop_t + CS_LIFT_S + CS_HOLD_S;
        h->z = h->bottom_m + h->drop_h;
        h->vz = 0;
    }
    if (h->mode == CS_HAND_LIFT || h->mode == CS_HAND_HOLD) {
        /* carried: the hand's half-cosine lift (the specific force is the hand's push) */
        double top = h->bottom_m + h->drop_h, dz = top - h->z_lift0;
        double s = (t1 - h->drop_t) / CS_LIFT_S, w = M_PI / CS_LIFT_S;
        if (s >= 1) {
            h->mode = CS_HAND_HOLD;
            h->z = top, h->vz = 0;
            h->f[0] = h->f[1] = 0, h->f[2] = h->g;
        } else {
            h->z = h->z_lift0 + 0.5 * dz * (1 - cos(M_PI * s));
            h->vz = 0.5 * dz * w * sin(M_PI * s);
            h->f[0] = h->f[1] = 0;
            h->f[2] = h->g + 0.5 * dz * w * w * cos(M_PI * s);
        }
        h->N = 0;
        finish(h, t1);
        return;
    }
    /* free body on the ground contact: gravity, contact, friction, the jolt's shove */
    double m = h->m_kg;
    double N = contact_N(h, h->z, h->vz);
    double Fx = 0;
    if (!isnan(h->jolt_t) && t >= h->jolt_t - 1e-12 && t < h->jolt_t + h->jolt_s - 1e-12)
        Fx = (sqrt(h->jolt_g * h->jolt_g - 1) + h->mu) * m * h->g;
    /* Coulomb friction: kinetic against the slide; static up to mu N (no slide starts below) */
    double fr, fmax = h->mu * N;
    if (fabs(h->vx) > 1e-6)
        fr = h->vx > 0 ? -fmax : fmax;
    else
        fr = fabs(Fx) <= fmax ? -Fx : (Fx > 0 ? -fmax : fmax);
    double ax = (Fx + fr) / m;
    double vx1 = h->vx + ax * dt;
    if (Fx == 0 && h->vx != 0 && vx1 * h->vx <= 0) vx1 = 0; /* friction stops, never reverses */
    double az = (N - m * h->g) / m;
    double z0 = h->z;
    h->vx = vx1;
    h->x += h->vx * dt;
    double vz0 = h->vz;
    h->vz += az * dt;
    h->z += h->vz * dt;
    /* the release's first contact, interpolated in the step */
    if (h->mode == CS_HAND_FREE && isnan(h->contact_t) && z0 > h->bottom_m && h->z <= h->bottom_m) {
        double a = (z0 - h->bottom_m) / (z0 - h->z);
        h->contact_t = t + a * dt;
        h->contact_v = -(vz0 + a * (h->vz - vz0));
    }
    h->N = N;
    h->f[0] = (Fx + fr) / m;
    h->f[1] = 0;
    h->f[2] = N / m;
    finish(h, t1);
}
