/* Recovery state machine, triggers and outputs. See recovery.h. */
#include "recovery.h"

#include <stddef.h>

/* --- event log --- */

static void log_event(rec_state *st, uint32_t now, uint8_t from, uint8_t to, uint8_t cause)
{
    rec_event *e = &st->events[st->ev_head];
    e->time_ms = now;
    e->from = from;
    e->to = to;
    e->cause = cause;
    st->ev_head = (uint8_t)((st->ev_head + 1U) % REC_EVENT_CAP);
    if (st->ev_count < REC_EVENT_CAP) st->ev_count++;
    if (st->ev_total < 0xFFFFU) st->ev_total++;
}

static void go(rec_state *st, uint32_t now, uint8_t to, uint8_t cause)
{
    log_event(st, now, st->state, to, cause);
    st->state = to;
    st->state_since_ms = now;
}

uint8_t rec_event_count(const rec_state *st)
{
    return st->ev_count;
}

uint8_t rec_event_get(const rec_state *st, uint8_t i, rec_event *ev)
{
    uint8_t idx;
    if (i >= st->ev_count) return 0;
    idx = (uint8_t)((st->ev_head + REC_EVENT_CAP - st->ev_count + i) % REC_EVENT_CAP);
    *ev = st->events[idx];
    return 1;
}

/* --- names --- */

const char *rec_state_name(uint8_t state)
{
    static const char *const names[] = {"boot",      "disarmed", "armed",   "triggered",
                                        "motor_cut", "deploy",   "deployed"};
    return state < sizeof names / sizeof names[0] ? names[state] : "?";
}

const char *rec_cause_name(uint8_t cause)
{
    static const char *const names[] = {
        "none",     "boot_done", "takeoff_accel", "takeoff_speed", "takeoff_climb",
        "battery",  "freefall",  "geofence",      "ceiling",       "operator",
        "gps_loss", "sequence",  "home_set"};
    return cause < sizeof names / sizeof names[0] ? names[cause] : "?";
}

const char *rec_trigger_name(const rec_state *st)
{
    switch (st->first_cause) {
    case REC_CAUSE_BATTERY:
        return "battery";
    case REC_CAUSE_FREEFALL:
        return "freefall";
    case REC_CAUSE_GEOFENCE:
    case REC_CAUSE_CEILING:
        return "geofence";
    case REC_CAUSE_OPERATOR:
        return "operator";
    case REC_CAUSE_GPS_LOSS:
        return "gps_loss";
    default:
        return "none";
    }
}

/* --- persistence with hysteresis (wrap-safe) --- */

/* Enters the condition on `enter`, leaves it on `leave` (hysteresis: between the two the
 * condition keeps its state); returns 1 once it has been active for persist_ms. */
static uint8_t persist_step(rec_persist *ps, uint8_t enter, uint8_t leave, uint32_t now,
                            uint32_t persist_ms)
{
    if (!ps->active) {
        if (enter) {
            ps->active = 1;
            ps->since_ms = now;
        }
    } else if (leave) {
        ps->active = 0;
    }
    return ps->active && rec_elapsed(now, ps->since_ms, persist_ms);
}

static void persist_reset(rec_persist *ps)
{
    ps->active = 0;
    ps->since_ms = 0;
}

/* --- init and GPS feed --- */

void rec_init(const rec_params *p, rec_state *st)
{
    uint8_t *z = (uint8_t *)st;
    size_t i;
    for (i = 0; i < sizeof *st; i++)
        z[i] = 0;
    st->state = REC_ST_BOOT;
    st->first_cause = REC_CAUSE_NONE;
    st->ff_persist_ms = rec_freefall_ms(p->ff_height_cm);
    rec_nmea_init(&st->nmea);
}

static uint8_t good_fix(const rec_params *p, const rec_gps *g)
{
    return g->has_pos_alt && g->quality >= 1 && g->sats >= p->gps_min_sats &&
           g->hdop_x10 <= p->gps_max_hdop_x10;
}

void rec_gps_feed_byte(rec_state *st, uint8_t c)
{
    rec_nmea_result r = rec_nmea_feed(&st->nmea, c, &st->sent);
    if (r == REC_NMEA_GGA) {
        /* fix quality is judged in rec_update (needs the parameters); keep the raw fix */
        st->gps.lat_e7 = st->sent.lat_e7;
        st->gps.lon_e7 = st->sent.lon_e7;
        st->gps.alt_cm = st->sent.alt_cm;
        st->gps.hdop_x10 = st->sent.hdop_x10;
        st->gps.quality = st->sent.quality;
        st->gps.sats = st->sent.sats;
        st->gps.has_pos_alt = st->sent.has_pos && st->sent.has_alt;
        st->gps.new_fix = 1;
    } else if (r == REC_NMEA_RMC && st->sent.rmc_valid && st->sent.has_speed) {
        st->gps.speed_cms = st->sent.speed_cms;
        st->gps.new_speed = 1;
    }
}

