/* chutesim run: one mission with the chosen dynamics; writes DIR/trajectory.csv,
 * summary.json, model.ini, plots/. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "inflation.h"
#include "outdir.h"
#include "plot.h"
#include "run.h"
#include "summary.h"
#include "twodof.h"

int cs_render_dir_cli(const char *dir, const cs_cli *c, int camera);

static const char *k_usage =
    "usage: chutesim run [MODEL] [--dynamics 2dof|lumped|multibody] [--firmware none|sil|pil]\n"
    "                    [--render] [--out DIR] [--force] [--json] [--seed N] [--set S.K=V]...\n"
    "  Simulates the mission and writes DIR (default renders/MODEL-DYNAMICS):\n"
    "  trajectory.csv, summary.json, events.csv, model.ini (every parameter resolved), plots/.\n"
    "  --json prints summary.json on stdout. Exit 1 if the run diverged.\n";

double cs_wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int cs_write_model_ini(const cs_outdir *o, const cs_model *m)
{
    char path[1300], tmp[1400];
    cs_outdir_path(o, "model.ini", path, sizeof path);
    FILE *f = cs_file_open(path, tmp, sizeof tmp);
    if (!f) return -1;
    cs_model_write_ini(f, m);
    return cs_file_commit(f, tmp, path);
}

static int run_2dof(const cs_model *m, const cs_cli *c, cs_outdir *o, cs_summary *s)
{
    cs_2dof_input in;
    cs_2dof_input_default(m, &in);
    cs_2dof_result r;
    double w0 = cs_wall_now();
    if (cs_2dof_run(m, &in, &r)) {
        snprintf(s->status, sizeof s->status, "diverged");
        snprintf(s->message, sizeof s->message, "2-DOF integration produced a non-finite state");
    }
    double wall = cs_wall_now() - w0;
    (void)c;
    double hd = m->scenario_heading_deg * M_PI / 180, ex = sin(hd), ny = cos(hd);
    char path[1300], tmp[1400];
    cs_outdir_path(o, "trajectory.csv", path, sizeof path);
    FILE *f = cs_file_open(path, tmp, sizeof tmp);
    if (!f) return -1;
    static const char *ph[] = {"deploying", "inflating", "descent", "landed"};
    fprintf(f, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,inflation,cds_m2,drag_N,"
               "payload_drag_N,shock_factor,accel_g,rho_kgpm3,phase\n");
    for (size_t i = 0; i < r.n_samples; i++) {
        const cs_2dof_sample *p = &r.samples[i];
        fprintf(f, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s\n",
                p->t_s, p->x_m * ex, p->x_m * ny, p->z_m, p->vx_mps * ex, p->vx_mps * ny,
                p->vz_mps, p->speed_mps, p->inflation, p->cds_m2, p->drag_N, p->payload_N,
                p->shock_factor, p->accel_g, p->rho_kgpm3, ph[p->phase]);
    }
    if (cs_file_commit(f, tmp, path)) return -1;

    s->deployed = 1;
    snprintf(s->deploy_trigger, sizeof s->deploy_trigger, "timer");
    s->deploy_time_s = 0;
    s->deploy_altitude_m = in.altitude_m;
    s->line_stretch_time_s = r.line_stretch_time_s;
    s->fill_time_s = r.tf_s;
    s->mass_ratio = r.mass_ratio;
    s->shock_factor = r.peak_shock_factor;
    if (r.full_inflation_time_s > 0 && r.inflated_before_ground) {
        s->full_inflation_time_s = r.full_inflation_time_s;
        s->full_inflation_altitude_m = r.full_inflation_altitude_m;
    }
    s->peak_opening_force_N = r.peak_force_N;
    s->peak_opening_time_s = r.peak_time_s;
    s->speed_at_peak_mps = r.speed_at_peak_mps;
    s->peak_payload_accel_g = r.peak_accel_g;
    s->landed = r.landed;
    if (r.landed) {
        s->landing_speed_mps = r.landing_speed_mps;
        s->steady_descent_mps = r.steady_descent_mps;
        s->impact_energy_J = 0.5 * cs_model_total_mass(m) * r.landing_speed_mps * r.landing_speed_mps;
        s->time_to_ground_s = r.touchdown_time_s;
    } else {
        s->steady_descent_mps = r.steady_descent_mps;
    }
    s->drift_m = r.drift_m;
    s->sim_time_s = r.n_samples ? r.samples[r.n_samples - 1].t_s : 0;
    s->wall_time_s = wall;
    s->real_time_factor = wall > 0 ? s->sim_time_s / wall : NAN;

    /* plots */
    size_t n = r.n_samples;
    double *t = malloc(n * sizeof *t), *v = malloc(n * sizeof *v), *z = malloc(n * sizeof *z),
           *fd = malloc(n * sizeof *fd), *sf = malloc(n * sizeof *sf), *vz = malloc(n * sizeof *vz);
    if (!t || !v || !z || !fd || !sf || !vz) return -1;
    for (size_t i = 0; i < n; i++) {
        t[i] = r.samples[i].t_s;
        v[i] = r.samples[i].speed_mps;
        z[i] = r.samples[i].z_m;
        fd[i] = r.samples[i].drag_N;
        sf[i] = r.samples[i].shock_factor;
        vz[i] = r.samples[i].vz_mps;
    }
    char pd[1300];
    cs_outdir_path(o, "plots", pd, sizeof pd);
    cs_mkdirs(pd);
    struct {
        const char *file, *title, *yl;
        double *y;
    } figs[] = {{"speed.png", "2-DOF: speed", "speed [m/s]", v},
                {"altitude.png", "2-DOF: altitude", "altitude [m]", z},
                {"vertical_velocity.png", "2-DOF: vertical velocity", "vertical velocity [m/s]", vz},
                {"drag_force.png", "2-DOF: canopy drag force", "drag force [N]", fd},
                {"shock_factor.png", "2-DOF: shock factor F/(q1 CdS0)", "shock factor [-]", sf}};
    for (size_t k = 0; k < sizeof figs / sizeof figs[0]; k++) {
        cs_series se = {t, figs[k].y, NULL, n, NULL};
        snprintf(path, sizeof path, "%s/%s", pd, figs[k].file);
        cs_plot_xy(path, figs[k].title, "time since deployment [s]", figs[k].yl, &se, 1, 0);
    }
    free(t), free(v), free(z), free(fd), free(sf), free(vz);
    cs_2dof_free(&r);
    return strcmp(s->status, "ok") ? 1 : 0;
}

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

