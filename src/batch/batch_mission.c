/* One Monte Carlo / sweep sample: model -> outcome through the mission runner
 * (src/mission/mission.h) on its lean path (no log, no files). Everything a sample needs
 * from the simulator goes through this file. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "batch.h"
#include "mission.h"
#include "summary.h"

/* The recovery verdict of a sample: the one criterion of chutesim run and scenarios
 * (cs_mission_verdict: deployed, fully inflated before touchdown, impact energy within
 * [safety] impact_energy_max_J, no element overloaded, no pack contact), plus the run's own
 * status. */
static void verdict(const cs_summary *s, cs_mission_outcome *o)
{
    const char *why = "safe";
    if (o->status == CS_MO_DIVERGED)
        why = "diverged";
    else if (o->status != CS_MO_OK)
        why = "error";
    else if (strcmp(s->verdict, "safe") != 0)
        why = s->n_verdict_reasons > 0 ? s->verdict_reasons[0] : "unsafe";
    o->safe = !strcmp(why, "safe");
    snprintf(o->reason, sizeof o->reason, "%s", why);
}

int cs_batch_mission(const cs_model *m, const char *dynamics, const char *firmware,
                     cs_mission_outcome *o, char *err, size_t errsz)
{
    memset(o, 0, sizeof *o);
    double w0 = cs_wall_now();
    cs_mission_opts mo;
    cs_mission_opts_default(&mo); /* the lean path: no log, no files */
    mo.dynamics = dynamics;
    mo.firmware = firmware;
    cs_mission_result r;
    int rc = cs_mission_run(m, &mo, &r);
    if (rc == 2 || rc < 0) {
        snprintf(err, errsz, "%s", r.message);
        return 2;
    }
    const cs_summary *s = &r.summary;
    o->status = !strcmp(s->status, "ok") ? CS_MO_OK : !strcmp(s->status, "diverged")
                                                           ? CS_MO_DIVERGED : CS_MO_ERROR;
    if (o->status != CS_MO_OK) snprintf(o->message, sizeof o->message, "%s: %s", s->status, s->message);
    o->deployed = s->deployed;
    o->landed = s->landed;
    snprintf(o->trigger, sizeof o->trigger, "%s", s->deploy_trigger);
    o->landing_x_m = s->landed ? r.final_pos_m[0] : NAN;
    o->landing_y_m = s->landed ? r.final_pos_m[1] : NAN;
    o->landing_speed_mps = s->landed ? s->landing_speed_mps : NAN;
    o->impact_energy_J = s->landed ? s->impact_energy_J : NAN;
    snprintf(o->faa, sizeof o->faa, "%s", cs_faa_category(o->impact_energy_J));
    o->full_inflation_altitude_m = s->full_inflation_altitude_m;
    o->deploy_altitude_m = s->deploy_altitude_m;
    o->steady_descent_mps = s->steady_descent_mps;
    o->time_to_ground_s = s->time_to_ground_s;
    o->sim_time_s = s->sim_time_s;
    o->peak_riser_N = s->peak_riser_tension_N;
    o->peak_line_N = s->peak_line_load_N;
    o->load_fraction = isfinite(s->structural_margin) ? 1 / (1 + s->structural_margin) : NAN;
    o->pack_contact = s->pack_contact_part[0] != 0;
    verdict(s, o);
    o->wall_s = cs_wall_now() - w0;
    return 0;
}
