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

void cs_handling_step(cs_handling *h, double t, double dt)
{
    double t1 = t + dt;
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
}
