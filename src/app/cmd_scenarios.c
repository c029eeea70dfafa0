/* chutesim scenarios: the recovery system over a test matrix modelled on ASTM F3322
 * (flight states x failures x minimum / maximum take-off mass x calm / wind / turbulence,
 * automatic and manual release, the 3 s fall shock-load case), with the firmware in the loop
 * (SIL or PIL) and the lumped dynamics. Each row states what must happen (deploy or not, the
 * firmware's trigger, safe / unsafe / still flying) and passes when the run shows exactly
 * that; rows that are unsafe by physics (too low to inflate) or by a known limit of the
 * firmware (a tumbling airframe is not in free fall) are expected "unsafe", not hidden. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "fwlink_trigger.h"
#include "outdir.h"
#include "run.h"
#include "sim.h"
#include "summary.h"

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
    "  GPS loss, so the gps_loss rows expect no deployment. Exit 1 if any row fails.\n";

enum { OUT_SAFE = 0, OUT_UNSAFE, OUT_FLYING };
static const char *k_outcome[] = {"safe", "unsafe", "flying"};
enum { W_CALM = 0, W_WIND, W_TURB };
static const char *k_wind[] = {"calm", "5 m/s", "5 m/s + moderate turbulence"};

/* A landing is safe when the canopy was fully inflated above the ground and the vertical
 * descent over the last second (steady_descent_mps) is at most 1.5 x the design descent
 * speed (design.descent_speed_mps, paper 1.2: 4 m/s). The horizontal drift with the wind
 * is in landing_speed_mps / impact_energy_J, reported with its FAA category. */
#define SAFE_LANDING_FACTOR 1.5

typedef struct {
    const char *name, *state, *failure; /* failure word of the row (freefall_3s is a motor
                                           failure with a manual release 3 s later) */
    double mass_kg;
    int wind;
    double alt_m;
    int expect_deploy;
    const char *expect_trigger; /* firmware trigger word when a deployment is expected */
    int expect_outcome;
    double operator_after_s;    /* the operator moves the RC switch this long after the
                                   failure (< 0: never); the firmware's 0.5 s persistence
                                   follows */
    const char *extra;          /* further overrides "s.k=v s.k=v" */
    const char *why;
} scen;

/* The failure comes at 8 s: the board has booted (1 s) and armed on GPS ground speed
 * (>= 4 m/s for 3 s) by ~4.5 s, and the free-fall hold-off (1 s after arming) is over. */
#define T_FAIL 8.0

