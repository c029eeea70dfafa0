/* The fixture of fwl_cases: a flight situation (synthetic truth: level flight at 12 m/s,
 * 50 m, powered in the air at t = 0) run through the simulator's own firmware trigger
 * (cs_fw_trigger_create) in SIL and in PIL, with the outcome of each, and the checks every
 * case makes of both runs. One case = one function of fwl_cases.c: fwl_case_init, set the
 * model knobs (c.m) and the profile (c.pf), case_both, then the case's own checks. */
#ifndef FWL_CASE_H
#define FWL_CASE_H

#include "fwlink_trigger.h"
#include "model.h"

#define G 9.80665
#define DT 0.002
/* SIL and PIL relay and servo times within one firmware loop (20 ms) plus one poll step */
#define SIL_PIL_TOL_S (0.020 + DT + 1e-9)

typedef struct {
    double fall_s;  /* free fall from this time (<= 0: none) */
    double rc_on_s; /* operator switch at 2000 us from this time for rc_len_s (<= 0: none) */
    double rc_len_s;
    double batt_v0, batt_v1, batt_step_s; /* main pack terminal voltage before / after */
    double land_s;    /* descend from here at 5 m/s, on the ground below 0.5 m (<= 0: none) */
    double speed_mps; /* ground speed east */
    int ap_armed;     /* the autopilot's armed output (D4): 1 in flight from t = 0, off
                         ap_disarm_s after the landing; 0 never armed */
    double ap_disarm_s;
    int kind;         /* PF_FLIGHT (the above), PF_CAR, PF_HILL */
    double unplug_s, flip_s, carry_s; /* PF_HILL, after touchdown (<= 0: none) */
    double gps_off_s;  /* PF_HILL: no GPS fix from this long after touchdown (< 0: never) */
    double vib_g, vib_hz; /* vertical vibration on the accelerometer (PF_CAR: the road, from
                             the drive; PF_HILL: the idling motor, from touchdown) */
} profile;

/* PF_CAR: at rest on the back seat (z = 0) for 60 s, then east at 2 m/s^2 up to 20 m/s on a
 * 2 % grade. PF_HILL: at rest at home 30 s (armed), a circle of 80 m through home at 12 m/s
 * climbing to 50 m, from 90 s a descent at 5 m/s onto ground 15 m above home (touchdown 97 s,
 * 156 m from home), then unplug_s, flip_s
 * (turned over in 0.7 s), carry_s (1.4 m/s east for 400 m) and rc_on_s counted from touchdown. */
enum { PF_FLIGHT = 0, PF_CAR, PF_HILL };
#define PF_HILL_TD_S 97.0

typedef struct {
    double relay_s, servo_s; /* first relay on / servo open (-1: never) */
    int relay_end, servo_open_end;
    int servo_closed_after_open; /* the servo went back to closed after opening */
    double relay_off_after_on_s; /* longest relay-off stretch after it first came on */
    double landed_s;             /* simulated time of the 'landed' event (-1: none) */
    char trigger[16];
    char causes[512]; /* the firmware's event causes, space-separated */
} outcome;

/* One case: the model, the profile and the outcomes o[0] (SIL), o[1] (PIL). */
typedef struct {
    cs_model m;
    profile pf;
    outcome o[2];
} fwl_case;

/* The default model. */
cs_model model(void);
/* 4S at 3.9 V/cell throughout, 12 m/s east, nothing else. */
profile base(void);
/* c->m = model(), c->pf = base(), outcomes cleared. */
void fwl_case_init(fwl_case *c);
/* Runs the profile for end_s through firmware KIND ("sil" / "pil") into o. */
void run(const cs_model *m, const char *kind, const profile *pf, double end_s, outcome *o);
/* Runs SIL and PIL into o[0], o[1]: the same trigger, relay and servo (or neither) within
 * SIL_PIL_TOL_S of each other. */
void both(const char *name, const cs_model *m, const profile *pf, double end_s, outcome o[2]);
/* 1 if the firmware logged CAUSE. */
int has(const outcome *o, const char *cause);

/* both() on c, then in SIL and PIL alike: the trigger is TRIGGER ("none": no deployment). */
void case_both(fwl_case *c, const char *name, double end_s, const char *trigger);
/* In SIL and PIL: lo_s < relay_s < hi_s. */
void case_relay_within(const fwl_case *c, double lo_s, double hi_s);
/* In SIL and PIL: the firmware logged CAUSE (want 1) or did not (want 0). */
void case_cause(const fwl_case *c, const char *cause, int want);

#endif
