/* chutesim scenarios: the recovery test matrix (src/mission/scenarios.h) with the firmware in
 * the loop; this file parses the arguments and prints. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mission.h"
#include "scenarios.h"

static const char *k_usage =
    "usage: chutesim scenarios [MODEL] [--firmware sil|pil] [--out DIR] [--force] [--json]\n"
    "                          [--only NAME] [--seed N] [--set S.K=V]...\n"
    "  Runs the recovery test matrix (after ASTM F3322: flight states x failures x minimum and\n"
    "  maximum take-off mass x calm / 5 m/s wind / moderate turbulence) with the firmware in\n"
    "  the loop and the lumped dynamics. Writes DIR (default renders/MODEL-scenarios):\n"
    "  scenarios.json and one directory per row (summary.json, firmware_events.csv,\n"
    "  model.ini). --json prints scenarios.json. Rows run in $CHUTESIM_JOBS processes (2).\n"
    "  --set changes the base model; each row then sets its flight state, failure, mass,\n"
    "  wind and altitude. The firmware runs with its defaults: gps_loss_policy = 0 ignores a\n"
    "  GPS loss, so the gps_loss rows expect no deployment. A row passes when the run shows\n"
    "  what it requires: no deployment and no trigger without a failure to act on; else\n"
    "  deployed by the expected trigger with the verdict of chutesim run safe (the legend\n"
    "  under the table says each column). Exit 1 if any row fails.\n";

/* Rows selected by --only (all without it). Returns the count; 0 with the message printed. */
static int select_rows(const cs_cli *c, const cs_scen_row *rows, size_t n, int *sel)
{
    int nsel = 0;
    for (size_t i = 0; i < n; i++)
        if (!c->only || !strcmp(c->only, rows[i].name)) sel[nsel++] = (int)i;
    if (nsel) return nsel;
    fprintf(stderr, "chutesim scenarios: --only %s: unknown scenario (allowed:", c->only);
    for (size_t i = 0; i < n; i++) fprintf(stderr, "%s%s", i ? "|" : " ", rows[i].name);
    fprintf(stderr, ")\n");
    return 0;
}

/* Every selected row's overrides and the firmware, before any output. 0 or 2 (printed). */
static int validate(const cs_model *m, const cs_scen_row *rows, const int *sel, int nsel,
                    const char *firmware)
{
    cs_model t;
    char err[512];
    for (int k = 0; k < nsel; k++)
        if (cs_scen_row_model(m, &rows[sel[k]], &t, err, sizeof err)) {
            fprintf(stderr, "chutesim scenarios: %s\n", err);
            return 2;
        }
    if (cs_mission_check_firmware(m, firmware, err, sizeof err)) {
        fprintf(stderr, "chutesim scenarios: --firmware %s: %s\n", firmware, err);
        return 2;
    }
    return 0;
}

typedef struct {
    const cs_model *m;
    const char *firmware, *table;
    const cs_scen_totals *tot;
    const cs_scen_row *rows;
    const int *sel;
    int nsel;
    const cJSON *doc;
} scen_print;

static void print_scenarios(void *ctx, const char *final_dir)
{
    const scen_print *p = ctx;
    printf("chutesim scenarios: %s, firmware %s, lumped dynamics, seed %d\n\n%s\n", p->m->name,
           p->firmware, p->m->sim_seed, p->table);
    double wall = p->tot->wall_s, simt = p->tot->sim_s;
    printf("%d passed, %d failed, %d not judged; %.0f s simulated in %.1f s of CPU (%.0fx real "
           "time)\n",
           p->tot->passed, p->tot->failed, p->tot->not_judged, simt, wall,
           wall > 0 ? simt / wall : 0.0);
    const cJSON *jrows = cJSON_GetObjectItemCaseSensitive(p->doc, "rows");
    for (int k = 0; k < p->nsel; k++) {
        cJSON *it = cJSON_GetArrayItem(jrows, k);
        if (cJSON_IsFalse(cJSON_GetObjectItem(it, "pass")))
            printf("  %s: %s\n", p->rows[p->sel[k]].name, cJSON_GetObjectItem(it, "why")->valuestring);
    }
    printf("outputs in %s/\n", final_dir);
}

/* scenarios.txt into the staging directory. 0 ok, 1 error. */
static int write_table(const cs_outdir *o, const char *table)
{
    char path[1300], tmp[1400];
    cs_outdir_path(o, "scenarios.txt", path, sizeof path);
    FILE *f = cs_file_open(path, tmp, sizeof tmp);
    if (!f) return 1;
    fputs(table, f);
    return cs_file_commit(f, tmp, path) ? 1 : 0;
}

int cs_cmd_scenarios(int argc, char **argv)
{
    cs_cli c;
    int r = cs_cli_parse(&c, argc, argv, "scenarios", "firmware,out,force,json,only,set,seed",
                         k_usage);
    if (r) return r == 3 ? 0 : r;
    if (strcmp(c.firmware, "sil") != 0 && strcmp(c.firmware, "pil") != 0) {
        fprintf(stderr, "chutesim scenarios: --firmware %s: the scenarios need the firmware in "
                        "the loop (allowed: sil|pil)\n", c.firmware);
        return 2;
    }
    size_t nrows;
    const cs_scen_row *rows = cs_scen_matrix(&nrows);
    int *sel = calloc(nrows, sizeof *sel);
    cs_scen_result *res = calloc(nrows, sizeof *res);
    cs_model m;
    int nsel = sel && res ? select_rows(&c, rows, nrows, sel) : 0;
    cs_outdir o;
    int rc = 2;
    if (!nsel || cs_cli_load_model(&c, &m) || validate(&m, rows, sel, nsel, c.firmware))
        goto out;
    int br = cs_app_begin("scenarios", &c, m.name, "scenarios", &o);
    if (br) {
        rc = br;
        goto out;
    }
    const char *je = getenv("CHUTESIM_JOBS");
    int jobs = je && atoi(je) > 0 ? atoi(je) : 2;
    int e = cs_scen_run_matrix(&m, rows, sel, nsel, c.firmware, o.stage_dir, jobs, cs_progress, res);
    if ((rc = cs_app_stopped("scenarios", &o)) != 0) goto out;
    rc = 2;
    if (e == 2) {
        for (int k = 0; k < nsel; k++)
            if (res[sel[k]].input_error) fprintf(stderr, "chutesim scenarios: %s\n", res[sel[k]].message);
        cs_outdir_abort(&o);
        goto out;
    }
    char table[16384], path[1300];
    cs_scen_totals tot;
    cJSON *doc = cs_scen_report(rows, sel, nsel, res, c.firmware, table, sizeof table, &tot);
    cs_outdir_path(&o, "scenarios.json", path, sizeof path);
    int io = e < 0 || cs_json_write(path, doc) != 0 || write_table(&o, table);
    scen_print pr = {&m, c.firmware, table, &tot, rows, sel, nsel, doc};
    int fin = cs_app_finish("scenarios", &o, io, doc, c.json, print_scenarios, &pr);
    rc = fin ? fin : tot.failed ? 1 : 0;
    cJSON_Delete(doc);
out:
    free(sel);
    free(res);
    return rc;
}
