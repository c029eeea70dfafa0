/* chutesim run: one mission with the chosen dynamics; writes DIR/trajectory.csv,
 * summary.json, model.ini, plots/. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "mission.h"
#include "summary.h"

static const char *k_usage =
    "usage: chutesim run [MODEL] [--dynamics 2dof|lumped|multibody] [--firmware none|sil|pil]\n"
    "                    [--out DIR] [--force] [--json] [--seed N] [--set S.K=V]...\n"
    "                    [--render [--width W] [--height H] [--fps F] [--video]]\n"
    "  Simulates the mission and writes DIR (default renders/MODEL-DYNAMICS):\n"
    "  trajectory.csv, summary.json, events.csv, model.ini (every parameter resolved), plots/.\n"
    "  --render also draws the frames (render's --width, --height, --fps, --video).\n"
    "  --json prints summary.json on stdout. Prints and records (summary.json verdict,\n"
    "  verdict_reasons) whether the recovery was safe: unsafe when not deployed, not fully\n"
    "  inflated at touchdown, or the impact energy is above [safety] impact_energy_max_J.\n"
    "  Exit 0 when the simulation completes, safe or unsafe; 1 if it diverged or its\n"
    "  outputs could not be written; 2 usage or input error.\n";

/* A number for the one-line summary, or `na` when it is undefined (NaN: never reached). */
static void num_or_na(char *buf, size_t n, const char *fmt, double v, const char *na)
    __attribute__((format(printf, 3, 0)));
static void num_or_na(char *buf, size_t n, const char *fmt, double v, const char *na)
{
    if (isfinite(v))
        snprintf(buf, n, fmt, v);
    else
        snprintf(buf, n, "%s", na);
}

static void print_run(void *ctx, const char *final_dir)
{
    const cs_summary *s = ctx;
    char land[32], imp[32], pk[32], ttg[32];
    num_or_na(land, sizeof land, "%.2f m/s", s->landing_speed_mps, "n/a (not landed)");
    num_or_na(imp, sizeof imp, "%.1f J", s->impact_energy_J, "n/a");
    num_or_na(pk, sizeof pk, "%.1f N", s->peak_opening_force_N, "n/a (no canopy)");
    num_or_na(ttg, sizeof ttg, "%.2f s", s->time_to_ground_s, "n/a (not landed)");
    printf("%s %s: landing %s, impact %s (%s), peak opening force %s, time to ground %s\n",
           s->model, s->dynamics, land, imp, cs_faa_category(s->impact_energy_J), pk, ttg);
    printf("verdict: %s", s->verdict);
    for (int i = 0; i < s->n_verdict_reasons; i++)
        printf("%s%s", i ? "; " : " (", s->verdict_reasons[i]);
    printf("%s\n", s->n_verdict_reasons ? ")" : "");
    if (s->deployed && !isfinite(s->full_inflation_altitude_m) && s->landed)
        printf("  deployed at %.1f m: see chutesim design for the minimum deployment altitude\n",
               s->deploy_altitude_m);
    printf("outputs in %s/\n", final_dir);
}

int cs_cmd_run(int argc, char **argv)
{
    cs_cli c;
    cs_model m;
    int r = cs_cli_start(&c, &m, argc, argv, "run",
                         "dynamics,firmware,render,out,force,json,seed,set,video,width,height,fps", k_usage);
    if (r >= 0) return r;
    int is2 = !strcmp(c.dynamics, "2dof");
    if (is2 && strcmp(c.firmware, "none") != 0) {
        /* the 2-DOF model starts at deployment: no firmware in the loop */
        int given = 0;
        for (int i = 0; i < argc; i++) given |= strncmp(argv[i], "--firmware", 10) == 0;
        if (given) {
            fprintf(stderr, "chutesim run: --dynamics 2dof supports only --firmware none\n");
            return 2;
        }
        c.firmware = "none";
    }
    cs_outdir o;
    if (cs_app_begin("run", &c, m.name, c.dynamics, &o)) return 2;
    cs_mission_opts mo;
    cs_mission_opts_default(&mo);
    mo.dynamics = c.dynamics;
    mo.firmware = c.firmware;
    mo.out_dir = o.stage_dir;
    mo.files = CS_MF_RUN;
    mo.progress = cs_progress;
    cs_mission_result res;
    int rc = cs_mission_run(&m, &mo, &res);
    if (rc == 2) {
        fprintf(stderr, "chutesim run: %s\n", res.message);
        cs_outdir_abort(&o);
        return 2;
    }
    cJSON *j = cs_summary_json(&res.summary);
    int fin = cs_app_finish("run", &o, rc < 0, j, c.json, print_run, &res.summary);
    cJSON_Delete(j);
    if (fin) return 1;
    if (c.render) {
        int rr = cs_render_dir_cli(o.final_dir, &c, 0);
        if (rr) return rr;
        if (!c.json) printf("frames in %s/frames/\n", o.final_dir);
    }
    if (rc == 1) {
        fprintf(stderr, "chutesim run: %s\n", res.summary.message);
        return 1;
    }
    return 0;
}
