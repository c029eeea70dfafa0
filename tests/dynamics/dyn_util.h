/* Helpers shared by the dyn_* tests (header-only). */
#ifndef DYN_UTIL_H
#define DYN_UTIL_H
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
/* cmocka after the standard headers */
#include <cmocka.h>

#include "atmosphere.h"
#include "model.h"
#include "sim.h"
#include "sim_report.h"

static inline cs_sim *dyn_make(const cs_model *m, const cs_sim_options *o)
{
    char err[512];
    cs_sim *s = cs_sim_create(m, o, err, sizeof err);
    if (!s) fprintf(stderr, "cs_sim_create: %s\n", err);
    assert_non_null(s);
    return s;
}

/* Start under a fully inflated canopy at altitude z with velocity v, canopy axis up. */
static inline void dyn_canopy_opts(cs_sim_options *o, double z, double vx, double vy, double vz)
{
    cs_sim_options_default(o);
    o->start_under_canopy = 1;
    o->pos[2] = z;
    o->vel[0] = vx;
    o->vel[1] = vy;
    o->vel[2] = vz;
    o->quat[0] = 1;
}

static inline double dyn_vt(const cs_model *m, double z)
{
    double rho = cs_atm_density(m, z);
    return sqrt(2 * cs_model_total_mass(m) * m->env_gravity_mps2 / (rho * cs_model_cds0(m)));
}

static inline double rel(double a, double b) { return fabs(a - b) / fabs(b); }
#endif
