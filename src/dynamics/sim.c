/* Simulation core: fixed-step loop, events, environment, UAV, trigger, touchdown, guard. */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "atmosphere.h"
#include "inflation.h"
#include "turbulence.h"
#include "twodof.h"
#include "uav.h"
#include "vec3.h"
#include "wind.h"

static const char *k_events[CS_EV_COUNT] = {"failure",   "detection",    "motor_cut",
                                            "door_open", "pack_ejection", "line_stretch",
                                            "full_inflation", "touchdown", "line_overload"};
static const char *k_phases[] = {"cruise", "failure", "deploying", "inflating", "descent", "landed"};

const char *cs_event_name(int ev) { return ev >= 0 && ev < CS_EV_COUNT ? k_events[ev] : "?"; }
const char *cs_phase_name(int ph) { return ph >= 0 && ph <= CS_PH_LANDED ? k_phases[ph] : "?"; }

/* environment with caches (density, mean wind per altitude band) */
typedef struct {
    cs_sim_env e; /* first: the dynamics see this */
    double rho_alt, rho, drho;
    double w_alt[2], w_speed[2];
    int w_next;
    double dir[2];  /* unit vector the wind blows TO */
    double gust_s;  /* (1-cos) gust speed this step */
} sim_env;

struct cs_sim {
    const cs_model *m;
    cs_sim_options o;
    sim_env env;
    cs_turbulence turb;
    const cs_dyn_ops *ops;
    void *dyn;
    cs_uav uav;
    cs_timer_trigger timer_ctx;
    cs_trigger timer;
    const cs_trigger *trig;
    cs_actuators act;
    cs_dyn_input in;
    cs_dyn_sample st;
    double t, dt, t_end;
    long step;
    int phase, finished, status; /* status 0 ok, -1 diverged, -2 trigger error */
    char msg[512];
    /* events */
    double ev_t[CS_EV_COUNT];
    cs_sim_event events[32];
    size_t n_events;
    const char *reason;
    double servo_open_t; /* first time the servo commanded open (NaN) */
    double tf, v_stretch, q_stretch, rho_stretch;
    double deploy_pos[3];
    double fi_alt; /* altitude at full inflation */
    /* results */
    double peak_F, peak_F_t, peak_F_v, peak_T, peak_a2, min_axis_z;
    double td_t, td_v, td_vel[3], td_pos[3];
    double vz_sum, vz_wsum; /* for the steady descent: last second before touchdown */
    double vz_hist[2048];
    int vz_n, vz_i, vz_every, vz_len;
    double wall_s;
    double e_limit;
    /* log */
    cs_sim_row *rows;
    size_t n_rows, cap_rows;
    double *lines_log; /* multibody: per row, lines x (segments + 1) x 3 node coordinates */
    size_t lines_stride, lines_rows, lines_cap;
    double peak_line1; /* multibody: most loaded single line */
    double snatch_T;   /* multibody: peak tension in the first 0.2 s after line stretch */
    double next_log;
};

/* ---- environment ---- */
static double env_density(const cs_sim_env *e, double alt)
{
    sim_env *s = (sim_env *)e;
    if (e->m->env_atmosphere == CS_ATM_CONSTANT) return e->m->env_density_kgpm3;
    /* ISA linearised about a reference altitude refreshed beyond 10 m (relative error
     * < 1e-6: the relative curvature of rho(h) is ~1.4e-8 per m^2) */
    if (fabs(alt - s->rho_alt) > 10.0) {
        s->rho_alt = alt;
        s->rho = cs_atm_density(e->m, alt);
        s->drho = (cs_atm_density(e->m, alt + 0.5) - cs_atm_density(e->m, alt - 0.5));
    }
    return s->rho + s->drho * (alt - s->rho_alt);
}

static void env_wind(const cs_sim_env *e, const double p[3], double out[3])
{
    sim_env *s = (sim_env *)e;
    double sp;
    if (e->m->wind_profile == CS_WIND_CONSTANT) {
        sp = e->m->wind_speed_mps;
    } else {
        /* two-slot cache: the canopy and the payload sit at two altitudes */
        int k = fabs(p[2] - s->w_alt[0]) <= 0.01 ? 0 : fabs(p[2] - s->w_alt[1]) <= 0.01 ? 1 : -1;
        if (k < 0) {
            k = s->w_next;
            s->w_next ^= 1;
            s->w_alt[k] = p[2];
            s->w_speed[k] = cs_wind_mean_speed(e->m, p[2]);
        }
        sp = s->w_speed[k];
    }
    sp += s->gust_s;
    out[0] = sp * s->dir[0] + e->gust[0];
    out[1] = sp * s->dir[1] + e->gust[1];
    out[2] = e->gust[2];
}

