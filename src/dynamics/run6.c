/* cs_run_6dof: the mission with the lumped (or multibody) 6-DOF dynamics.
 * Triggers: --firmware none is the timer (scenario.deploy_time_s). SIL/PIL come from the
 * firmware link when it provides "fwlink_trigger.h" with
 *   int  cs_fw_trigger_create(const cs_model *m, const char *firmware, cs_trigger *out,
 *                             char *err, size_t errsz);   (0 ok, 2 input error)
 *   void cs_fw_trigger_destroy(cs_trigger *t);
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "run.h"
#include "sim.h"

#if defined(__has_include)
#if __has_include("fwlink_trigger.h")
#include "fwlink_trigger.h"
#define CS_HAVE_FW_TRIGGER 1
#endif
#endif

int cs_run_6dof(const cs_model *m, const char *dynamics, const char *firmware, cs_outdir *o,
                cs_summary *s)
{
    char err[512];
    cs_sim_options opt;
    cs_sim_options_default(&opt);
    opt.dynamics = dynamics;
    opt.progress = cs_progress;
    cs_trigger fw;
    int have_fw = 0;
    if (strcmp(firmware, "none") != 0) {
#ifdef CS_HAVE_FW_TRIGGER
        if (cs_fw_trigger_create(m, firmware, &fw, err, sizeof err)) {
            fprintf(stderr, "chutesim run: --firmware %s: %s\n", firmware, err);
            return 2;
        }
        have_fw = 1;
        opt.trigger = &fw;
#else
        fprintf(stderr, "chutesim run: --firmware %s is not linked into the 6-DOF run yet "
                        "(allowed: none)\n", firmware);
        return 2;
#endif
    }
    cs_sim *sim = cs_sim_create(m, &opt, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "chutesim run: %s\n", err);
#ifdef CS_HAVE_FW_TRIGGER
        if (have_fw) cs_fw_trigger_destroy(&fw);
#endif
        return 2;
    }
    int rc = cs_sim_run(sim);
    cs_sim_fill_summary(sim, s);
    int io = cs_sim_write_outputs(sim, o);
#ifdef CS_HAVE_FW_TRIGGER
    if (have_fw) {
        char p[1300];
        cs_outdir_path(o, "firmware_events.csv", p, sizeof p);
        io |= cs_fw_trigger_write_events(&fw, p);
    }
#endif
    cs_sim_destroy(sim);
#ifdef CS_HAVE_FW_TRIGGER
    if (have_fw) cs_fw_trigger_destroy(&fw);
#endif
    (void)have_fw;
    (void)fw;
    if (io) return -1;
    return rc ? 1 : 0;
}
