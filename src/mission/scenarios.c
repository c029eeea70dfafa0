/* The recovery test matrix and its runner. See scenarios.h. */
#include "scenarios.h"

#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "outdir.h"

static const char *k_outcome[] = {"safe", "unsafe", "flying", "not judged"};
static const char *k_wind[] = {"calm", "5 m/s", "5 m/s + moderate turbulence"};

const char *cs_scen_outcome_name(int o) { return o >= 0 && o <= CS_SCEN_OUTSIDE ? k_outcome[o] : "?"; }

static const cs_scen_row k_rows[] = {
    /* no failure: the board must stay quiet (no false deployment) */
    {"cruise_none_calm_min", "cruise", "none", 3.5, CS_SCEN_CALM, 100, 0, "none", CS_SCEN_FLYING, -1, NULL,
     "nominal cruise: no trigger may fire"},
    {"cruise_none_turb_max", "cruise", "none", 5.0, CS_SCEN_TURB, 100, 0, "none", CS_SCEN_FLYING, -1, NULL,
     "nominal cruise in moderate turbulence and sensor noise: no false deployment"},
    {"turn_none_turb_min", "turn", "none", 3.5, CS_SCEN_TURB, 80, 0, "none", CS_SCEN_FLYING, -1, NULL,
     "30 deg banked turn (1.15 g) in turbulence: no trigger"},
    {"hand_launch_none_max", "hand_launch", "none", 5.0, CS_SCEN_WIND, 60, 0, "none", CS_SCEN_FLYING, -1, NULL,
     "hand launch and climb-out: the release's low-g moment must not look like free fall"},
    {"approach_none_calm_max", "approach", "none", 5.0, CS_SCEN_CALM, 80, 0, "none", CS_SCEN_FLYING, -1,
     NULL, "descending approach (5 deg): no trigger"},
    /* battery depletion: the firmware's 9.9 V cut with 3 s persistence */
    {"cruise_battery_calm_min", "cruise", "battery", 3.5, CS_SCEN_CALM, 100, 1, "battery", CS_SCEN_SAFE, -1, NULL,
     "battery collapse: below 9.9 V for 3 s -> relay -> 500 ms -> servo"},
    {"cruise_battery_wind_max", "cruise", "battery", 5.0, CS_SCEN_WIND, 100, 1, "battery", CS_SCEN_SAFE, -1, NULL,
     "battery collapse at maximum mass, downwind"},
    {"climb_battery_turb_max", "climb", "battery", 5.0, CS_SCEN_TURB, 60, 1, "battery", CS_SCEN_SAFE, -1, NULL,
     "battery collapse in the climb, in turbulence"},
    {"turn_battery_wind_min", "turn", "battery", 3.5, CS_SCEN_WIND, 80, 1, "battery", CS_SCEN_SAFE, -1, NULL,
     "battery collapse in a banked turn"},
    {"approach_battery_calm_max", "approach", "battery", 5.0, CS_SCEN_CALM, 80, 1, "battery", CS_SCEN_SAFE, -1, NULL,
     "battery collapse on the approach (descending 5 deg)"},
    /* motor failure: the airframe tumbles */
    {"cruise_tumble_calm_min", "cruise", "tumble", 3.5, CS_SCEN_CALM, 100, 1, "freefall|sink|tumble",
     CS_SCEN_SAFE, -1, NULL,
     "a tumbling airframe's drag keeps |a| at 0.5-1 g (no free fall), but its specific force "
     "turns at hundreds of deg/s in body axes: the tumble detector releases"},
    {"cruise_tumble_operator_wind_max", "cruise", "tumble", 5.0, CS_SCEN_WIND, 100, 1, "tumble", CS_SCEN_SAFE, 1.5,
     NULL, "tumble; the tumble detector releases before the operator's switch 1.5 s later"},
    {"climb_tumble_operator_turb_min", "climb", "tumble", 3.5, CS_SCEN_TURB, 60, 1, "tumble", CS_SCEN_SAFE, 1.5,
     NULL, "tumble in the climb, turbulence: the tumble detector releases before the operator"},
    {"cruise_drop_clean_max", "cruise", "tumble", 5.0, CS_SCEN_CALM, 100, 1, "freefall|sink|tumble",
     CS_SCEN_SAFE, -1,
     "uav.tumble_cd=0.05", "motor stop of a low-drag airframe (C_D 0.05): a true free fall, "
     "detected after 553 ms below 0.3 g"},
    /* F3322 free-fall shock-load case: 3 s of uncontrolled fall before the release */
    {"freefall_3s_calm_max", "cruise", "freefall_3s", 5.0, CS_SCEN_CALM, 120, 1, "tumble", CS_SCEN_SAFE, 2.5,
     NULL, "F3322 shock load: motor failure, manual release planned after 3 s of fall (switch at "
     "2.5 s + 0.5 s persistence); the tumble detector now releases within ~0.6 s"},
    {"freefall_3s_calm_min", "cruise", "freefall_3s", 3.5, CS_SCEN_CALM, 120, 1, "tumble", CS_SCEN_SAFE, 2.5,
     NULL, "F3322 shock load at minimum mass (the tumble detector now releases within ~0.6 s)"},
    /* loss of control (a surface jammed hard over: the departure follows from the airframe's
     * aerodynamics) and a powerless glide, at F3322-style altitudes */
    {"cruise_loc_elevator_calm_min", "cruise", "loss_of_control", 3.5, CS_SCEN_CALM, 110, 1,
     "freefall|sink|tumble", CS_SCEN_SAFE, -1, "airframe.jam_surface=elevator",
     "elevator jammed nose-up: deep stall, sink > 8 m/s at 0.6-1 g (no free fall): the sink "
     "trigger releases"},
    {"cruise_loc_aileron_calm_max", "cruise", "loss_of_control", 5.0, CS_SCEN_CALM, 110, 1,
     "freefall|sink|tumble", CS_SCEN_SAFE, -1, "airframe.jam_surface=aileron",
     "aileron jammed: spiral dive, the fall detector releases"},
    {"loiter_motor_glide_calm_min", "loiter", "motor", 3.5, CS_SCEN_CALM, 100, 1, "operator",
     CS_SCEN_SAFE, -1, NULL,
     "thrust lost in the loiter: a powerless glide is not a fall; the autopilot glides and "
     "asks for the release at guidance.min_glide_alt_m (30 m) through the RC deploy input"},
    /* fly-away: straight away from home past the 300 m geofence */
    {"cruise_flyaway_calm_min", "cruise", "flyaway", 3.5, CS_SCEN_CALM, 100, 1, "geofence", CS_SCEN_SAFE, -1, NULL,
     "fly-away: beyond 300 m from home (set at arming) for 2 s"},
    {"cruise_flyaway_wind_max", "cruise", "flyaway", 5.0, CS_SCEN_WIND, 100, 1, "geofence", CS_SCEN_SAFE, -1, NULL,
     "fly-away downwind at 17 m/s ground speed"},
    {"climb_flyaway_turb_max", "climb", "flyaway", 5.0, CS_SCEN_TURB, 60, 1, "geofence", CS_SCEN_SAFE, -1, NULL,
     "climbing fly-away in turbulence: radius (or ceiling) breach"},
    /* operator (manual release) */
    {"cruise_operator_calm_min", "cruise", "operator", 3.5, CS_SCEN_CALM, 100, 1, "operator", CS_SCEN_SAFE, -1, NULL,
     "RC switch > 1800 us for 0.5 s"},
    {"turn_operator_turb_max", "turn", "operator", 5.0, CS_SCEN_TURB, 80, 1, "operator", CS_SCEN_SAFE, -1, NULL,
     "manual release in a banked turn, in turbulence"},
    {"approach_operator_wind_min", "approach", "operator", 3.5, CS_SCEN_WIND, 80, 1, "operator", CS_SCEN_SAFE, -1, NULL,
     "manual release on the approach, downwind"},
    {"hand_launch_operator_calm_max", "hand_launch", "operator", 5.0, CS_SCEN_CALM, 60, 1, "operator", CS_SCEN_SAFE, -1,
     NULL, "low: release in the climb-out at ~18 m AGL; the ~12 m from the door to full "
     "inflation still fit (fully open at ~7 m AGL)"},
    {"cruise_operator_low_min", "cruise", "operator", 3.5, CS_SCEN_CALM, 8, 1, "operator", CS_SCEN_OUTSIDE, -1,
     NULL, "outside the envelope, not judged: 8 m AGL is below the height the canopy needs "
     "to inflate (chutesim design: minimum deployment altitude)"},
    /* GPS loss: the firmware's default policy (gps_loss_policy = 0) ignores it */
    {"cruise_gps_loss_calm_min", "cruise", "gps_loss", 3.5, CS_SCEN_CALM, 100, 0, "none", CS_SCEN_FLYING, -1, NULL,
     "GPS lost: the default firmware policy ignores it (no deployment; the aircraft flies on)"},
    {"turn_gps_loss_turb_max", "turn", "gps_loss", 5.0, CS_SCEN_TURB, 80, 0, "none", CS_SCEN_FLYING, -1, NULL,
     "GPS lost in a turn with turbulence: ignored by policy; no false trigger from the lost fix"},
};
#define N_ROWS (sizeof k_rows / sizeof k_rows[0])