/* ---- the timer trigger ---- */
static int timer_poll(void *ctx, const cs_sim_truth *tr, double t, cs_actuators *out)
{
    cs_timer_trigger *c = ctx;
    (void)tr;
    if (t >= c->fire_s - 1e-12) {
        out->relay = 1;
        out->servo_us = c->open_us;
        out->detected = 1;
        out->reason = "timer";
    }
    return 0;
}

void cs_trigger_timer(const cs_model *m, cs_timer_trigger *ctx, cs_trigger *out)
{
    ctx->fire_s = m->scenario_deploy_time_s - m->parachute_door_time_s;
    if (ctx->fire_s < 0) ctx->fire_s = 0;
    ctx->open_us = m->parachute_servo_open_us;
    out->name = "timer";
    out->poll = timer_poll;
    out->ctx = ctx;
}

void cs_sim_options_default(cs_sim_options *o)
{
    memset(o, 0, sizeof *o);
    o->dynamics = "lumped";
    o->quat[0] = 1;
    o->force_mask = CS_F_ALL;
    o->keep_log = 1;
    o->stop_at_touchdown = 1;
}

static void add_event(cs_sim *s, int ev, double t, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#include <stdarg.h>
static void add_event(cs_sim *s, int ev, double t, const char *fmt, ...)
{
    if (!isnan(s->ev_t[ev])) return;
    s->ev_t[ev] = t;
    if (s->n_events < sizeof s->events / sizeof s->events[0]) {
        cs_sim_event *e = &s->events[s->n_events++];
        e->t_s = t;
        e->ev = ev;
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->detail, sizeof e->detail, fmt, ap);
        va_end(ap);
    }
}