static const scen k_rows[] = {
    /* no failure: the board must stay quiet (no false deployment) */
    {"cruise_none_calm_min", "cruise", "none", 3.5, W_CALM, 100, 0, "none", OUT_FLYING, -1, NULL,
     "nominal cruise: no trigger may fire"},
    {"cruise_none_turb_max", "cruise", "none", 5.0, W_TURB, 100, 0, "none", OUT_FLYING, -1, NULL,
     "nominal cruise in moderate turbulence and sensor noise: no false deployment"},
    {"turn_none_turb_min", "turn", "none", 3.5, W_TURB, 80, 0, "none", OUT_FLYING, -1, NULL,
     "30 deg banked turn (1.15 g) in turbulence: no trigger"},
    {"hand_launch_none_max", "hand_launch", "none", 5.0, W_WIND, 60, 0, "none", OUT_FLYING, -1, NULL,
     "hand launch and climb-out: the release's low-g moment must not look like free fall"},
    {"approach_none_calm_max", "approach", "none", 5.0, W_CALM, 80, 0, "none", OUT_FLYING, -1,
     NULL, "descending approach (5 deg): no trigger"},
    /* battery depletion: the firmware's 9.9 V cut with 3 s persistence */
    {"cruise_battery_calm_min", "cruise", "battery", 3.5, W_CALM, 100, 1, "battery", OUT_SAFE, -1, NULL,
     "battery collapse: below 9.9 V for 3 s -> relay -> 500 ms -> servo"},
    {"cruise_battery_wind_max", "cruise", "battery", 5.0, W_WIND, 100, 1, "battery", OUT_SAFE, -1, NULL,
     "battery collapse at maximum mass, downwind"},
    {"climb_battery_turb_max", "climb", "battery", 5.0, W_TURB, 60, 1, "battery", OUT_SAFE, -1, NULL,
     "battery collapse in the climb, in turbulence"},
    {"turn_battery_wind_min", "turn", "battery", 3.5, W_WIND, 80, 1, "battery", OUT_SAFE, -1, NULL,
     "battery collapse in a banked turn"},
    {"approach_battery_calm_max", "approach", "battery", 5.0, W_CALM, 80, 1, "battery", OUT_SAFE, -1, NULL,
     "battery collapse on the approach (descending 5 deg)"},
    /* motor failure: the airframe tumbles */
    {"cruise_motor_calm_min", "cruise", "motor", 3.5, W_CALM, 100, 1, "tumble", OUT_SAFE, -1, NULL,
     "a tumbling airframe's drag keeps |a| at 0.5-1 g (no free fall), but its specific force "
     "turns at hundreds of deg/s in body axes: the tumble detector releases"},
    {"cruise_motor_operator_wind_max", "cruise", "motor", 5.0, W_WIND, 100, 1, "tumble", OUT_SAFE, 1.5,
     NULL, "tumble; the tumble detector releases before the operator's switch 1.5 s later"},
    {"climb_motor_operator_turb_min", "climb", "motor", 3.5, W_TURB, 60, 1, "tumble", OUT_SAFE, 1.5,
     NULL, "tumble in the climb, turbulence: the tumble detector releases before the operator"},
    {"cruise_drop_clean_max", "cruise", "motor", 5.0, W_CALM, 100, 1, "freefall", OUT_SAFE, -1,
     "uav.tumble_cd=0.05", "motor stop of a low-drag airframe (C_D 0.05): a true free fall, "
     "detected after 553 ms below 0.3 g"},
    /* F3322 free-fall shock-load case: 3 s of uncontrolled fall before the release */
    {"freefall_3s_calm_max", "cruise", "freefall_3s", 5.0, W_CALM, 120, 1, "tumble", OUT_SAFE, 2.5,
     NULL, "F3322 shock load: motor failure, manual release planned after 3 s of fall (switch at "
     "2.5 s + 0.5 s persistence); the tumble detector now releases within ~0.6 s"},
    {"freefall_3s_calm_min", "cruise", "freefall_3s", 3.5, W_CALM, 120, 1, "tumble", OUT_SAFE, 2.5,
     NULL, "F3322 shock load at minimum mass (the tumble detector now releases within ~0.6 s)"},
    /* fly-away: straight away from home past the 300 m geofence */
    {"cruise_flyaway_calm_min", "cruise", "flyaway", 3.5, W_CALM, 100, 1, "geofence", OUT_SAFE, -1, NULL,
     "fly-away: beyond 300 m from home (set at arming) for 2 s"},
    {"cruise_flyaway_wind_max", "cruise", "flyaway", 5.0, W_WIND, 100, 1, "geofence", OUT_SAFE, -1, NULL,
     "fly-away downwind at 17 m/s ground speed"},
    {"climb_flyaway_turb_max", "climb", "flyaway", 5.0, W_TURB, 60, 1, "geofence", OUT_SAFE, -1, NULL,
     "climbing fly-away in turbulence: radius (or ceiling) breach"},
    /* operator (manual release) */
    {"cruise_operator_calm_min", "cruise", "operator", 3.5, W_CALM, 100, 1, "operator", OUT_SAFE, -1, NULL,
     "RC switch > 1800 us for 0.5 s"},
    {"turn_operator_turb_max", "turn", "operator", 5.0, W_TURB, 80, 1, "operator", OUT_SAFE, -1, NULL,
     "manual release in a banked turn, in turbulence"},
    {"approach_operator_wind_min", "approach", "operator", 3.5, W_WIND, 80, 1, "operator", OUT_SAFE, -1, NULL,
     "manual release on the approach, downwind"},
    {"hand_launch_operator_calm_max", "hand_launch", "operator", 5.0, W_CALM, 60, 1, "operator", OUT_SAFE, -1,
     NULL, "low: release in the climb-out at ~18 m AGL; the ~12 m from the door to full "
     "inflation still fit (fully open at ~7 m AGL)"},
    {"cruise_operator_low_min", "cruise", "operator", 3.5, W_CALM, 8, 1, "operator", OUT_UNSAFE, -1, NULL,
     "deliberately low: 8 m AGL is below the height needed to inflate: unsafe by physics"},
    /* GPS loss: the firmware's default policy (gps_loss_policy = 0) ignores it */
    {"cruise_gps_loss_calm_min", "cruise", "gps_loss", 3.5, W_CALM, 100, 0, "none", OUT_FLYING, -1, NULL,
     "GPS lost: the default firmware policy ignores it (no deployment; the aircraft flies on)"},
    {"turn_gps_loss_turb_max", "turn", "gps_loss", 5.0, W_TURB, 80, 0, "none", OUT_FLYING, -1, NULL,
     "GPS lost in a turn with turbulence: ignored by policy; no false trigger from the lost fix"},
};
#define N_ROWS (sizeof k_rows / sizeof k_rows[0])

