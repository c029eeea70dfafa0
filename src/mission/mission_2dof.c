/* The 2-DOF mission (point mass from deployment, src/physics/twodof.h): summary, and on
 * request its own trajectory.csv and plots/. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mission_internal.h"
#include "outdir.h"
#include "plot.h"
#include "sim_report.h"
#include "twodof.h"

static int write_trajectory(const cs_model *m, const cs_2dof_result *r, const char *dir)
{
    double hd = m->scenario_heading_deg * M_PI / 180, ex = sin(hd), ny = cos(hd);
    char path[1300], tmp[1400];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    FILE *f = cs_file_open(path, tmp, sizeof tmp);
    if (!f) return -1;
    static const char *ph[] = {"deploying", "inflating", "descent", "landed"};
    fprintf(f, "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,speed_mps,inflation,cds_m2,drag_N,"
               "payload_drag_N,shock_factor,accel_g,rho_kgpm3,phase\n");
    for (size_t i = 0; i < r->n_samples; i++) {
        const cs_2dof_sample *p = &r->samples[i];
        fprintf(f, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s\n",
                p->t_s, p->x_m * ex, p->x_m * ny, p->z_m, p->vx_mps * ex, p->vx_mps * ny,
                p->vz_mps, p->speed_mps, p->inflation, p->cds_m2, p->drag_N, p->payload_N,
                p->shock_factor, p->accel_g, p->rho_kgpm3, ph[p->phase]);
    }
    return cs_file_commit(f, tmp, path);
}

static void fill_summary(const cs_model *m, const cs_2dof_input *in, const cs_2dof_result *r,
                         double wall, cs_summary *s)
{
    s->deployed = 1;
    snprintf(s->deploy_trigger, sizeof s->deploy_trigger, "timer");
    s->deploy_time_s = 0;
    s->deploy_altitude_m = in->altitude_m;
    s->line_stretch_time_s = r->line_stretch_time_s;
    s->fill_duration_s = r->tf_s;
    s->mass_ratio = r->mass_ratio;
    s->shock_factor = r->peak_shock_factor;
    if (r->full_inflation_time_s > 0 && r->inflated_before_ground) {
        s->full_inflation_time_s = r->full_inflation_time_s;
        s->full_inflation_altitude_m = r->full_inflation_altitude_m;
    }
    s->peak_opening_force_N = r->peak_force_N;
    s->peak_opening_time_s = in->payout_s + r->peak_time_s; /* t = 0 at deployment */
    s->peak_opening_after_stretch_s = r->peak_time_s;
    s->speed_at_peak_mps = r->speed_at_peak_mps;
    s->peak_payload_accel_g = r->peak_accel_g;
    s->landed = r->landed;
    if (r->landed) {
        s->landing_speed_mps = r->landing_speed_mps;
        s->steady_descent_mps = r->steady_descent_mps;
        s->impact_energy_J =
            0.5 * cs_model_total_mass(m) * r->landing_speed_mps * r->landing_speed_mps;
        s->time_to_ground_s = r->touchdown_time_s;
    } else {
        s->steady_descent_mps = r->steady_descent_mps;
    }
    s->drift_m = r->drift_m;
    s->sim_time_s = r->n_samples ? r->samples[r->n_samples - 1].t_s : 0;
    s->wall_time_s = wall;
    s->real_time_factor = wall > 0 ? s->sim_time_s / wall : NAN;
}

static int write_plots(const cs_2dof_result *r, const cs_summary *sum, const char *dir)
{
    size_t n = r->n_samples;
    double *t = malloc(n * sizeof *t), *v = malloc(n * sizeof *v), *z = malloc(n * sizeof *z),
           *fd = malloc(n * sizeof *fd), *sf = malloc(n * sizeof *sf), *vz = malloc(n * sizeof *vz);
    int rc = (!t || !v || !z || !fd || !sf || !vz) ? -1 : 0;
    for (size_t i = 0; !rc && i < n; i++) {
        t[i] = r->samples[i].t_s;
        v[i] = r->samples[i].speed_mps;
        z[i] = r->samples[i].z_m;
        fd[i] = r->samples[i].drag_N;
        sf[i] = r->samples[i].shock_factor;
        vz[i] = r->samples[i].vz_mps;
    }
    char pd[1300], path[1400];
    snprintf(pd, sizeof pd, "%s/plots", dir);
    cs_mkdirs(pd);
    struct {
        const char *file, *title, *yl;
        double *y;
    } figs[] = {{"speed.png", "Speed (2-DOF)", "speed [m/s]", v},
                {"altitude.png", "Altitude (2-DOF)", "altitude above ground [m]", z},
                {"vertical_velocity.png", "Vertical velocity (2-DOF)", "vertical velocity [m/s]", vz},
                {"drag_force.png", "Canopy drag force (2-DOF)", "drag force [N]", fd},
                {"shock_factor.png", "Shock factor F/(q1 CdS0) (2-DOF)", "shock factor [-]", sf}};
    cs_plot_marker mk[CS_PLOT_MAX_MARKERS];
    double t0, t1;
    int nm = n ? cs_report_markers(sum, t[n - 1], mk, CS_PLOT_MAX_MARKERS, &t0, &t1) : 0;
    for (size_t k = 0; !rc && k < sizeof figs / sizeof figs[0]; k++) {
        cs_series se = {t, figs[k].y, NULL, n, NULL};
        snprintf(path, sizeof path, "%s/%s", pd, figs[k].file);
        cs_plot_opts po;
        cs_plot_opts_init(&po);
        po.title = figs[k].title;
        po.xlabel = "time since deployment [s]";
        po.ylabel = figs[k].yl;
        po.markers = mk;
        po.n_markers = nm;
        cs_plot_xy_opts(path, &po, &se, 1);
    }
    free(t), free(v), free(z), free(fd), free(sf), free(vz);
    return rc;
}

int cs_mission_run_2dof(const cs_model *m, const cs_mission_opts *o, cs_mission_result *res)
{
    cs_summary *s = &res->summary;
    if (strcmp(o->firmware, "none") != 0) {
        snprintf(res->message, sizeof res->message,
                 "--dynamics 2dof supports only --firmware none");
        return 2;
    }
    cs_2dof_input in;
    cs_2dof_input_default(m, &in);
    cs_2dof_result r;
    double w0 = cs_wall_now();
    if (cs_2dof_run(m, &in, &r)) {
        snprintf(s->status, sizeof s->status, "diverged");
        snprintf(s->message, sizeof s->message, "2-DOF integration produced a non-finite state");
    }
    double wall = cs_wall_now() - w0;
    fill_summary(m, &in, &r, wall, s);
    int io = 0;
    if (o->out_dir && (o->files & CS_MF_TRAJECTORY)) io |= write_trajectory(m, &r, o->out_dir);
    if (o->out_dir && (o->files & CS_MF_PLOTS) && !io) io |= write_plots(&r, s, o->out_dir);
    cs_2dof_free(&r);
    if (io) return -1;
    return strcmp(s->status, "ok") ? 1 : 0;
}