cs_sim *cs_sim_create(const cs_model *m, const cs_sim_options *o, char *err, size_t errsz)
{
    cs_sim_options def;
    if (!o) {
        cs_sim_options_default(&def);
        o = &def;
    }
    const cs_dyn_ops *ops = cs_dyn_find(o->dynamics ? o->dynamics : "lumped");
    if (!ops) {
        snprintf(err, errsz, "--dynamics %s: not implemented yet (allowed: lumped)", o->dynamics);
        return NULL;
    }
    cs_sim *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errsz, "out of memory");
        return NULL;
    }
    s->m = m;
    s->o = *o;
    s->ops = ops;
    s->dt = m->sim_step_s;
    s->t_end = o->t_max_s > 0 ? o->t_max_s : m->scenario_duration_s;
    for (int i = 0; i < CS_EV_COUNT; i++) s->ev_t[i] = NAN;
    s->servo_open_t = NAN;
    s->td_t = NAN;
    s->peak_F_t = s->peak_F_v = NAN;
    /* environment */
    s->env.e.m = m;
    s->env.e.density = env_density;
    s->env.e.wind = env_wind;
    s->env.rho_alt = s->env.w_alt[0] = s->env.w_alt[1] = -1e9;
    double dir = m->wind_direction_deg * M_PI / 180;
    s->env.dir[0] = -sin(dir);
    s->env.dir[1] = -cos(dir);
    double hd = m->scenario_heading_deg * M_PI / 180;
    double de = m->wind_speed_mps > 0.1 ? s->env.dir[0] : sin(hd);
    double dn = m->wind_speed_mps > 0.1 ? s->env.dir[1] : cos(hd);
    if (cs_turb_init(&s->turb, m->wind_turbulence, (unsigned long)m->sim_seed, de, dn)) {
        free(s);
        snprintf(err, errsz, "out of memory");
        return NULL;
    }
    /* trigger */
    cs_trigger_timer(m, &s->timer_ctx, &s->timer);
    s->trig = o->trigger ? o->trigger : &s->timer;
    s->act.servo_us = m->parachute_servo_closed_us;
    /* initial state */
    cs_dyn_init di;
    memset(&di, 0, sizeof di);
    di.force_mask = o->force_mask;
    double pos[3], vel[3];
    cs_uav_init(m, &s->uav, pos, vel);
    if (o->start_under_canopy) {
        memcpy(di.pos, o->pos, sizeof di.pos);
        memcpy(di.vel, o->vel, sizeof di.vel);
        memcpy(di.quat, o->quat, sizeof di.quat);
        memcpy(di.omega, o->omega, sizeof di.omega);
        di.under_canopy = 1;
        s->phase = CS_PH_DESCENT;
        s->in.inflation = 1;
        memcpy(s->deploy_pos, o->pos, sizeof s->deploy_pos);
        s->fi_alt = o->pos[2];
    } else {
        memcpy(di.pos, pos, sizeof di.pos);
        memcpy(di.vel, vel, sizeof di.vel);
        double F[3], wd[3] = {0};
        env_wind(&s->env.e, pos, wd);
        di.quat[0] = 1;
        cs_uav tmp = s->uav;
        cs_uav_update(m, &tmp, 0, 0, pos, vel, wd, env_density(&s->env.e, pos[2]), F, di.quat);
        s->phase = CS_PH_CRUISE;
    }
    s->dyn = ops->create(m, &s->env.e, &di, err, errsz);
    if (!s->dyn) {
        cs_turb_free(&s->turb);
        free(s);
        return NULL;
    }
    ops->read(s->dyn, &s->st);
    memcpy(s->st.pos, di.pos, sizeof s->st.pos);
    memcpy(s->st.vel, di.vel, sizeof s->st.vel);
    memcpy(s->st.quat, di.quat, sizeof s->st.quat);
    s->st.spec_force[2] = m->env_gravity_mps2;
    s->st.spec_force_body[2] = m->env_gravity_mps2;
    if (o->start_under_canopy) {
        s->ev_t[CS_EV_DOOR_OPEN] = s->ev_t[CS_EV_LINE_STRETCH] = s->ev_t[CS_EV_FULL_INFLATION] = 0;
        s->ev_t[CS_EV_PACK_EJECT] = 0;
    }
    /* energy guard: far beyond anything the mission can reach */
    double mt = cs_model_total_mass(m), g = m->env_gravity_mps2;
    double v0 = sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]);
    if (o->start_under_canopy)
        v0 = sqrt(o->vel[0] * o->vel[0] + o->vel[1] * o->vel[1] + o->vel[2] * o->vel[2]);
    double h0 = o->start_under_canopy ? o->pos[2] : pos[2];
    s->e_limit = mt * (0.5 * (v0 + 300) * (v0 + 300) + g * (h0 + 1000)) + 0.5 * 1e5;
    s->next_log = 0;
    s->peak_F = s->peak_T = s->peak_a2 = 0;
    s->min_axis_z = 1;
    int nh = (int)(sizeof s->vz_hist / sizeof s->vz_hist[0]);
    s->vz_every = (int)ceil(0.5 / (s->dt * nh));
    if (s->vz_every < 1) s->vz_every = 1;
    s->vz_len = (int)(0.5 / (s->dt * s->vz_every) + 0.5);
    if (s->vz_len > nh) s->vz_len = nh;
    if (s->vz_len < 1) s->vz_len = 1;
    return s;
}

void cs_sim_destroy(cs_sim *s)
{
    if (!s) return;
    if (s->dyn) s->ops->destroy(s->dyn);
    cs_turb_free(&s->turb);
    free(s->rows);
    free(s->lines_log);
    free(s);
}

static void log_row(cs_sim *s, double t, const cs_dyn_sample *d)
{
    if (!s->o.keep_log) return;
    if (s->n_rows == s->cap_rows) {
        size_t nc = s->cap_rows ? 2 * s->cap_rows : 4096;
        cs_sim_row *r = realloc(s->rows, nc * sizeof *r);
        if (!r) return;
        s->rows = r;
        s->cap_rows = nc;
    }
    if (s->ops->line_nodes) {
        int ns, nl = s->ops->line_count(s->dyn, &ns);
        size_t stride = (size_t)nl * (ns + 1) * 3;
        if (s->lines_cap < s->cap_rows) { /* grow with the row buffer, not every row */
            double *nlg = realloc(s->lines_log, s->cap_rows * stride * sizeof *nlg);
            if (!nlg) return;
            s->lines_log = nlg;
            s->lines_cap = s->cap_rows;
        }
        s->lines_stride = stride;
        double *row = s->lines_log + s->n_rows * stride;
        for (int i = 0; i < nl; i++) s->ops->line_nodes(s->dyn, i, row + (size_t)i * (ns + 1) * 3);
        s->lines_rows = s->n_rows + 1;
    }
    cs_sim_row *r = &s->rows[s->n_rows++];
    r->t_s = t;
    r->d = *d;
    r->phase = s->phase;
    env_wind(&s->env.e, d->pos, r->wind);
    r->rho = env_density(&s->env.e, d->pos[2]);
    r->thrust_N = s->uav.thrust_N;
    r->battery_v = s->uav.bat.v_term;
    r->battery_A = s->uav.bat.current_A;
}