const cs_scen_row *cs_scen_matrix(size_t *n)
{
    *n = N_ROWS;
    return k_rows;
}

static int apply(cs_model *m, char *err, size_t errsz, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int apply(cs_model *m, char *err, size_t errsz, const char *fmt, ...)
{
    char a[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a, sizeof a, fmt, ap);
    va_end(ap);
    if (cs_model_set(m, a, err, errsz)) return 2;
    return 0;
}

int cs_scen_row_model(const cs_model *base, const cs_scen_row *r, cs_model *m, char *err,
                      size_t errsz)
{
    *m = *base;
    const char *fail = !strcmp(r->failure, "freefall_3s") ? "tumble" : r->failure;
    /* rows without a deployment end while the aircraft is still inside the 300 m geofence
     * (a straight flight leaves it ~30 s after arming); the turn loiters on a 25 m circle */
    int quiet = !strcmp(r->failure, "none") || !strcmp(r->failure, "gps_loss");
    double dur = !quiet ? 150.0
                 : !strcmp(r->state, "turn") || !strcmp(r->failure, "gps_loss") ? 60.0
                                                                                : 25.0;
    /* in wind the aircraft takes off and flies into it (wind from 270, heading 270) */
    int e = 0;
#define SET(...) (e = e ? e : apply(m, err, errsz, __VA_ARGS__))
    SET("scenario.flight_state=%s", r->state);
    SET("scenario.failure=%s", fail);
    SET("scenario.failure_time_s=%g", CS_SCEN_T_FAIL);
    SET("scenario.altitude_m=%g", r->alt_m);
    SET("scenario.flight_path_deg=0");
    SET("scenario.duration_s=%g", dur);
    SET("wind.direction_deg=270");
    SET("scenario.heading_deg=%g", r->wind == CS_SCEN_CALM ? 90.0 : 270.0);
    /* the vehicle's own take-off masses: the row's minimum / maximum is the model's
     * uav.mass_min_kg / uav.mass_max_kg (0 there: the model's uav.mass_kg) */
    double mmin = base->uav_mass_min_kg > 0 ? base->uav_mass_min_kg : base->uav_mass_kg;
    double mmax = base->uav_mass_max_kg > 0 ? base->uav_mass_max_kg : base->uav_mass_kg;
    SET("uav.mass_kg=%.17g", r->mass_kg < CS_SCEN_MASS_SPLIT_KG ? mmin : mmax);
    SET("wind.speed_mps=%g", r->wind == CS_SCEN_CALM ? 0.0 : 5.0);
    SET("wind.turbulence=%s", r->wind == CS_SCEN_TURB ? "moderate" : "none");
    SET("sim.log_hz=10");
    if (r->extra) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", r->extra);
        for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) SET("%s", tok);
    }