/* The scenario's operator: a wrapper around the firmware trigger that moves the RC switch
 * (the operator is an input of the test, like the failure; the firmware still decides). */
typedef struct {
    cs_trigger *inner;
    double switch_s; /* RC switch to deploy at this time (NaN: never) */
} op_ctx;

static int op_poll(void *vctx, const cs_sim_truth *tr, double t_s, cs_actuators *out)
{
    op_ctx *c = vctx;
    cs_sim_truth t2 = *tr;
    if (!isnan(c->switch_s) && t_s >= c->switch_s) {
        t2.rc_deploy = 1;
        t2.rc_pulse_us = 2000;
    }
    return c->inner->poll(c->inner->ctx, &t2, t_s, out);
}

typedef struct {
    int deployed, landed, ran, status_ok;
    char trigger[16], fw_trigger[16], faa[32], status[16];
    double latency_s, altitude_loss_m, landing_speed_mps, impact_energy_J;
    double fail_alt_m, fail_t_s, servo_open_s, deploy_time_s, full_inflation_alt_m;
    double peak_force_N, sim_time_s, wall_s;
    int outcome;
} row_result;

static int apply(cs_model *m, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int apply(cs_model *m, const char *fmt, ...)
{
    char a[256], err[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a, sizeof a, fmt, ap);
    va_end(ap);
    if (cs_model_set(m, a, err, sizeof err)) {
        fprintf(stderr, "chutesim scenarios: %s\n", err);
        return 2;
    }
    return 0;
}

/* The row's model: the base model with the row's overrides. 0 or 2. */
static int row_model(const cs_model *base, const scen *r, cs_model *m)
{
    *m = *base;
    const char *fail = !strcmp(r->failure, "freefall_3s") ? "motor" : r->failure;
    int e = 0;
    e |= apply(m, "scenario.flight_state=%s", r->state);
    e |= apply(m, "scenario.failure=%s", fail);
    e |= apply(m, "scenario.failure_time_s=%g", T_FAIL);
    e |= apply(m, "scenario.altitude_m=%g", r->alt_m);
    e |= apply(m, "scenario.flight_path_deg=0");
    /* rows without a deployment end while the aircraft is still inside the 300 m geofence
     * (a straight flight leaves it ~30 s after arming); the turn loiters on a 25 m circle */
    int quiet = !strcmp(r->failure, "none") || !strcmp(r->failure, "gps_loss");
    e |= apply(m, "scenario.duration_s=%g",
               !quiet ? 150.0 : !strcmp(r->state, "turn") || !strcmp(r->failure, "gps_loss") ? 60.0 : 25.0);
    /* in wind the aircraft takes off and flies into it (wind from 270, heading 270) */
    e |= apply(m, "wind.direction_deg=270");
    e |= apply(m, "scenario.heading_deg=%g", r->wind == W_CALM ? 90.0 : 270.0);
    e |= apply(m, "uav.mass_kg=%g", r->mass_kg);
    e |= apply(m, "wind.speed_mps=%g", r->wind == W_CALM ? 0.0 : 5.0);
    e |= apply(m, "wind.turbulence=%s", r->wind == W_TURB ? "moderate" : "none");
    e |= apply(m, "sim.log_hz=10");
    if (r->extra) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", r->extra);
        for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) e |= apply(m, "%s", tok);
    }
    snprintf(m->name, sizeof m->name, "%s", base->name);
    return e ? 2 : 0;
}