/* --- triggers --- */

static uint32_t sq32(uint16_t v)
{
    return (uint32_t)v * v;
}

static void fire(rec_state *st, uint32_t now, uint8_t cause)
{
    go(st, now, REC_ST_TRIGGERED, cause);
    st->first_cause = cause;
    /* the release cannot be skipped once triggered: cut the motors in the same loop */
    go(st, now, REC_ST_MOTOR_CUT, REC_CAUSE_SEQUENCE);
}

static void arm(rec_state *st, uint32_t now, uint8_t cause)
{
    go(st, now, REC_ST_ARMED, cause);
    st->last_fix_ms = now;
    st->home_set = 0;
    persist_reset(&st->p_batt);
    persist_reset(&st->p_ff);
    persist_reset(&st->p_geo);
    persist_reset(&st->p_ceil);
    persist_reset(&st->p_op);
}

/* Take-off cues while DISARMED; arms on the first that persists. */
static void check_takeoff(const rec_params *p, rec_state *st, uint32_t now, uint8_t fix_ok)
{
    uint8_t hi;
    if (p->arm_acc_mg) {
        hi = st->acc_sq_mg2 > sq32(p->arm_acc_mg);
        if (persist_step(&st->p_arm_acc, hi, !hi, now, p->arm_acc_ms)) {
            arm(st, now, REC_CAUSE_TAKEOFF_ACCEL);
            return;
        }
    }
    if (p->arm_speed_cms && st->gps.new_speed) {
        hi = st->gps.speed_cms >= p->arm_speed_cms;
        if (persist_step(&st->p_arm_speed, hi, !hi, now, p->arm_gps_ms)) {
            arm(st, now, REC_CAUSE_TAKEOFF_SPEED);
            return;
        }
    }
    if (fix_ok) {
        if (!st->ground_set) {
            st->ground_set = 1;
            st->ground_alt_cm = st->gps.alt_cm;
        }
        if (p->arm_alt_cm) {
            hi = st->gps.alt_cm - st->ground_alt_cm >= (int32_t)p->arm_alt_cm;
            if (persist_step(&st->p_arm_climb, hi, !hi, now, p->arm_gps_ms))
                arm(st, now, REC_CAUSE_TAKEOFF_CLIMB);
        }
    }
}

/* Triggers while ARMED, in priority order; returns the cause of the first that fires. */
static uint8_t check_triggers(const rec_params *p, rec_state *st, uint32_t now, uint8_t fix_ok)
{
    uint8_t cause = REC_CAUSE_NONE;
    uint8_t enter, leave;
    uint16_t rc = st->rc_us;

    /* operator: RC pulse beyond the threshold; invalid / missing pulses clear it */
    if (p->op_thresh_us) {
        uint8_t valid = rc >= p->rc_min_us && rc <= p->rc_max_us;
        enter = valid && rc > p->op_thresh_us;
        leave = !valid || (uint32_t)rc + p->op_hyst_us <= p->op_thresh_us;
        if (persist_step(&st->p_op, enter, leave, now, p->op_persist_ms))
            cause = REC_CAUSE_OPERATOR;
    }

    /* free fall: |a| below the threshold for sqrt(2h/g), not during the launch hold-off */
    if (p->ff_thresh_mg) {
        if (!rec_elapsed(now, st->state_since_ms, p->ff_holdoff_ms)) {
            persist_reset(&st->p_ff);
        } else {
            enter = st->acc_sq_mg2 < sq32(p->ff_thresh_mg);
            leave = st->acc_sq_mg2 >= sq32((uint16_t)(p->ff_thresh_mg + p->ff_hyst_mg));
            if (persist_step(&st->p_ff, enter, leave, now, st->ff_persist_ms) && !cause)
                cause = REC_CAUSE_FREEFALL;
        }
    }

    /* battery: filtered voltage below the cut-off, cleared above cut + hysteresis */
    enter = st->batt_mv < p->batt_cut_mv;
    leave = (uint32_t)st->batt_mv >= (uint32_t)p->batt_cut_mv + p->batt_hyst_mv;
    if (persist_step(&st->p_batt, enter, leave, now, p->batt_persist_ms) && !cause)
        cause = REC_CAUSE_BATTERY;

    /* home = first good fix after arming; geofence and ceiling evaluated on good fixes */
    if (fix_ok) {
        st->last_fix_ms = now;
        if (!st->home_set) {
            st->home_set = 1;
            st->home_lat_e7 = st->gps.lat_e7;
            st->home_lon_e7 = st->gps.lon_e7;
            st->home_alt_cm = st->gps.alt_cm;
            log_event(st, now, st->state, st->state, REC_CAUSE_HOME_SET);
        }
        st->dist_m =
            rec_haversine_m(st->home_lat_e7, st->home_lon_e7, st->gps.lat_e7, st->gps.lon_e7);
        if (p->geo_radius_m) {
            enter = st->dist_m > p->geo_radius_m;
            leave = st->dist_m + p->geo_hyst_m <= p->geo_radius_m;
            if (persist_step(&st->p_geo, enter, leave, now, p->geo_persist_ms) && !cause)
                cause = REC_CAUSE_GEOFENCE;
        }
        if (p->geo_ceiling_m) {
            int32_t h_cm = st->gps.alt_cm - st->home_alt_cm;
            int32_t ceil_cm = (int32_t)p->geo_ceiling_m * 100L;
            enter = h_cm > ceil_cm;
            leave = h_cm + (int32_t)p->geo_hyst_m * 100L <= ceil_cm;
            if (persist_step(&st->p_ceil, enter, leave, now, p->geo_persist_ms) && !cause)
                cause = REC_CAUSE_CEILING;
        }
    }

    /* GPS loss: no good fix for gps_loss_ms since arming or the last good fix */
    if (p->gps_loss_policy == 1 && rec_elapsed(now, st->last_fix_ms, p->gps_loss_ms) && !cause)
        cause = REC_CAUSE_GPS_LOSS;
    return cause;
}