#undef SET
    snprintf(m->name, sizeof m->name, "%s", base->name);
    return e ? 2 : 0;
}

int cs_scen_run_row(const cs_model *base, const cs_scen_row *r, const char *firmware,
                    const char *dir, cs_scen_result *res)
{
    memset(res, 0, sizeof *res);
    cs_model m;
    char err[512];
    if (cs_scen_row_model(base, r, &m, err, sizeof err)) {
        res->input_error = 1;
        snprintf(res->message, sizeof res->message, "%s", err);
        return 2;
    }
    if (cs_mkdirs(dir)) return -1;
    cs_mission_opts o;
    cs_mission_opts_default(&o);
    o.dynamics = "lumped";
    o.firmware = firmware;
    o.out_dir = dir;
    o.files = CS_MF_SUMMARY | CS_MF_FW_EVENTS | CS_MF_MODEL_INI;
    o.operator_at_s = r->operator_after_s >= 0 ? CS_SCEN_T_FAIL + r->operator_after_s : NAN;
    o.probe_t_s = CS_SCEN_T_FAIL;
    cs_mission_result mr;
    int rc = cs_mission_run(&m, &o, &mr);
    if (rc == 2) {
        res->input_error = 1;
        snprintf(res->message, sizeof res->message, "%s: %s", r->name, mr.message);
        return 2;
    }
    const cs_summary *s = &mr.summary;
    res->ran = 1;
    res->wall_s = s->wall_time_s;
    res->status_ok = !strcmp(s->status, "ok");
    snprintf(res->status, sizeof res->status, "%s", s->status);
    res->deployed = s->deployed;
    res->landed = s->landed;
    snprintf(res->trigger, sizeof res->trigger, "%s", s->deploy_trigger);
    snprintf(res->fw_trigger, sizeof res->fw_trigger, "%s", mr.fw_trigger);
    res->fail_t_s = s->failure_time_s;
    res->fail_alt_m = isnan(res->fail_t_s) ? NAN : mr.probe_alt_m;
    res->servo_open_s = mr.fw_deploy_cmd_s;
    res->latency_s = !isnan(res->servo_open_s) && !isnan(res->fail_t_s)
                         ? res->servo_open_s - res->fail_t_s
                         : NAN;
    res->deploy_time_s = s->deploy_time_s;
    res->full_inflation_alt_m = s->full_inflation_altitude_m;
    /* the height the recovery used: door open to full inflation (>= 0 whatever the aircraft
     * did before: a climbing fly-away is not negative) */
    res->altitude_loss_m = s->deploy_altitude_m - s->full_inflation_altitude_m;
    res->landing_speed_mps = s->landed ? s->landing_speed_mps : NAN;
    res->impact_energy_J = s->landed ? s->impact_energy_J : NAN;
    snprintf(res->faa, sizeof res->faa, "%s", cs_faa_category(res->impact_energy_J));
    res->peak_force_N = s->peak_opening_force_N;
    res->sim_time_s = s->sim_time_s;
    res->outcome = cs_mission_verdict(&m, &mr.summary);
    for (int i = 0; i < s->n_verdict_reasons; i++) {
        size_t l = strlen(res->reasons);
        snprintf(res->reasons + l, sizeof res->reasons - l, "%s%s", i ? "; " : "", s->verdict_reasons[i]);
    }
    return rc < 0 ? -1 : 0;
}