/* Runs one row into dir (created). 0 ok (result filled), 2 input error, -1 I/O error. */
static int run_row(const cs_model *base, const scen *r, const char *firmware, const char *dir,
                   row_result *res)
{
    memset(res, 0, sizeof *res);
    cs_model m;
    if (row_model(base, r, &m)) return 2;
    char err[512];
    cs_trigger fw;
    if (cs_fw_trigger_create(&m, firmware, &fw, err, sizeof err)) {
        fprintf(stderr, "chutesim scenarios: --firmware %s: %s\n", firmware, err);
        return 2;
    }
    op_ctx oc = {&fw, r->operator_after_s >= 0 ? T_FAIL + r->operator_after_s : NAN};
    cs_trigger op = {fw.name, op_poll, &oc};
    cs_sim_options opt;
    cs_sim_options_default(&opt);
    opt.dynamics = "lumped";
    opt.trigger = &op;
    opt.keep_log = 0;
    cs_sim *sim = cs_sim_create(&m, &opt, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "chutesim scenarios: %s: %s\n", r->name, err);
        cs_fw_trigger_destroy(&fw);
        return 2;
    }
    double w0 = cs_wall_now();
    res->fail_alt_m = NAN;
    int st;
    while ((st = cs_sim_step(sim)) == 0)
        if (isnan(res->fail_alt_m) && cs_sim_time(sim) >= T_FAIL - 1e-9)
            res->fail_alt_m = cs_sim_state(sim)->pos[2];
    res->wall_s = cs_wall_now() - w0;
    cs_summary s;
    cs_summary_init(&s);
    snprintf(s.model, sizeof s.model, "%s", m.name);
    snprintf(s.dynamics, sizeof s.dynamics, "lumped");
    snprintf(s.firmware, sizeof s.firmware, "%s", firmware);
    s.seed = m.sim_seed;
    cs_sim_fill_summary(sim, &s);
    s.wall_time_s = res->wall_s;
    s.real_time_factor = res->wall_s > 0 ? s.sim_time_s / res->wall_s : NAN;
    cs_sim_destroy(sim);

    res->ran = 1;
    res->status_ok = !strcmp(s.status, "ok");
    snprintf(res->status, sizeof res->status, "%s", s.status);
    res->deployed = s.deployed;
    res->landed = s.landed;
    snprintf(res->trigger, sizeof res->trigger, "%s", s.deploy_trigger);
    snprintf(res->fw_trigger, sizeof res->fw_trigger, "%s", cs_fw_trigger(cs_fw_trigger_fw(&fw)));
    res->fail_t_s = s.failure_time_s;
    if (isnan(res->fail_t_s)) res->fail_alt_m = NAN;
    res->servo_open_s = cs_fw_trigger_event_time(&fw, "deploy");
    res->latency_s = !isnan(res->servo_open_s) && !isnan(res->fail_t_s)
                         ? res->servo_open_s - res->fail_t_s
                         : NAN;
    res->deploy_time_s = s.deploy_time_s;
    res->full_inflation_alt_m = s.full_inflation_altitude_m;
    res->altitude_loss_m = res->fail_alt_m - s.full_inflation_altitude_m;
    res->landing_speed_mps = s.landed ? s.landing_speed_mps : NAN;
    res->impact_energy_J = s.landed ? s.impact_energy_J : NAN;
    snprintf(res->faa, sizeof res->faa, "%s", cs_faa_category(res->impact_energy_J));
    res->peak_force_N = s.peak_opening_force_N;
    res->sim_time_s = s.sim_time_s;
    if (!s.landed)
        res->outcome = OUT_FLYING;
    else if (s.deployed && isfinite(s.full_inflation_altitude_m) &&
             s.full_inflation_altitude_m > 0 &&
             s.steady_descent_mps <= SAFE_LANDING_FACTOR * m.design_descent_speed_mps)
        res->outcome = OUT_SAFE;
    else
        res->outcome = OUT_UNSAFE;

    /* the row's directory: summary.json, firmware_events.csv, model.ini */
    int io = cs_mkdirs(dir);
    char path[1400];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    cJSON *j = cs_summary_json(&s);
    io |= cs_json_write(path, j);
    cJSON_Delete(j);
    snprintf(path, sizeof path, "%s/firmware_events.csv", dir);
    io |= cs_fw_trigger_write_events(&fw, path);
    snprintf(path, sizeof path, "%s/model.ini", dir);
    FILE *f = fopen(path, "w");
    if (f) {
        cs_model_write_ini(f, &m);
        fclose(f);
    } else {
        io = -1;
    }
    cs_fw_trigger_destroy(&fw);
    return io ? -1 : 0;
}

