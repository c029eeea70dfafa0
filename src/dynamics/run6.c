/* cs_run_6dof: the mission with the lumped (or, later, multibody) 6-DOF dynamics. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "run.h"
#include "sim.h"

int cs_run_6dof(const cs_model *m, const char *dynamics, const char *firmware, cs_outdir *o,
                cs_summary *s)
{
    if (strcmp(firmware, "none") != 0) {
        fprintf(stderr, "chutesim run: --firmware %s is not implemented yet (allowed: none)\n",
                firmware);
        return 2;
    }
    cs_sim_options opt;
    cs_sim_options_default(&opt);
    opt.dynamics = dynamics;
    opt.progress = cs_progress;
    char err[512];
    cs_sim *sim = cs_sim_create(m, &opt, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "chutesim run: %s\n", err);
        return 2;
    }
    int rc = cs_sim_run(sim);
    cs_sim_fill_summary(sim, s);
    if (cs_sim_write_outputs(sim, o)) {
        cs_sim_destroy(sim);
        return -1;
    }
    cs_sim_destroy(sim);
    return rc ? 1 : 0;
}