/* 1 when the word t is one of the '|'-separated words of list */
static int trigger_in(const char *t, const char *list)
{
    size_t n = strlen(t);
    for (const char *p = list; *p;) {
        const char *e = strchr(p, '|');
        size_t l = e ? (size_t)(e - p) : strlen(p);
        if (l == n && !strncmp(p, t, n)) return 1;
        if (!e) break;
        p = e + 1;
    }
    return 0;
}

/* what the firmware should have caught, by the expected trigger */
static const char *missed_what(const char *expect_trigger)
{
    if (trigger_in("freefall", expect_trigger)) return "fall";
    if (!strcmp(expect_trigger, "battery")) return "battery collapse";
    if (!strcmp(expect_trigger, "geofence")) return "fly-away";
    if (!strcmp(expect_trigger, "operator")) return "operator's release";
    return expect_trigger;
}

int cs_scen_judge(const cs_scen_row *r, const cs_scen_result *x, char *why, size_t whysz)
{
    char tmp[8];
    if (!why) why = tmp, whysz = sizeof tmp;
    why[0] = 0;
    if (!x->ran || !x->status_ok) {
        snprintf(why, whysz, "run status %s", x->ran ? x->status : "not run");
        return r->expect_outcome == CS_SCEN_OUTSIDE ? -1 : 0;
    }
    if (r->expect_outcome == CS_SCEN_OUTSIDE) return -1;
    if (!r->expect_deploy) {
        if (x->deployed) {
            snprintf(why, whysz, "false deployment by %s", x->trigger);
            return 0;
        }
        if (strcmp(x->fw_trigger, "none") != 0) {
            snprintf(why, whysz, "false firmware trigger %s", x->fw_trigger);
            return 0;
        }
        return 1;
    }
    if (!x->deployed) {
        snprintf(why, whysz, "firmware missed the %s", missed_what(r->expect_trigger));
        return 0;
    }
    if (!trigger_in(x->trigger, r->expect_trigger)) {
        snprintf(why, whysz, "deployed by %s, expected %s", x->trigger, r->expect_trigger);
        return 0;
    }
    if (x->outcome != CS_SCEN_SAFE) {
        snprintf(why, whysz, "%s", x->reasons[0] ? x->reasons : cs_scen_outcome_name(x->outcome));
        return 0;
    }
    return 1;
}

