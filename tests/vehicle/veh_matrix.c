/* veh_matrix: runs a scenario file (default models/slybird.scenarios against
 * models/slybird.ini) with the firmware in the loop and judges every row with cs_scen_table_judge:
 * an end-to-end check of the table API until the mission runner (src/mission) reads it.
 *   veh_matrix [--model INI] [--table FILE] [--firmware sil|pil] [--only NAME]
 * Prints one line per row and a count; exit 0 when no row fails, 1 otherwise, 2 on errors.
 * Not a CTest test: with today's firmware the loss-of-control rows fail (missed). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fwlink_trigger.h"
#include "model.h"
#include "scenario_table.h"
#include "sim.h"
#include "sim_report.h"
#include "summary.h"

void cs_progress(const char *what, double frac, int done);
void cs_progress(const char *what, double frac, int done) { (void)what, (void)frac, (void)done; }

int main(int argc, char **argv)
{
    const char *ini = "models/slybird.ini", *tab = "models/slybird.scenarios", *fw = "sil",
               *only = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--model")) ini = argv[i + 1];
        else if (!strcmp(argv[i], "--table")) tab = argv[i + 1];
        else if (!strcmp(argv[i], "--firmware")) fw = argv[i + 1];
        else if (!strcmp(argv[i], "--only")) only = argv[i + 1];
        else {
            fprintf(stderr, "veh_matrix: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    char err[1024];
    cs_model base;
    cs_model_default(&base);
    if (cs_model_load(&base, ini, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    cs_scen_table t;
    if (cs_scen_table_load(tab, &base, &t, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    int cnt[3] = {0, 0, 0};
    for (size_t i = 0; i < t.n; i++) {
        const cs_scen_row *r = &t.rows[i];
        if (only && strcmp(only, r->name)) continue;
        cs_model m;
        if (cs_scen_table_row_model(&t, r, &base, &m, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
        m.scenario_deploy_time_s = 36000;
        cs_trigger trig;
        if (cs_fw_trigger_create(&m, fw, &trig, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
        cs_sim_options o;
        cs_sim_options_default(&o);
        o.trigger = &trig;
        o.keep_log = 0;
        cs_sim *s = cs_sim_create(&m, &o, err, sizeof err);
        if (!s) {
            fprintf(stderr, "%s: %s\n", r->name, err);
            return 2;
        }
        int rc = cs_sim_run(s);
        cs_summary sum;
        cs_summary_init(&sum);
        cs_sim_fill_summary(s, &sum);
        size_t ne;
        const cs_sim_event *ev = cs_sim_events(s, &ne);
        double t_fi = NAN, t_td = NAN, t_door = NAN;
        for (size_t k = 0; k < ne; k++) {
            if (ev[k].ev == CS_EV_FULL_INFLATION) t_fi = ev[k].t_s;
            if (ev[k].ev == CS_EV_TOUCHDOWN) t_td = ev[k].t_s;
            if (ev[k].ev == CS_EV_DOOR_OPEN) t_door = ev[k].t_s;
        }
        cs_scen_outcome out = {!isnan(t_door), !isnan(t_fi) && (isnan(t_td) || t_fi <= t_td),
                               !isnan(t_td), sum.impact_energy_J, sum.steady_descent_mps};
        char why[256];
        int v = rc ? CS_SCEN_FAIL : cs_scen_table_judge(&t, r, &out, why, sizeof why);
        if (rc) snprintf(why, sizeof why, "run error: %s", cs_sim_message(s));
        cnt[v]++;
        printf("%-28s %-7s %-8s trigger %-10s %s\n", r->name, cs_scen_verdict_name(v),
               r->expect == CS_SCEN_EXPECT_DEPLOY ? "deploy" : r->expect == CS_SCEN_EXPECT_NO_DEPLOY
                                                             ? "no_dep" : "outside",
               sum.deploy_trigger[0] ? sum.deploy_trigger : "none", why);
        fflush(stdout);
        cs_sim_destroy(s);
        cs_fw_trigger_destroy(&trig);
    }
    printf("# %s with %s: %d pass, %d fail, %d outside\n", tab, fw, cnt[0], cnt[1], cnt[2]);
    cs_scen_table_free(&t);
    return cnt[1] ? 1 : 0;
}
