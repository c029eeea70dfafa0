/* chutesim recovery firmware core: triggers, state machine, outputs.
 * Portable C11, no allocation, no simulator include, fixed-width integers (AVR int is
 * 16 bits). The same code runs on the ATmega328P (firmware/avr), in the Arduino sketch
 * (firmware/arduino) and linked into the simulator (SIL, CMake target rec_core). */
#ifndef REC_RECOVERY_H
#define REC_RECOVERY_H

#include <stdint.h>

#include "rec_nmea.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed loop rate at which rec_update is called (the logic is time-based on now_ms and
 * tolerates jitter, but persistence is resolved to one loop period). */
#define REC_LOOP_HZ 50
#define REC_LOOP_MS 20 /* 1000 / REC_LOOP_HZ */

/* Capacity of the event ring buffer (oldest entries are overwritten). */
#define REC_EVENT_CAP 16

/* ADC channel indices in rec_inputs.adc (pins A0..A3). */
#define REC_ADC_BATT 0
#define REC_ADC_ACC_X 1
#define REC_ADC_ACC_Y 2
#define REC_ADC_ACC_Z 3

/* Parameters: see rec_params.def for units, ranges, defaults and docs. */
typedef struct {
#define REC_PARAM(type, name, def, lo, hi, unit, doc) type name;
#include "rec_params.def"
#undef REC_PARAM
} rec_params;

/* One row of the parameter table (host tools; not linked into the AVR image). */
typedef struct {
    const char *name; /* struct field name */
    const char *unit; /* unit string */
    const char *doc;  /* one-line doc */
    int32_t def;      /* default value */
    int32_t lo, hi;   /* inclusive range */
} rec_param_info;

/* State machine states, in lifecycle order. */
typedef enum {
    REC_ST_BOOT = 0,      /* power-on settle, outputs safe */
    REC_ST_DISARMED = 1,  /* on the ground: no trigger can fire */
    REC_ST_ARMED = 2,     /* take-off detected: triggers evaluated */
    REC_ST_TRIGGERED = 3, /* a trigger fired (transient, same loop) */
    REC_ST_MOTOR_CUT = 4, /* relay on, waiting cut_delay_ms */
    REC_ST_DEPLOY = 5,    /* servo open commanded, waiting servo_travel_ms */
    REC_ST_DEPLOYED = 6   /* latched until power-off */
} rec_state_id;

/* Causes attached to logged events. */
typedef enum {
    REC_CAUSE_NONE = 0,
    REC_CAUSE_BOOT_DONE,     /* boot_ms elapsed */
    REC_CAUSE_TAKEOFF_ACCEL, /* launch acceleration */
    REC_CAUSE_TAKEOFF_SPEED, /* GPS ground speed */
    REC_CAUSE_TAKEOFF_CLIMB, /* GPS altitude gain */
    REC_CAUSE_BATTERY,       /* trigger: main battery low */
    REC_CAUSE_FREEFALL,      /* trigger: free fall */
    REC_CAUSE_GEOFENCE,      /* trigger: distance from home */
    REC_CAUSE_CEILING,       /* trigger: altitude above home (reported as "geofence") */
    REC_CAUSE_OPERATOR,      /* trigger: RC command */
    REC_CAUSE_GPS_LOSS,      /* trigger: no good fix for gps_loss_ms */
    REC_CAUSE_SEQUENCE,      /* deployment sequence step (relay, delay, servo) */
    REC_CAUSE_HOME_SET,      /* not a transition: home fixed (from == to) */
    REC_CAUSE_COUNT
} rec_cause;

/* One logged event. */
typedef struct {
    uint32_t time_ms; /* rec_inputs.now_ms of the update that logged it */
    uint8_t from;     /* rec_state_id before */
    uint8_t to;       /* rec_state_id after (== from for non-transition events) */
    uint8_t cause;    /* rec_cause */
} rec_event;

/* Persistence timer with hysteresis (wrap-safe). */
typedef struct {
    uint32_t since_ms; /* time the condition became active */
    uint8_t active;    /* condition currently active */
} rec_persist;

/* Latest GPS knowledge assembled from GGA and RMC. */
typedef struct {
    int32_t lat_e7, lon_e7; /* last GGA position, 1e-7 degree */
    int32_t alt_cm;         /* last GGA altitude MSL, cm */
    uint16_t speed_cms;     /* last RMC ground speed, cm/s */
    uint16_t hdop_x10;      /* last GGA HDOP x10 */
    uint8_t quality;        /* last GGA fix quality */
    uint8_t sats;           /* last GGA satellites in use */
    uint8_t has_pos_alt;    /* last GGA carried position and altitude */
    uint8_t new_fix;        /* a GGA arrived since the last rec_update */
    uint8_t new_speed;      /* a valid RMC speed arrived since the last rec_update */
    uint8_t ever_fix;       /* at least one good fix since power-on */
} rec_gps;