int cs_scen_pass(const cs_scen_row *r, const cs_scen_result *x) { return cs_scen_judge(r, x, NULL, 0); }

static cJSON *row_json(const cs_scen_row *r, const cs_scen_result *x, int pass, const char *fail)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", r->name);
    cJSON_AddStringToObject(o, "flight_state", r->state);
    cJSON_AddStringToObject(o, "failure", r->failure);
    cJSON_AddNumberToObject(o, "mass_kg", r->mass_kg);
    cJSON_AddStringToObject(o, "wind", k_wind[r->wind]);
    cJSON_AddBoolToObject(o, "expect_deploy", r->expect_deploy);
    cJSON_AddBoolToObject(o, "deployed", x->deployed);
    cJSON_AddStringToObject(o, "trigger", x->ran ? x->trigger : "none");
    cs_json_add_real(o, "latency_s", x->latency_s);
    cs_json_add_real(o, "altitude_loss_m", x->altitude_loss_m);
    cs_json_add_real(o, "landing_speed_mps", x->landing_speed_mps);
    cs_json_add_real(o, "impact_energy_J", x->impact_energy_J);
    if (pass < 0)
        cJSON_AddNullToObject(o, "pass");
    else
        cJSON_AddBoolToObject(o, "pass", pass);
    char why[1200];
    if (pass)
        snprintf(why, sizeof why, "%s", r->why);
    else
        snprintf(why, sizeof why, "FAILED: %s; %s", fail, r->why);
    cJSON_AddStringToObject(o, "why", why);
    cJSON_AddStringToObject(o, "verdict", x->outcome == CS_SCEN_UNSAFE ? "unsafe" : "safe");
    cJSON *vr = cJSON_AddArrayToObject(o, "verdict_reasons");
    if (x->reasons[0]) cJSON_AddItemToArray(vr, cJSON_CreateString(x->reasons));
    /* extras */
    cJSON_AddStringToObject(o, "expect_trigger", r->expect_trigger);
    cJSON_AddStringToObject(o, "expect_outcome", k_outcome[r->expect_outcome]);
    cJSON_AddStringToObject(o, "outcome", k_outcome[x->outcome]);
    cJSON_AddStringToObject(o, "impact_category", x->faa);
    cJSON_AddNumberToObject(o, "altitude_m", r->alt_m);
    cs_json_add_real(o, "failure_time_s", x->fail_t_s);
    cs_json_add_real(o, "failure_altitude_m", x->fail_alt_m);
    cs_json_add_real(o, "servo_open_time_s", x->servo_open_s);
    cs_json_add_real(o, "deploy_time_s", x->deploy_time_s);
    cs_json_add_real(o, "full_inflation_altitude_m", x->full_inflation_alt_m);
    cs_json_add_real(o, "peak_opening_force_N", x->peak_force_N);
    cs_json_add_real(o, "sim_time_s", x->sim_time_s);
    return o;
}

/* Result exchange between a worker process and the parent: the struct itself, through a
 * pipe (same binary, same layout). */