static int finite3(const double a[3]) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }

/* Divergence guard: 0 fine, -1 with the diagnostic in s->msg. */
static int guard(cs_sim *s, const cs_dyn_sample *d)
{
    const char *bad = NULL;
    if (d->fault)
        bad = "non-finite force";
    else if (!finite3(d->pos) || !finite3(d->vel) || !finite3(d->omega_body) || !isfinite(d->energy_J))
        bad = "non-finite state";
    else if (d->energy_J > s->e_limit || dot3(d->vel, d->vel) > 500 * 500 ||
             dot3(d->omega_body, d->omega_body) > 1000 * 1000)
        bad = "runaway energy";
    if (!bad) return 0;
    struct {
        const char *name;
        const double *f;
    } src[] = {{"canopy aerodynamics", d->F_canopy},
               {"payload/airframe aerodynamics", d->F_payload},
               {"gravity", d->F_gravity},
               {"added mass", d->F_added}};
    const char *which = "none (state itself)";
    double big = -1;
    if (d->fault) {
        which = d->fault;
        big = NAN;
    } else
    for (size_t i = 0; i < sizeof src / sizeof src[0]; i++) {
        if (!finite3(src[i].f)) {
            which = src[i].name;
            big = INFINITY;
            break;
        }
        double n = norm3(src[i].f);
        if (n > big) {
            big = n;
            which = src[i].name;
        }
    }
    const char *body = s->ev_t[CS_EV_LINE_STRETCH] <= s->t ? "parachute system (lumped body)"
                                                           : "UAV (lumped body)";
    snprintf(s->msg, sizeof s->msg,
             "diverged at t = %.4f s (%s, phase %s): %s; body: %s; largest force: %s (%.3g N); "
             "speed %.3g m/s, rate %.3g rad/s, energy %.3g J; try a smaller sim.step_s",
             s->t, s->o.dynamics, cs_phase_name(s->phase), bad, body, which, big, norm3(d->vel),
             norm3(d->omega_body), d->energy_J);
    return -1;
}

static void fill_truth(const cs_sim *s, cs_sim_truth *tr)
{
    memset(tr, 0, sizeof *tr);
    tr->t_s = s->t;
    memcpy(tr->pos, s->st.pos, sizeof tr->pos);
    memcpy(tr->vel, s->st.vel, sizeof tr->vel);
    memcpy(tr->home, s->uav.home, sizeof tr->home);
    memcpy(tr->spec_force_body, s->st.spec_force_body, sizeof tr->spec_force_body);
    tr->battery_v = s->uav.bat.v_term;
    tr->battery_soc = s->uav.bat.soc;
    tr->motor_current_A = s->uav.bat.current_A;
    tr->rc_deploy = s->uav.rc_deploy;
    tr->rc_pulse_us = s->uav.rc_deploy ? 2000 : 1000;
    tr->gps_valid = s->uav.gps_valid;
    tr->on_ground = s->phase == CS_PH_LANDED;
}

/* the landed state: frozen at the touchdown point */
static void landed_sample(cs_sim *s)
{
    cs_dyn_sample *d = &s->st;
    memcpy(d->pos, s->td_pos, sizeof d->pos);
    memset(d->vel, 0, sizeof d->vel);
    memset(d->omega_body, 0, sizeof d->omega_body);
    memset(d->F_canopy, 0, sizeof d->F_canopy);
    memset(d->F_payload, 0, sizeof d->F_payload);
    memset(d->F_added, 0, sizeof d->F_added);
    d->line_tension_N = 0;
    memset(d->spec_force, 0, sizeof d->spec_force);
    d->spec_force[2] = s->m->env_gravity_mps2;
}

