/* The fixture of fwl_cases (fwl_case.h): synthetic truth (the autopilot's armed output as
 * the simulator's autopilot drives it), one run through the simulator's firmware trigger,
 * SIL and PIL side by side, and the checks of both outcomes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fwl_case.h"

/* PF_CAR and PF_HILL (fwl_case.h). */
static void ground_truth_at(const profile *pf, double t, cs_sim_truth *tr)
{
    tr->spec_force_body[2] = G;
    if (pf->kind == PF_CAR) {
        if (t >= 60) {
            double u = t - 60, ta = 10, x, v;
            v = u < ta ? 2 * u : 20;
            x = u < ta ? u * u : 100 + 20 * (u - ta);
            tr->pos[0] = x;
            tr->pos[2] = 0.02 * x;
            tr->vel[0] = v;
            tr->vel[2] = 0.02 * v;
            tr->spec_force_body[0] = u < ta ? 2 : 0;
            tr->spec_force_body[2] += pf->vib_g * G * sin(2 * M_PI * pf->vib_hz * u);
        }
        return;
    }
    /* PF_HILL */
    double td = PF_HILL_TD_S;
    if (t < 30) return; /* at rest at home */
    /* a circle of 80 m through home (centre 80 m north), 12 m/s: never beyond 160 m */
    double R = 80, w = 12 / R, ua = fmin(t, 90) - 30;
    tr->pos[0] = R * sin(w * ua);
    tr->pos[1] = R * (1 - cos(w * ua));
    if (t < 90) {
        tr->vel[0] = 12 * cos(w * ua);
        tr->vel[1] = 12 * sin(w * ua);
        tr->pos[2] = ua < 10 ? 5 * ua : 50;
        tr->vel[2] = ua < 10 ? 5 : 0;
        return;
    }
    if (t < td) { /* straight down onto the hill */
        tr->pos[2] = 50 - 5 * (t - 90);
        tr->vel[2] = -5;
        return;
    }
    tr->pos[2] = 15;
    tr->on_ground = 1;
    if (pf->unplug_s > 0 && t >= td + pf->unplug_s) tr->battery_v = 0;
    if (pf->gps_off_s >= 0 && t >= td + pf->gps_off_s) tr->gps_valid = 0;
    if (pf->flip_s > 0 && t >= td + pf->flip_s) {
        double u = fmin(1, (t - td - pf->flip_s) / 0.7), a = M_PI * u; /* 257 deg/s */
        tr->spec_force_body[1] = G * sin(a);
        tr->spec_force_body[2] = G * cos(a);
    }
    if (pf->carry_s > 0 && t >= td + pf->carry_s) {
        double u = fmin(t - td - pf->carry_s, 400 / 1.4);
        tr->pos[0] += 1.4 * u;
        tr->vel[0] = u < 400 / 1.4 ? 1.4 : 0;
        tr->spec_force_body[2] += (u < 400 / 1.4 ? 0.2 * G * sin(2 * M_PI * 2 * u) : 0);
    }
    if (pf->vib_g > 0) tr->spec_force_body[2] += pf->vib_g * G * sin(2 * M_PI * pf->vib_hz * (t - td));
}

static void truth_at(const profile *pf, double t, cs_sim_truth *tr)
{
    memset(tr, 0, sizeof *tr);
    if (pf->kind != PF_FLIGHT) {
        tr->t_s = t;
        tr->battery_v = pf->batt_v0;
        tr->rc_pulse_us = 1000;
        tr->gps_valid = 1;
        ground_truth_at(pf, t, tr);
        if (pf->rc_on_s > 0 && t >= (pf->kind == PF_HILL ? PF_HILL_TD_S : 0) + pf->rc_on_s &&
            t < (pf->kind == PF_HILL ? PF_HILL_TD_S : 0) + pf->rc_on_s + pf->rc_len_s)
            tr->rc_pulse_us = 2000;
        tr->autopilot_armed = pf->ap_armed && pf->kind == PF_HILL &&
                              !(t >= PF_HILL_TD_S + pf->ap_disarm_s);
        return;
    }
    tr->t_s = t;
    tr->pos[0] = pf->speed_mps * t;
    tr->vel[0] = pf->speed_mps;
    tr->pos[2] = 50.0;
    tr->spec_force_body[2] = G;
    tr->battery_v = t < pf->batt_step_s ? pf->batt_v0 : pf->batt_v1;
    tr->rc_pulse_us = 1000;
    tr->gps_valid = 1;
    if (pf->fall_s > 0 && t >= pf->fall_s) {
        double u = t - pf->fall_s;
        tr->spec_force_body[2] = 0.0;
        tr->pos[2] = 50.0 - 0.5 * G * u * u;
        tr->vel[2] = -G * u;
    }
    if (pf->land_s > 0 && t >= pf->land_s) {
        double z = 50.0 - 5.0 * (t - pf->land_s);
        tr->pos[0] = pf->speed_mps * pf->land_s;
        tr->vel[0] = 0.0;
        if (z > 0.5) {
            tr->pos[2] = z;
            tr->vel[2] = -5.0;
        } else {
            tr->pos[2] = 0.0;
            tr->on_ground = 1;
        }
    }
    if (pf->rc_on_s > 0 && t >= pf->rc_on_s && t < pf->rc_on_s + pf->rc_len_s)
        tr->rc_pulse_us = 2000;
    /* the autopilot: armed in flight from t = 0, disarmed ap_disarm_s after the landing */
    tr->autopilot_armed = pf->ap_armed;
    if (pf->land_s > 0 && t >= pf->land_s + (50.0 - 0.5) / 5.0 + pf->ap_disarm_s)
        tr->autopilot_armed = 0;
}

