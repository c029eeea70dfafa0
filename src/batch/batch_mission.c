/* One Monte Carlo / sweep sample: model -> outcome, on today's simulator API
 * (cs_sim_create / cs_sim_run / cs_sim_fill_summary and the firmware trigger of fwlink, as
 * src/dynamics/run6.c does) with the lean options (no log, no files). Everything a sample
 * needs from the simulator goes through this file, so that it can be switched to the
 * mission runner (src/mission) in one place. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "batch.h"
#include "fwlink_trigger.h"
#include "sim.h"
#include "summary.h"

/* The recovery verdict of a sample, the rule `chutesim scenarios` applies: deployed, the
 * canopy fully inflated above the ground, and the steady descent within 1.5x the design
 * touchdown speed (design.descent_speed_mps). */
#define SAFE_DESCENT_FACTOR 1.5

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void verdict(const cs_model *m, cs_mission_outcome *o)
{
    const char *why = "safe";
    if (o->status == CS_MO_DIVERGED)
        why = "diverged";
    else if (o->status != CS_MO_OK)
        why = "error";
    else if (!o->landed)
        why = "did not land";
    else if (!o->deployed)
        why = "no deployment";
    else if (!(isfinite(o->full_inflation_altitude_m) && o->full_inflation_altitude_m > 0))
        why = "not inflated at touchdown";
    else if (!(o->steady_descent_mps <= SAFE_DESCENT_FACTOR * m->design_descent_speed_mps))
        why = "descent too fast";
    o->safe = !strcmp(why, "safe");
    snprintf(o->reason, sizeof o->reason, "%s", why);
}

int cs_batch_mission(const cs_model *m, const char *dynamics, const char *firmware,
                     cs_mission_outcome *o, char *err, size_t errsz)
{
    memset(o, 0, sizeof *o);
    double w0 = now_s();
    cs_sim_options opt;
    cs_sim_options_default(&opt);
    opt.dynamics = dynamics;
    opt.keep_log = 0;
    cs_trigger fw;
    int have_fw = 0;
    if (strcmp(firmware, "none") != 0) {
        if (cs_fw_trigger_create(m, firmware, &fw, err, errsz)) return 2;
        have_fw = 1;
        opt.trigger = &fw;
    }
    cs_sim *sim = cs_sim_create(m, &opt, err, errsz);
    if (!sim) {
        if (have_fw) cs_fw_trigger_destroy(&fw);
        return 2;
    }
    cs_sim_run(sim);
    cs_summary s;
    cs_summary_init(&s);
    cs_sim_fill_summary(sim, &s);
    const cs_dyn_sample *st = cs_sim_state(sim);
    o->status = !strcmp(s.status, "ok") ? CS_MO_OK : !strcmp(s.status, "diverged")
                                                          ? CS_MO_DIVERGED : CS_MO_ERROR;
    if (o->status != CS_MO_OK) snprintf(o->message, sizeof o->message, "%s: %s", s.status, s.message);
    o->deployed = s.deployed;
    o->landed = s.landed;
    snprintf(o->trigger, sizeof o->trigger, "%s", s.deploy_trigger);
    o->landing_x_m = s.landed ? st->pos[0] : NAN;
    o->landing_y_m = s.landed ? st->pos[1] : NAN;
    o->landing_speed_mps = s.landed ? s.landing_speed_mps : NAN;
    o->impact_energy_J = s.landed ? s.impact_energy_J : NAN;
    snprintf(o->faa, sizeof o->faa, "%s", cs_faa_category(o->impact_energy_J));
    o->full_inflation_altitude_m = s.full_inflation_altitude_m;
    o->deploy_altitude_m = s.deploy_altitude_m;
    o->steady_descent_mps = s.steady_descent_mps;
    o->time_to_ground_s = s.time_to_ground_s;
    o->sim_time_s = s.sim_time_s;
    cs_sim_destroy(sim);
    if (have_fw) cs_fw_trigger_destroy(&fw);
    verdict(m, o);
    o->wall_s = now_s() - w0;
    return 0;
}
