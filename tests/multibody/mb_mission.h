/* Shared set-up of the multibody mission tests (cmocka). */
#ifndef MB_MISSION_H
#define MB_MISSION_H
#include "sim.h"
#include "sim_report.h"

/* The Slybird model with the deployment at altitude alt [m] and segs segments per line. */
static inline void mb_model(cs_model *m, double alt, int segs)
{
    char err[512];
    assert_int_equal(cs_model_load(m, "models/slybird.ini", err, sizeof err), 0);
    m->scenario_altitude_m = alt;
    m->multibody_segments = segs;
}

/* A whole multibody mission run to its end (destroy it after use). */
static inline cs_sim *mb_run(const cs_model *m, int keep_log)
{
    char err[512];
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.dynamics = "multibody";
    o.keep_log = keep_log;
    cs_sim *s = cs_sim_create(m, &o, err, sizeof err);
    if (!s) fail_msg("%s", err);
    assert_int_equal(cs_sim_run(s), 0);
    return s;
}

#endif