int cs_cmd_run(int argc, char **argv)
{
    cs_cli c;
    int r = cs_cli_parse(&c, argc, argv, "run",
                         "dynamics,firmware,render,out,force,json,seed,set,video,width,height,fps", k_usage);
    if (r) return r == 3 ? 0 : r;
    cs_model m;
    if (cs_cli_load_model(&c, &m)) return 2;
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
    char outd[1024];
    if (c.out_dir)
        snprintf(outd, sizeof outd, "%s", c.out_dir);
    else
        snprintf(outd, sizeof outd, "renders/%s-%s", m.name, c.dynamics);
    char err[1024];
    cs_outdir o;
    if (cs_outdir_begin(&o, outd, c.force, err, sizeof err)) {
        fprintf(stderr, "chutesim run: %s\n", err);
        return 2;
    }
    cs_summary s;
    cs_summary_init(&s);
    snprintf(s.model, sizeof s.model, "%s", m.name);
    snprintf(s.dynamics, sizeof s.dynamics, "%s", c.dynamics);
    snprintf(s.firmware, sizeof s.firmware, "%s", c.firmware);
    s.seed = m.sim_seed;
    int rc;
    if (is2)
        rc = run_2dof(&m, &c, &o, &s);
    else
        rc = cs_run_6dof(&m, c.dynamics, c.firmware, &o, &s);
    if (rc == 2) {
        cs_outdir_abort(&o);
        return 2;
    }
    if (rc < 0) {
        fprintf(stderr, "chutesim run: cannot write outputs in %s\n", o.stage_dir);
        cs_outdir_abort(&o);
        return 1;
    }
    cs_write_model_ini(&o, &m);
    char path[1300];
    cs_outdir_path(&o, "summary.json", path, sizeof path);
    cJSON *j = cs_summary_json(&s);
    cs_json_write(path, j);
    if (cs_outdir_commit(&o, err, sizeof err)) {
        fprintf(stderr, "chutesim run: %s\n", err);
        cJSON_Delete(j);
        return 1;
    }
    if (c.json) {
        char *t = cJSON_Print(j);
        puts(t);
        free(t);
    } else {
        char land[32], imp[32], pk[32], ttg[32];
        num_or_na(land, sizeof land, "%.2f m/s", s.landing_speed_mps, "n/a (not landed)");
        num_or_na(imp, sizeof imp, "%.1f J", s.impact_energy_J, "n/a");
        num_or_na(pk, sizeof pk, "%.1f N", s.peak_opening_force_N, "n/a (no canopy)");
        num_or_na(ttg, sizeof ttg, "%.2f s", s.time_to_ground_s, "n/a (not landed)");
        printf("%s %s: landing %s, impact %s (%s), peak opening force %s, time to ground %s\n",
               s.model, s.dynamics, land, imp, cs_faa_category(s.impact_energy_J), pk, ttg);
        if (s.deployed && !isfinite(s.full_inflation_altitude_m) && s.landed)
            printf("WARNING: the canopy was not fully inflated at touchdown (deployed at %.1f m); "
                   "see chutesim design for the minimum deployment altitude\n",
                   s.deploy_altitude_m);
        if (!s.deployed && s.landed)
            printf("WARNING: no deployment: the aircraft hit the ground at %.1f m/s\n",
                   s.landing_speed_mps);
        printf("outputs in %s/\n", o.final_dir);
    }
    cJSON_Delete(j);
    if (c.render) {
        int rr = cs_render_dir_cli(o.final_dir, &c, 0);
        if (rr) return rr;
        if (!c.json) printf("frames in %s/frames/\n", o.final_dir);
    }
    if (rc == 1) {
        fprintf(stderr, "chutesim run: %s\n", s.message);
        return 1;
    }
    return 0;
}