int cs_sim_step(cs_sim *s)
{
    if (s->finished) return s->status ? s->status : 1;
    const cs_model *m = s->m;
    double t = s->t, dt = s->dt;
    if (t >= s->next_log - 1e-9) {
        log_row(s, t, &s->st);
        s->next_log += 1.0 / m->sim_log_hz;
    }
    if (s->phase == CS_PH_LANDED) {
        s->step++;
        s->t = s->step * dt;
        if (s->t >= s->td_t + m->sim_settle_s - 1e-9 || s->t >= s->t_end - 1e-9) {
            log_row(s, s->t, &s->st);
            s->finished = 1;
            return 1;
        }
        return 0;
    }
    cs_dyn_input *in = &s->in;
    in->t_s = t;
    /* environment of this step */
    s->env.e.t_s = t;
    double gs = 0;
    if (m->wind_gust_mps > 0) {
        double tg = t - m->wind_gust_start_s, d = m->wind_gust_duration_s;
        if (tg >= 0 && tg <= d) gs = 0.5 * m->wind_gust_mps * (1 - cos(2 * M_PI * tg / d));
    }
    s->env.gust_s = gs;
    if (m->wind_turbulence != CS_TURB_NONE) {
        double wm[3];
        double zero[3] = {0, 0, 0};
        memcpy(s->env.e.gust, zero, sizeof zero);
        env_wind(&s->env.e, s->st.pos, wm);
        double va[3] = {s->st.vel[0] - wm[0], s->st.vel[1] - wm[1], s->st.vel[2] - wm[2]};
        cs_turb_step(&s->turb, dt, s->st.pos[2], norm3(va), s->env.e.gust);
    }
    int canopy = !isnan(s->ev_t[CS_EV_LINE_STRETCH]);
    /* trigger, actuators */
    /* the timer has nothing left to decide once the door is open */
    int poll = !s->o.start_under_canopy &&
               !(s->trig == &s->timer && !isnan(s->ev_t[CS_EV_DOOR_OPEN]));
    if (poll || (!s->o.start_under_canopy && !canopy)) {
        cs_sim_truth tr;
        fill_truth(s, &tr);
        if (poll && s->trig->poll(s->trig->ctx, &tr, t, &s->act) < 0) {
            snprintf(s->msg, sizeof s->msg, "trigger %s: firmware link error at t = %.3f s",
                     s->trig->name ? s->trig->name : "?", t);
            s->status = -2;
            s->finished = 1;
            return -2;
        }
        if (s->act.detected && isnan(s->ev_t[CS_EV_DETECTION])) {
            s->reason = s->act.reason ? s->act.reason : "timer";
            add_event(s, CS_EV_DETECTION, t, "trigger %s decided: %s", s->trig->name, s->reason);
        }
        if (s->act.relay && !s->uav.relay_cut) {
            s->uav.relay_cut = 1;
            add_event(s, CS_EV_MOTOR_CUT, t, "relay energised, motor power cut");
        }
        int open_cmd = fabs(s->act.servo_us - m->parachute_servo_open_us) <
                       fabs(s->act.servo_us - m->parachute_servo_closed_us);
        if (open_cmd && isnan(s->servo_open_t)) s->servo_open_t = t;
        if (!open_cmd && isnan(s->ev_t[CS_EV_DOOR_OPEN])) s->servo_open_t = NAN;
        if (!isnan(s->servo_open_t) && isnan(s->ev_t[CS_EV_DOOR_OPEN]) &&
            t >= s->servo_open_t + m->parachute_door_time_s - 1e-9) {
            add_event(s, CS_EV_DOOR_OPEN, t, "servo %.0f us since %.3f s, door open at %.1f m",
                      s->act.servo_us, s->servo_open_t, s->st.pos[2]);
            add_event(s, CS_EV_PACK_EJECT, t, "pack ejected at %.1f m/s",
                      m->parachute_eject_speed_mps);
            memcpy(s->deploy_pos, s->st.pos, sizeof s->deploy_pos);
            s->phase = CS_PH_DEPLOYING;
            s->ops->on_event(s->dyn, CS_DYN_EV_DOOR_OPEN, in);
            s->ops->on_event(s->dyn, CS_DYN_EV_PACK_EJECT, in);
        }
        /* line stretch: timed payout, or detected by the model */
        if (!canopy && !isnan(s->ev_t[CS_EV_PACK_EJECT])) {
            int ls = s->ops->detects_line_stretch
                         ? s->st.line_stretched
                         : t >= s->ev_t[CS_EV_PACK_EJECT] + cs_payout_time(m) - 1e-9;
            if (ls) {
                double wd[3];
                env_wind(&s->env.e, s->st.pos, wd);
                double va[3] = {s->st.vel[0] - wd[0], s->st.vel[1] - wd[1], s->st.vel[2] - wd[2]};
                s->v_stretch = norm3(va);
                s->tf = cs_fill_time(m, s->v_stretch);
                s->rho_stretch = env_density(&s->env.e, s->st.pos[2]);
                s->q_stretch = 0.5 * s->rho_stretch * s->v_stretch * s->v_stretch;
                add_event(s, CS_EV_LINE_STRETCH, t, "%.2f m/s air speed, fill time %.2f s, %.1f m",
                          s->v_stretch, s->tf, s->st.pos[2]);
                s->ops->on_event(s->dyn, CS_DYN_EV_LINE_STRETCH, in);
                s->phase = CS_PH_INFLATING;
                canopy = 1;
            }
        }
    }
    /* UAV flight (until the canopy takes over) */
    if (!canopy) {
        double wd[3];
        env_wind(&s->env.e, s->st.pos, wd);
        int was_failed = s->uav.failed;
        in->kinematic = cs_uav_update(m, &s->uav, t, dt, s->st.pos, s->st.vel, wd,
                                      env_density(&s->env.e, s->st.pos[2]), in->uav_force,
                                      in->quat);
        if (s->uav.failed && !was_failed) {
            add_event(s, CS_EV_FAILURE, t, "%s failure at %.1f m, %.1f m/s",
                      cs_uav_failure_name(m->scenario_failure), s->st.pos[2], norm3(s->st.vel));
            if (s->phase == CS_PH_CRUISE) s->phase = CS_PH_FAILURE;
        }
        if (s->uav.tumble_started) {
            s->uav.tumble_started = 0;
            s->ops->on_event(s->dyn, CS_DYN_EV_TUMBLE, in);
        }
        in->inflation = 0;
    } else {
        in->kinematic = 0;
        memset(in->uav_force, 0, sizeof in->uav_force);
        if (s->step % 10 == 0) cs_battery_step(m, &s->uav.bat, 0, 10 * dt); /* avionics only */
        double ts = t - s->ev_t[CS_EV_LINE_STRETCH];
        in->inflation = s->o.start_under_canopy ? 1 : cs_inflation_fraction(m, ts, s->tf);
    }
    /* integrate */
    double prev_pos[3], prev_vel[3];
    memcpy(prev_pos, s->st.pos, sizeof prev_pos);
    memcpy(prev_vel, s->st.vel, sizeof prev_vel);
    s->ops->step(s->dyn, in, dt);
    s->ops->read(s->dyn, &s->st);
    s->step++;
    s->t = s->step * dt;
    cs_dyn_sample *d = &s->st;
    if (guard(s, d)) {
        log_row(s, s->t, d);
        s->status = -1;
        s->finished = 1;
        return -1;
    }
    /* results under canopy */
    if (canopy) {
        double ts = s->t - s->ev_t[CS_EV_LINE_STRETCH];
        if (isnan(s->ev_t[CS_EV_FULL_INFLATION]) && ts >= s->tf - 1e-9) {
            add_event(s, CS_EV_FULL_INFLATION, s->t, "%.1f m altitude, %.2f m/s", d->pos[2],
                      norm3(d->vel));
            s->fi_alt = d->pos[2];
            s->phase = CS_PH_DESCENT;
        }
        /* peaks compared squared (sqrt only when a new peak is found) */
        const double *fc = d->F_canopy, *sf = d->spec_force;
        double F2 = fc[0] * fc[0] + fc[1] * fc[1] + fc[2] * fc[2];
        if (F2 > s->peak_F * s->peak_F) {
            s->peak_F = sqrt(F2);
            s->peak_F_t = ts;
            s->peak_F_v = norm3(d->vel);
        }
        if (d->line_tension_N > s->peak_T) s->peak_T = d->line_tension_N;
        if (s->ops->line_nodes && ts < 0.2 && d->line_tension_N > s->snatch_T)
            s->snatch_T = d->line_tension_N;
        if (s->ops->peak_line_tension) {
            int which = -1;
            s->peak_line1 = s->ops->peak_line_tension(s->dyn, &which);
            int b = s->ops->new_overload(s->dyn);
            if (b >= 0)
                add_event(s, CS_EV_LINE_OVERLOAD, s->t,
                          "line %d at %.0f N, above its %.0f N breaking strength", b,
                          s->ops->line_tension(s->dyn, b), m->parachute_line_strength_N);
        }
        double a2 = sf[0] * sf[0] + sf[1] * sf[1] + sf[2] * sf[2];
        if (a2 > s->peak_a2) s->peak_a2 = a2;
        if (!isnan(s->ev_t[CS_EV_FULL_INFLATION])) {
            if (d->canopy_axis[2] < s->min_axis_z) s->min_axis_z = d->canopy_axis[2];
        } else {
            s->vz_n = s->vz_i = 0; /* the steady descent starts at full inflation */
        }
        /* vertical speed over the last 0.5 s after full inflation, for the steady descent */
        if (s->step % s->vz_every == 0) {
            s->vz_hist[s->vz_i] = -d->vel[2];
            s->vz_i = (s->vz_i + 1) % s->vz_len;
            if (s->vz_n < s->vz_len) s->vz_n++;
        }
    }
    /* touchdown within the step (interpolated) */
    if (s->o.stop_at_touchdown && d->pos[2] <= 0 && prev_pos[2] > 0) {
        double f = prev_pos[2] / (prev_pos[2] - d->pos[2]);
        s->td_t = t + f * dt;
        for (int i = 0; i < 3; i++) {
            s->td_vel[i] = prev_vel[i] + f * (d->vel[i] - prev_vel[i]);
            s->td_pos[i] = prev_pos[i] + f * (d->pos[i] - prev_pos[i]);
        }
        s->td_pos[2] = 0;
        s->td_v = norm3(s->td_vel);
        double E = 0.5 * cs_model_total_mass(m) * s->td_v * s->td_v;
        add_event(s, CS_EV_TOUCHDOWN, s->td_t, "%.2f m/s, %.1f J (%s)", s->td_v, E,
                  cs_faa_category(E));
        s->phase = CS_PH_LANDED;
        s->ops->on_event(s->dyn, CS_DYN_EV_TOUCHDOWN, in);
        /* log the touchdown itself */
        cs_dyn_sample td = *d;
        memcpy(td.pos, s->td_pos, sizeof td.pos);
        memcpy(td.vel, s->td_vel, sizeof td.vel);
        log_row(s, s->td_t, &td);
        landed_sample(s);
        return 0;
    }
    if (s->t >= s->t_end - 1e-9) {
        log_row(s, s->t, d);
        s->finished = 1;
        return 1;
    }
    return 0;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int cs_sim_run(cs_sim *s)
{
    double w0 = wall_now(), last = w0;
    int shown = 0, r = 0;
    while ((r = cs_sim_step(s)) == 0) {
        if (s->o.progress && (s->step & 4095) == 0) {
            double now = wall_now();
            if (now - w0 > 1.0 && now - last > 0.1) {
                last = now;
                shown = 1;
                s->o.progress("simulating", s->t / s->t_end, 0);
            }
        }
    }
    s->wall_s = wall_now() - w0;
    if (shown) s->o.progress("simulating", 1, 1);
    return r < 0 ? 1 : 0;
}

const cs_model *cs_sim_model(const cs_sim *s) { return s->m; }
double cs_sim_time(const cs_sim *s) { return s->t; }
const cs_dyn_sample *cs_sim_state(const cs_sim *s) { return &s->st; }
int cs_sim_phase(const cs_sim *s) { return s->phase; }
const char *cs_sim_message(const cs_sim *s) { return s->msg; }
const cs_sim_row *cs_sim_rows(const cs_sim *s, size_t *n)
{
    *n = s->n_rows;
    return s->rows;
}
const cs_sim_event *cs_sim_events(const cs_sim *s, size_t *n)
{
    *n = s->n_events;
    return s->events;
}

void cs_sim_fill_summary(const cs_sim *s, cs_summary *o)
{
    const cs_model *m = s->m;
    const double *ev = s->ev_t;
    o->deployed = !isnan(ev[CS_EV_DOOR_OPEN]);
    snprintf(o->deploy_trigger, sizeof o->deploy_trigger, "%s",
             o->deployed && s->reason ? s->reason : "none");
    o->failure_time_s = ev[CS_EV_FAILURE];
    o->deploy_time_s = ev[CS_EV_DOOR_OPEN];
    o->line_stretch_time_s = ev[CS_EV_LINE_STRETCH];
    o->full_inflation_time_s = ev[CS_EV_FULL_INFLATION];
    o->deploy_altitude_m = o->deployed ? s->deploy_pos[2] : NAN;
    o->full_inflation_altitude_m = NAN;
    o->fill_time_s = s->tf > 0 ? s->tf : NAN;
    double mt = cs_model_total_mass(m);
    if (!isnan(ev[CS_EV_LINE_STRETCH]) && !s->o.start_under_canopy) {
        o->peak_opening_force_N = s->peak_F;
        o->peak_opening_time_s = s->peak_F_t;
        o->speed_at_peak_mps = s->peak_F_v;
        o->peak_line_tension_N = s->peak_T;
        if (s->ops->peak_line_tension) {
            o->peak_single_line_tension_N = s->peak_line1;
            o->snatch_force_N = s->snatch_T;
        }
        o->peak_payload_accel_g = sqrt(s->peak_a2) / m->env_gravity_mps2;
        o->mass_ratio = cs_mass_ratio(mt, s->rho_stretch, cs_model_cds0(m), s->v_stretch, s->tf);
        o->shock_factor = s->q_stretch > 0 ? s->peak_F / (s->q_stretch * cs_model_cds0(m)) : NAN;
    }
    if (!isnan(ev[CS_EV_FULL_INFLATION])) {
        double c = s->min_axis_z > 1 ? 1 : s->min_axis_z < -1 ? -1 : s->min_axis_z;
        o->max_swing_deg = acos(c) * 180 / M_PI;
        o->full_inflation_altitude_m = s->fi_alt;
    }
    if (s->vz_n > 0) {
        double sum = 0;
        for (int i = 0; i < s->vz_n; i++) sum += s->vz_hist[i];
        o->steady_descent_mps = sum / s->vz_n;
    } else if (!isnan(s->td_t)) {
        o->steady_descent_mps = -s->td_vel[2]; /* touched down before full inflation */
    }
    o->landed = !isnan(s->td_t);
    if (o->landed) {
        o->landing_speed_mps = s->td_v;
        o->impact_energy_J = 0.5 * mt * s->td_v * s->td_v;
        snprintf(o->faa_category, sizeof o->faa_category, "%s", cs_faa_category(o->impact_energy_J));
        double t0 = o->deployed ? ev[CS_EV_DOOR_OPEN] : 0;
        o->time_to_ground_s = s->td_t - t0;
        double dx = s->td_pos[0] - s->deploy_pos[0], dy = s->td_pos[1] - s->deploy_pos[1];
        if (o->deployed || s->o.start_under_canopy) o->drift_m = sqrt(dx * dx + dy * dy);
    }
    o->n_events = 0;
    for (size_t i = 0; i < s->n_events && o->n_events < CS_SUMMARY_MAX_EVENTS; i++) {
        cs_summary_event *e = &o->events[o->n_events++];
        e->t_s = s->events[i].t_s;
        snprintf(e->name, sizeof e->name, "%s", cs_event_name(s->events[i].ev));
        snprintf(e->detail, sizeof e->detail, "%s", s->events[i].detail);
    }
    o->sim_time_s = s->t;
    o->wall_time_s = s->wall_s;
    o->real_time_factor = s->wall_s > 0 ? s->t / s->wall_s : NAN;
    if (s->status == -1) {
        snprintf(o->status, sizeof o->status, "diverged");
        snprintf(o->message, sizeof o->message, "%s", s->msg);
    } else if (s->status == -2) {
        snprintf(o->status, sizeof o->status, "error");
        snprintf(o->message, sizeof o->message, "%s", s->msg);
    }
}

const double *cs_sim_lines_log(const cs_sim *s, size_t *stride, int *lines, int *segments)
{
    if (!s->ops->line_count || !s->lines_log) return NULL;
    if (stride) *stride = s->lines_stride;
    int ns, nl = s->ops->line_count(s->dyn, &ns);
    if (lines) *lines = nl;
    if (segments) *segments = ns;
    return s->lines_log;
}