void run(const cs_model *m, const char *kind, const profile *pf, double end_s, outcome *o)
{
    cs_trigger trg;
    cs_actuators act;
    cs_sim_truth tr;
    char err[256];
    double t, off_since = -1;
    long k, n = lround(end_s / DT);
    cs_fw_event ev[16];
    int ne, i;
    memset(o, 0, sizeof *o);
    memset(&act, 0, sizeof act);
    o->relay_s = o->servo_s = o->landed_s = -1;
    if (cs_fw_trigger_create(m, kind, &trg, err, sizeof err) != 0) {
        printf("%s: %s\n", kind, err);
        fail();
    }
    for (k = 1; k <= n; k++) {
        t = k * DT;
        truth_at(pf, t, &tr);
        assert_int_equal(trg.poll(trg.ctx, &tr, t, &act), 0);
        if (act.relay && o->relay_s < 0) o->relay_s = t;
        if (act.servo_us > 1500 && o->servo_s < 0) o->servo_s = t;
        if (o->servo_s >= 0 && act.servo_us < 1500) o->servo_closed_after_open = 1;
        if (o->relay_s >= 0) {
            if (!act.relay && off_since < 0) off_since = t;
            if (act.relay && off_since >= 0) {
                if (t - off_since > o->relay_off_after_on_s)
                    o->relay_off_after_on_s = t - off_since;
                off_since = -1;
            }
        }
    }
    if (off_since >= 0 && end_s - off_since > o->relay_off_after_on_s)
        o->relay_off_after_on_s = end_s - off_since;
    o->relay_end = act.relay;
    o->servo_open_end = act.servo_us > 1500;
    snprintf(o->trigger, sizeof o->trigger, "%s", act.reason ? act.reason : "none");
    ne = cs_fw_events(cs_fw_trigger_fw(&trg), ev, 16);
    for (i = 0; i < ne && i < 16; i++) {
        if (!strcmp(ev[i].cause_name, "landed")) o->landed_s = ev[i].t_s;
        strncat(o->causes, ev[i].cause_name, sizeof o->causes - strlen(o->causes) - 2);
        strcat(o->causes, " ");
    }
    printf("  %s: trigger %s relay %.3f s servo %.3f s landed %.3f s | %s\n", kind, o->trigger,
           o->relay_s, o->servo_s, o->landed_s, o->causes);
    cs_fw_trigger_destroy(&trg);
}

int has(const outcome *o, const char *cause)
{
    char w[40];
    snprintf(w, sizeof w, "%s ", cause);
    return strstr(o->causes, w) != NULL;
}

void both(const char *name, const cs_model *m, const profile *pf, double end_s, outcome o[2])
{
    printf("[%s]\n", name);
    run(m, "sil", pf, end_s, &o[0]);
    run(m, "pil", pf, end_s, &o[1]);
    assert_string_equal(o[0].trigger, o[1].trigger);
    assert_int_equal(o[0].relay_s < 0, o[1].relay_s < 0);
    assert_int_equal(o[0].servo_s < 0, o[1].servo_s < 0);
    if (o[0].relay_s >= 0) assert_true(fabs(o[0].relay_s - o[1].relay_s) <= SIL_PIL_TOL_S);
    if (o[0].servo_s >= 0) assert_true(fabs(o[0].servo_s - o[1].servo_s) <= SIL_PIL_TOL_S);
}

profile base(void)
{
    profile p;
    memset(&p, 0, sizeof p);
    p.batt_v0 = p.batt_v1 = 15.6; /* 4S at 3.9 V/cell */
    p.batt_step_s = 1e9;
    p.speed_mps = 12.0;
    p.ap_armed = 1;
    p.ap_disarm_s = 2.0;
    p.gps_off_s = -1;
    return p;
}

cs_model model(void)
{
    cs_model m;
    cs_model_default(&m);
    return m;
}

void fwl_case_init(fwl_case *c)
{
    memset(c, 0, sizeof *c);
    c->m = model();
    c->pf = base();
}

static const char *const side[2] = {"SIL", "PIL"};

void case_both(fwl_case *c, const char *name, double end_s, const char *trigger)
{
    int i;
    both(name, &c->m, &c->pf, end_s, c->o);
    for (i = 0; i < 2; i++)
        if (strcmp(c->o[i].trigger, trigger) != 0)
            fail_msg("%s, %s: trigger %s, want %s", name, side[i], c->o[i].trigger, trigger);
}

void case_relay_within(const fwl_case *c, double lo_s, double hi_s)
{
    int i;
    for (i = 0; i < 2; i++)
        if (!(c->o[i].relay_s > lo_s && c->o[i].relay_s < hi_s))
            fail_msg("%s: relay at %.3f s, want within (%.3f, %.3f) s", side[i], c->o[i].relay_s,
                     lo_s, hi_s);
}

void case_cause(const fwl_case *c, const char *cause, int want)
{
    int i;
    for (i = 0; i < 2; i++)
        if (has(&c->o[i], cause) != want)
            fail_msg("%s: cause %s %s; causes: %s", side[i], cause, want ? "missing" : "logged",
                     c->o[i].causes);
}