static int row_pass(const scen *r, const row_result *x)
{
    if (!x->ran || !x->status_ok) return 0;
    if (x->deployed != r->expect_deploy) return 0;
    if (r->expect_deploy && strcmp(x->trigger, r->expect_trigger) != 0) return 0;
    if (!r->expect_deploy && strcmp(x->fw_trigger, "none") != 0) return 0; /* no false trigger */
    return x->outcome == r->expect_outcome;
}

static cJSON *row_json(const scen *r, const row_result *x, int pass)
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
    cJSON_AddBoolToObject(o, "pass", pass);
    char why[600];
    if (pass)
        snprintf(why, sizeof why, "%s", r->why);
    else if (!x->ran || !x->status_ok)
        snprintf(why, sizeof why, "FAILED: run status %s; %s", x->ran ? x->status : "not run", r->why);
    else
        snprintf(why, sizeof why,
                 "FAILED: expected %s%s%s, %s; got %s%s%s, %s (firmware trigger %s); %s",
                 r->expect_deploy ? "deploy by " : "no deployment", r->expect_deploy ? r->expect_trigger : "",
                 "", k_outcome[r->expect_outcome], x->deployed ? "deploy by " : "no deployment",
                 x->deployed ? x->trigger : "", "", k_outcome[x->outcome], x->fw_trigger, r->why);
    cJSON_AddStringToObject(o, "why", why);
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
    cs_json_add_real(o, "wall_time_s", x->wall_s);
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
    int sel[N_ROWS], nsel = 0;
    for (size_t i = 0; i < N_ROWS; i++)
        if (!c.only || !strcmp(c.only, k_rows[i].name)) sel[nsel++] = (int)i;
    if (!nsel) {
        fprintf(stderr, "chutesim scenarios: --only %s: unknown scenario (allowed:", c.only);
        for (size_t i = 0; i < N_ROWS; i++) fprintf(stderr, "%s%s", i ? "|" : " ", k_rows[i].name);
        fprintf(stderr, ")\n");
        return 2;
    }
    cs_model m;
    if (cs_cli_load_model(&c, &m)) return 2;
    {   /* validate every selected row's overrides and the firmware before any output */
        cs_model t;
        for (int k = 0; k < nsel; k++)
            if (row_model(&m, &k_rows[sel[k]], &t)) return 2;
        cs_trigger fw;
        char err[512];
        if (cs_fw_trigger_create(&m, c.firmware, &fw, err, sizeof err)) {
            fprintf(stderr, "chutesim scenarios: --firmware %s: %s\n", c.firmware, err);
            return 2;
        }
        cs_fw_trigger_destroy(&fw);
    }
    char outd[1024], err[1024];
    if (c.out_dir)
        snprintf(outd, sizeof outd, "%s", c.out_dir);
    else
        snprintf(outd, sizeof outd, "renders/%s-scenarios", m.name);
    cs_outdir o;
    if (cs_outdir_begin(&o, outd, c.force, err, sizeof err)) {
        fprintf(stderr, "chutesim scenarios: %s\n", err);
        return 2;
    }
    const char *je = getenv("CHUTESIM_JOBS");
    int jobs = je && atoi(je) > 0 ? atoi(je) : 2;
    row_result *res = calloc(N_ROWS, sizeof *res);
    int rc_input = 0, io_err = 0;
    /* workers: up to `jobs` child processes, each runs one row and sends its result back */
    int next = 0, done = 0, running = 0;
    pid_t pids[64];
    int fds[64], rows_of[64];
    if (jobs > 64) jobs = 64;
    cs_progress("scenarios", 0, 0);
    while (done < nsel) {
        while (running < jobs && next < nsel) {
            int p[2];
            int idx = sel[next];
            char dir[1400];
            snprintf(dir, sizeof dir, "%s/%s", o.stage_dir, k_rows[idx].name);
            if (jobs == 1 || pipe(p) != 0) { /* in-process */
                int e = run_row(&m, &k_rows[idx], c.firmware, dir, &res[idx]);
                if (e == 2) rc_input = 1;
                if (e < 0) io_err = 1;
                next++;
                done++;
                cs_progress("scenarios", (double)done / nsel, done == nsel);
                continue;
            }
            fflush(NULL);
            pid_t pid = fork();
            if (pid == 0) {
                close(p[0]);
                row_result x;
                int e = run_row(&m, &k_rows[idx], c.firmware, dir, &x);
                int code = e == 2 ? 2 : e < 0 ? 3 : 0;
                ssize_t wr = write(p[1], &x, sizeof x);
                close(p[1]);
                _exit(wr == (ssize_t)sizeof x ? code : 4);
            }
            close(p[1]);
            if (pid < 0) {
                close(p[0]);
                jobs = 1;
                continue;
            }
            pids[running] = pid;
            fds[running] = p[0];
            rows_of[running] = idx;
            running++;
            next++;
        }
        if (!running) continue;
        /* wait for any worker */
        int status;
        pid_t w = wait(&status);
        int k = 0;
        while (k < running && pids[k] != w) k++;
        if (k == running) continue;
        row_result x;
        if (read_full(fds[k], &x, sizeof x) == 0) res[rows_of[k]] = x;
        close(fds[k]);
        int code = WIFEXITED(status) ? WEXITSTATUS(status) : 5;
        if (code == 2) rc_input = 1;
        if (code == 3) io_err = 1;
        pids[k] = pids[running - 1];
        fds[k] = fds[running - 1];
        rows_of[k] = rows_of[running - 1];
        running--;
        done++;
        cs_progress("scenarios", (double)done / nsel, done == nsel);
    }
    if (rc_input) {
        cs_outdir_abort(&o);
        free(res);
        return 2;
    }
    cJSON *doc = cJSON_CreateObject();
    cJSON_AddStringToObject(doc, "firmware", c.firmware);
    cJSON *rows = cJSON_AddArrayToObject(doc, "rows");
    int passed = 0, failed = 0;
    double wall = 0, simt = 0;
    char table[16384];
    size_t tl = 0;
    tl += snprintf(table + tl, sizeof table - tl,
                   "%-31s %-11s %-8s %-5s %-8s %-6s %-4s %7s %7s %6s %7s %-9s %s\n", "scenario",
                   "trigger", "expect", "mass", "wind", "deploy", "exp", "lat[s]", "dh[m]",
                   "v[m/s]", "E[J]", "outcome", "pass");
    for (int k = 0; k < nsel; k++) {
        const scen *sr = &k_rows[sel[k]];
        const row_result *x = &res[sel[k]];
        int pass = row_pass(sr, x);
        passed += pass;
        failed += !pass;
        wall += x->wall_s;
        simt += x->sim_time_s;
        cJSON_AddItemToArray(rows, row_json(sr, x, pass));
        char lat[16], dh[16], v[16], e[16];
        fmt_num(lat, sizeof lat, "%.2f", x->latency_s);
        fmt_num(dh, sizeof dh, "%.1f", x->altitude_loss_m);
        fmt_num(v, sizeof v, "%.2f", x->landing_speed_mps);
        fmt_num(e, sizeof e, "%.0f", x->impact_energy_J);
        if (tl < sizeof table - 200)
            tl += snprintf(table + tl, sizeof table - tl,
                           "%-31s %-11s %-8s %-5.1f %-8s %-6s %-4s %7s %7s %6s %7s %-9s %s\n",
                           sr->name, x->trigger, sr->expect_deploy ? sr->expect_trigger : "none",
                           sr->mass_kg, sr->wind == W_CALM ? "calm" : sr->wind == W_WIND ? "5m/s" : "turb",
                           x->deployed ? "yes" : "no", sr->expect_deploy ? "yes" : "no", lat, dh, v, e,
                           k_outcome[x->outcome], pass ? "PASS" : "FAIL");
    }
    cJSON_AddNumberToObject(doc, "passed", passed);
    cJSON_AddNumberToObject(doc, "failed", failed);
    char path[1300];
    cs_outdir_path(&o, "scenarios.json", path, sizeof path);
    if (cs_json_write(path, doc)) io_err = 1;
    cs_outdir_path(&o, "scenarios.txt", path, sizeof path);
    {
        char tmp[1400];
        FILE *f = cs_file_open(path, tmp, sizeof tmp);
        if (f) {
            fputs(table, f);
            if (cs_file_commit(f, tmp, path)) io_err = 1;
        } else {
            io_err = 1;
        }
    }
    if (io_err || cs_outdir_commit(&o, err, sizeof err)) {
        fprintf(stderr, "chutesim scenarios: cannot write the outputs in %s%s%s\n", o.stage_dir,
                io_err ? "" : ": ", io_err ? "" : err);
        cJSON_Delete(doc);
        free(res);
        return 1;
    }
    if (c.json) {
        char *t = cJSON_Print(doc);
        puts(t);
        free(t);
    } else {
        printf("chutesim scenarios: %s, firmware %s, lumped dynamics, seed %d\n\n%s\n", m.name,
               c.firmware, m.sim_seed, table);
        printf("%d passed, %d failed; %.0f s simulated in %.1f s of CPU (%.0fx real time)\n",
               passed, failed, simt, wall, wall > 0 ? simt / wall : 0.0);
        for (int k = 0; k < nsel; k++) {
            cJSON *it = cJSON_GetArrayItem(rows, k);
            if (!cJSON_IsTrue(cJSON_GetObjectItem(it, "pass")))
                printf("  %s: %s\n", k_rows[sel[k]].name,
                       cJSON_GetObjectItem(it, "why")->valuestring);
        }
        printf("outputs in %s/\n", o.final_dir);
    }
    cJSON_Delete(doc);
    free(res);
    return failed ? 1 : 0;
}