static int read_full(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n) {
        ssize_t k = read(fd, p, n);
        if (k <= 0) return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

static void fmt_num(char *b, size_t n, const char *f, double v)
{
    if (isfinite(v))
        snprintf(b, n, f, v);
    else
        snprintf(b, n, "-");
}

/* The worker pool of cs_scen_run_matrix. */
typedef struct {
    pid_t pid[64];
    int fd[64], row[64];
    int running;
    int input_err, io_err;
    int forwarded; /* the stop signal was forwarded to the workers */
} pool;

/* After SIGINT/SIGTERM: forward the signal once to the running workers (a SIGTERM to the
 * parent alone; a terminal's SIGINT has reached them already, and a second one would kill
 * them at once, which is harmless: the parent removes the whole staging directory). */
static void forward_stop(pool *p)
{
    if (!cs_stop_requested() || p->forwarded) return;
    p->forwarded = 1;
    for (int k = 0; k < p->running; k++) kill(p->pid[k], cs_stop_requested());
}

static void note_code(pool *p, int e)
{
    if (e == 2) p->input_err = 1;
    if (e < 0) p->io_err = 1;
}

/* Starts row idx in a worker (or runs it here when no worker can be made). 1 started, 0 ran
 * in process. */
static int start_row(pool *p, const cs_model *base, const cs_scen_row *row, int idx,
                     const char *firmware, const char *dir, int *jobs, cs_scen_result *res)
{
    int fds[2];
    if (*jobs == 1 || pipe(fds) != 0) {
        note_code(p, cs_scen_run_row(base, row, firmware, dir, &res[idx]));
        return 0;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        cs_scen_result x;
        int e = cs_scen_run_row(base, row, firmware, dir, &x);
        int code = e == 2 ? 2 : e < 0 ? 3 : 0;
        ssize_t wr = write(fds[1], &x, sizeof x);
        close(fds[1]);
        _exit(wr == (ssize_t)sizeof x ? code : 4);
    }
    close(fds[1]);
    if (pid < 0) {
        close(fds[0]);
        *jobs = 1;
        note_code(p, cs_scen_run_row(base, row, firmware, dir, &res[idx]));
        return 0;
    }
    p->pid[p->running] = pid;
    p->fd[p->running] = fds[0];
    p->row[p->running] = idx;
    p->running++;
    return 1;
}

/* Waits for any worker and collects its result. 1 collected, 0 not one of ours. */
static int collect_row(pool *p, cs_scen_result *res)
{
    int status;
    pid_t w;
    while ((w = waitpid(-1, &status, WNOHANG)) == 0) { /* polled: a stop is forwarded at once */
        forward_stop(p);
        usleep(10000);
    }
    int k = 0;
    while (k < p->running && p->pid[k] != w) k++;
    if (k == p->running) return 0;
    cs_scen_result x;
    if (read_full(p->fd[k], &x, sizeof x) == 0) res[p->row[k]] = x;
    close(p->fd[k]);
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : 5;
    if (code == 2) p->input_err = 1;
    if (code == 3) p->io_err = 1;
    p->running--;
    p->pid[k] = p->pid[p->running];
    p->fd[k] = p->fd[p->running];
    p->row[k] = p->row[p->running];
    return 1;
}

int cs_scen_run_matrix(const cs_model *base, const cs_scen_row *rows, const int *sel, int nsel,
                       const char *firmware, const char *stage_dir, int jobs,
                       cs_mission_progress_fn progress, cs_scen_result *res)
{
    pool p;
    memset(&p, 0, sizeof p);
    if (jobs > 64) jobs = 64;
    if (jobs < 1) jobs = 1;
    int next = 0, done = 0;
    if (progress) progress("scenarios", 0, 0);
    while (done < nsel) {
        /* after SIGINT/SIGTERM: no new row; the running ones are told and collected */
        forward_stop(&p);
        if (cs_stop_requested() && !p.running) break;
        while (p.running < jobs && next < nsel && !cs_stop_requested()) {
            int idx = sel[next++];
            char dir[1400];
            snprintf(dir, sizeof dir, "%s/%s", stage_dir, rows[idx].name);
            if (!start_row(&p, base, &rows[idx], idx, firmware, dir, &jobs, res)) {
                done++;
                if (progress) progress("scenarios", (double)done / nsel, done == nsel);
            }
        }
        if (!p.running || !collect_row(&p, res)) continue; /* wait() returns on a signal too */
        done++;
        if (progress) progress("scenarios", (double)done / nsel, done == nsel);
    }
    return p.input_err ? 2 : p.io_err ? -1 : 0;
}

const char *cs_scen_legend(void)
{
    return "\n"
           "columns: trigger = what deployed the canopy (firmware trigger word, none); expect = the\n"
           "  trigger the row requires (fall = freefall|sink|tumble; none = no deployment allowed);\n"
           "  mass = take-off mass [kg]; wind = calm | 5m/s | turb (5 m/s + moderate turbulence);\n"
           "  deploy / exp = deployed / deployment required; lat = failure to servo-open command [s];\n"
           "  dh = height lost from door open to full inflation [m] (the recovery's altitude budget;\n"
           "  - when the canopy never fully inflated); v = touchdown speed over ground [m/s] and\n"
           "  E = impact energy 1/2 m v^2 [J], wind drift included; outcome = the verdict of chutesim\n"
           "  run (safe | unsafe | flying: nothing reached the ground).\n"
           "pass: a row without a failure to act on passes with no deployment and no firmware\n"
           "  trigger; a row with one passes when the expected trigger deployed and the verdict is\n"
           "  safe (deployed, fully inflated before touchdown, E within [safety] impact_energy_max_J).\n"
           "  A failure the firmware missed is a FAIL; n/a = outside the vehicle's envelope, not judged.\n";
}

static const char *wind_short(int w) { return w == CS_SCEN_CALM ? "calm" : w == CS_SCEN_WIND ? "5m/s" : "turb"; }

cJSON *cs_scen_report(const cs_scen_row *rows, const int *sel, int nsel, const cs_scen_result *res,
                      const char *firmware, char *table, size_t tablesz, cs_scen_totals *tot)
{
    cJSON *doc = cJSON_CreateObject();
    cJSON_AddStringToObject(doc, "firmware", firmware);
    cJSON *jrows = cJSON_AddArrayToObject(doc, "rows");
    memset(tot, 0, sizeof *tot);
    size_t tl = 0;
    tl += snprintf(table + tl, tablesz - tl,
                   "%-31s %-11s %-8s %-5s %-8s %-6s %-4s %7s %7s %6s %7s %-9s %s\n", "scenario",
                   "trigger", "expect", "mass", "wind", "deploy", "exp", "lat[s]", "dh[m]",
                   "v[m/s]", "E[J]", "outcome", "pass");
    for (int k = 0; k < nsel; k++) {
        const cs_scen_row *sr = &rows[sel[k]];
        const cs_scen_result *x = &res[sel[k]];
        char fail[600];
        int pass = cs_scen_judge(sr, x, fail, sizeof fail);
        tot->passed += pass == 1;
        tot->failed += pass == 0;
        tot->not_judged += pass < 0;
        tot->wall_s += x->wall_s;
        tot->sim_s += x->sim_time_s;
        cJSON_AddItemToArray(jrows, row_json(sr, x, pass, fail));
        char lat[16], dh[16], v[16], e[16];
        fmt_num(lat, sizeof lat, "%.2f", x->latency_s);
        fmt_num(dh, sizeof dh, "%.1f", x->altitude_loss_m);
        fmt_num(v, sizeof v, "%.2f", x->landing_speed_mps);
        fmt_num(e, sizeof e, "%.0f", x->impact_energy_J);
        if (tl < tablesz - 200)
            tl += snprintf(table + tl, tablesz - tl,
                           "%-31s %-11s %-8s %-5.1f %-8s %-6s %-4s %7s %7s %6s %7s %-9s %s\n",
                           sr->name, x->trigger,
                           !sr->expect_deploy ? "none"
                           : strchr(sr->expect_trigger, '|') ? "fall"
                                                             : sr->expect_trigger,
                           sr->mass_kg, wind_short(sr->wind), x->deployed ? "yes" : "no",
                           sr->expect_deploy ? "yes" : "no", lat, dh, v, e, k_outcome[x->outcome],
                           pass > 0 ? "PASS" : pass < 0 ? "n/a" : "FAIL");
    }
    if (tl < tablesz)
        snprintf(table + tl, tablesz - tl, "%s", cs_scen_legend());
    cJSON_AddNumberToObject(doc, "passed", tot->passed);
    cJSON_AddNumberToObject(doc, "failed", tot->failed);
    cJSON_AddNumberToObject(doc, "not_judged", tot->not_judged);
    return doc;
}