/* --- outputs --- */

static uint8_t led_pattern(uint8_t state, uint32_t t)
{
    /* period, on-time in ms per state (see firmware/README.md) */
    static const uint16_t period[] = {100, 1000, 1000, 200, 200, 200, 1};
    static const uint16_t on[] = {50, 500, 100, 100, 100, 100, 1};
    return (uint16_t)(t % period[state]) < on[state];
}

void rec_update(const rec_params *p, rec_state *st, const rec_inputs *in, rec_outputs *out)
{
    uint32_t now = in->now_ms;
    uint8_t fix_ok = 0, cause;
    uint16_t raw_mv;
    int16_t ax, ay, az;

    if (!st->started) {
        st->started = 1;
        st->boot_ms = now;
        st->state_since_ms = now;
    }

    /* battery: first-order IIR filter on mV (q8), alpha = 2^-shift */
    raw_mv = rec_batt_mv(p, in->adc[REC_ADC_BATT]);
    if (!st->batt_init) {
        st->batt_init = 1;
        st->batt_filt_q8 = (uint32_t)raw_mv << 8;
    } else {
        int32_t diff = (int32_t)((uint32_t)raw_mv << 8) - (int32_t)st->batt_filt_q8;
        st->batt_filt_q8 =
            (uint32_t)((int32_t)st->batt_filt_q8 + diff / (1L << p->batt_filter_shift));
    }
    st->batt_mv = (uint16_t)((st->batt_filt_q8 + 128U) >> 8);

    /* |a|^2 in mg^2 (compared with squared thresholds: no square root) */
    ax = rec_acc_mg(in->adc[REC_ADC_ACC_X], p->acc_zero_x, p->acc_cpg_x10);
    ay = rec_acc_mg(in->adc[REC_ADC_ACC_Y], p->acc_zero_y, p->acc_cpg_x10);
    az = rec_acc_mg(in->adc[REC_ADC_ACC_Z], p->acc_zero_z, p->acc_cpg_x10);
    st->acc_sq_mg2 =
        (uint32_t)((int32_t)ax * ax) + (uint32_t)((int32_t)ay * ay) + (uint32_t)((int32_t)az * az);
    st->rc_us = in->rc_pulse_us;

    if (st->gps.new_fix) {
        fix_ok = good_fix(p, &st->gps);
        if (fix_ok) st->gps.ever_fix = 1;
    }

    switch (st->state) {
    case REC_ST_BOOT:
        if (rec_elapsed(now, st->boot_ms, p->boot_ms))
            go(st, now, REC_ST_DISARMED, REC_CAUSE_BOOT_DONE);
        break;
    case REC_ST_DISARMED:
        check_takeoff(p, st, now, fix_ok);
        break;
    case REC_ST_ARMED:
        cause = check_triggers(p, st, now, fix_ok);
        if (cause) fire(st, now, cause);
        break;
    case REC_ST_MOTOR_CUT:
        if (rec_elapsed(now, st->state_since_ms, p->cut_delay_ms))
            go(st, now, REC_ST_DEPLOY, REC_CAUSE_SEQUENCE);
        break;
    case REC_ST_DEPLOY:
        if (rec_elapsed(now, st->state_since_ms, p->servo_travel_ms))
            go(st, now, REC_ST_DEPLOYED, REC_CAUSE_SEQUENCE);
        break;
    default: /* DEPLOYED: latched until power-off */
        break;
    }
    st->gps.new_fix = 0;
    st->gps.new_speed = 0;

    out->relay = st->state >= REC_ST_TRIGGERED;
    out->servo_pulse_us = st->state >= REC_ST_DEPLOY ? p->servo_open_us : p->servo_closed_us;
    out->led = led_pattern(st->state, now - st->state_since_ms);
}
