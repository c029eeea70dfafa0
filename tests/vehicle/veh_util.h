/* Helpers shared by the veh_* tests (header-only). */
#ifndef VEH_UTIL_H
#define VEH_UTIL_H
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
/* cmocka after the standard headers */
#include <cmocka.h>

#include "model.h"
#include "sim.h"
#include "uav.h"

void cs_progress(const char *what, double frac, int done);
void cs_progress(const char *what, double frac, int done) { (void)what, (void)frac, (void)done; }

static inline void veh_slybird(cs_model *m)
{
    char err[512];
    cs_model_default(m);
    int rc = cs_model_load(m, "models/slybird.ini", err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
}

static inline cs_sim *veh_sim(const cs_model *m, double t_max)
{
    char err[512];
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.keep_log = 0;
    o.t_max_s = t_max;
    cs_sim *s = cs_sim_create(m, &o, err, sizeof err);
    if (!s) fprintf(stderr, "cs_sim_create: %s\n", err);
    assert_non_null(s);
    return s;
}

/* The aircraft alone: point-mass translation (explicit Euler, gravity) around cs_uav_update,
 * constant wind and density: gives the tests the vehicle's own state. */
typedef struct {
    cs_uav u;
    double pos[3], vel[3], F[3], quat[4], t;
} veh_free;

static inline void veh_free_init(const cs_model *m, veh_free *f)
{
    memset(f, 0, sizeof *f);
    cs_uav_init(m, &f->u, f->pos, f->vel);
}

static inline void veh_free_step(const cs_model *m, veh_free *f, const double wind[3], double rho,
                                 double dt)
{
    double mass = cs_model_total_mass(m);
    cs_uav_update(m, &f->u, f->t, dt, f->pos, f->vel, wind, rho, f->F, f->quat);
    for (int i = 0; i < 3; i++) {
        double a = f->F[i] / mass - (i == 2 ? m->env_gravity_mps2 : 0);
        f->vel[i] += a * dt;
        f->pos[i] += f->vel[i] * dt;
    }
    f->t += dt;
}
#endif