/* Caller-owned firmware state. Initialise with rec_init. */
typedef struct {
    uint8_t state;           /* rec_state_id */
    uint8_t started;         /* first rec_update seen */
    uint8_t first_cause;     /* first trigger cause (rec_cause), REC_CAUSE_NONE until triggered */
    uint8_t home_set;        /* home position fixed */
    uint8_t ground_set;      /* ground reference altitude fixed (disarmed) */
    uint8_t batt_init;       /* battery filter initialised */
    uint32_t state_since_ms; /* time of entry into the current state */
    uint32_t boot_ms;        /* time of the first rec_update */
    uint32_t last_fix_ms;    /* time of the last good fix, or of arming if later */
    uint32_t batt_filt_q8;   /* filtered battery voltage, mV * 256 */
    uint16_t batt_mv;        /* filtered battery voltage, mV (for logging) */
    uint16_t ff_persist_ms;  /* free-fall persistence derived from ff_height_cm */
    uint16_t rc_us;          /* last RC pulse width, us */
    uint32_t acc_sq_mg2;     /* last |a|^2, mg^2 */
    uint32_t dist_m;         /* last distance from home, m */
    int32_t home_lat_e7, home_lon_e7, home_alt_cm; /* home (first good fix after arming) */
    int32_t ground_alt_cm;                         /* first good fix altitude while disarmed */
    rec_persist p_batt, p_ff, p_geo, p_ceil, p_op, p_arm_acc, p_arm_speed, p_arm_climb;
    rec_gps gps;                     /* assembled GPS data */
    rec_nmea nmea;                   /* NMEA byte parser */
    rec_nmea_sentence sent;          /* scratch sentence for the parser */
    rec_event events[REC_EVENT_CAP]; /* event ring */
    uint8_t ev_head;                 /* index of the next write */
    uint8_t ev_count;                /* stored events (<= REC_EVENT_CAP) */
    uint16_t ev_total;               /* events ever logged (saturating) */
} rec_state;

/* Per-loop inputs, sampled by the HAL (or the simulator in SIL). */
typedef struct {
    uint32_t now_ms;      /* free-running millisecond counter (wraps at 2^32) */
    uint16_t adc[4];      /* raw 10-bit counts A0..A3, 5 V reference: battery/4, acc X, Y, Z */
    uint16_t rc_pulse_us; /* last RC pulse width on D2, us; 0 = no pulse seen recently */
} rec_inputs;

/* Per-loop outputs, applied by the HAL. */
typedef struct {
    uint8_t relay;           /* D7: 1 = motors cut (active high) */
    uint16_t servo_pulse_us; /* D9 servo pulse width, us (50 Hz frame) */
    uint8_t led;             /* D13: 1 = on (pattern by state) */
} rec_outputs;

/* Fills *p with the compile-time defaults of rec_params.def. */
void rec_params_default(rec_params *p);

/* Returns -1 if every parameter is within its range, else the index of the first one out of
 * range (index into rec_param_table). Also rejects servo_open_us == servo_closed_us. */
int16_t rec_params_validate(const rec_params *p);

/* Checksum (Fletcher-16 over the struct bytes) used to validate an EEPROM copy. */
uint16_t rec_params_checksum(const rec_params *p);

/* Number of rows of rec_param_table and the row for index i (NULL if out of range).
 * Host-only (rec_params_info.c); excluded from the AVR image to save flash and RAM. */
uint16_t rec_param_count(void);
const rec_param_info *rec_param_table(uint16_t i);

/* Resets *st to BOOT. Parameters must not change afterwards (derived values are cached). */
void rec_init(const rec_params *p, rec_state *st);

/* Feeds one GPS UART byte (NMEA 0183, 9600 baud) into the parser; call from the main loop
 * (or an ISR that owns *st). Decoded fixes are consumed by the next rec_update. */
void rec_gps_feed_byte(rec_state *st, uint8_t c);

/* One loop step at REC_LOOP_HZ: reads *in, advances the state machine, writes *out. */
void rec_update(const rec_params *p, rec_state *st, const rec_inputs *in, rec_outputs *out);

/* Number of events stored in the ring (<= REC_EVENT_CAP). */
uint8_t rec_event_count(const rec_state *st);

/* Copies the i-th stored event (0 = oldest) to *ev; returns 0 if i is out of range. */
uint8_t rec_event_get(const rec_state *st, uint8_t i, rec_event *ev);

/* The first trigger cause as one of "battery", "freefall", "geofence", "operator",
 * "gps_loss", or "none" if no trigger has fired. */
const char *rec_trigger_name(const rec_state *st);

/* Short lower-case name of a state ("boot", "disarmed", "armed", "triggered", "motor_cut",
 * "deploy", "deployed"; "?" if out of range). */
const char *rec_state_name(uint8_t state);

/* Short lower-case name of a cause (e.g. "takeoff_accel", "battery", "sequence"). */
const char *rec_cause_name(uint8_t cause);

/* Free-fall time for a height: t = sqrt(2 h / g), ms (g = 9.80665 m/s^2), integer math. */
uint16_t rec_freefall_ms(uint16_t height_cm);

/* Great-circle (haversine) distance between two points in 1e-7 degree, metres (R = 6371 km).
 * Float (32-bit) math, evaluated only when a fix arrives, not every loop. */
uint32_t rec_haversine_m(int32_t lat1_e7, int32_t lon1_e7, int32_t lat2_e7, int32_t lon2_e7);

/* Battery voltage from the A0 count: V_batt = ratio * count * V_ref / 1024, mV. */
uint16_t rec_batt_mv(const rec_params *p, uint16_t adc);

/* Acceleration on one axis from its count: (count - zero) * 10000 / cpg_x10, mg. */
int16_t rec_acc_mg(uint16_t adc, uint16_t zero, uint16_t cpg_x10);

/* Wrap-safe: 1 if at least dt_ms have elapsed from since_ms to now_ms (modulo 2^32). */
static inline uint8_t rec_elapsed(uint32_t now_ms, uint32_t since_ms, uint32_t dt_ms)
{
    return (uint32_t)(now_ms - since_ms) >= dt_ms;
}

#ifdef __cplusplus
}
#endif

#endif
