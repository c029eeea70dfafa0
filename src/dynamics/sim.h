/* The simulation core: owns time, events, environment (atmosphere, wind, turbulence), the
 * UAV and its failure (src/vehicle), the deployment trigger, the dynamics (dyn.h), logging,
 * touchdown and the divergence guard. Fixed step sim.step_s, logging at sim.log_hz.
 * No ODE type appears here. */
#ifndef CS_SIM_H
#define CS_SIM_H
#include <stddef.h>

#include "dyn.h"
#include "model.h"
#include "outdir.h"
#include "summary.h"

/* ---- what the recovery board can observe: truth of one step (the sensor models in
 * src/vehicle/sensors.h turn it into pin values; named cs_sim_truth so that it does not
 * clash with their cs_sensor_truth) ---- */
typedef struct {
    double t_s;
    double pos[3], vel[3];       /* UAV CG, ground frame (x east, y north, z up AGL) [m, m/s] */
    double home[3];              /* take-off point [m] */
    double spec_force_body[3];   /* accelerometer truth, UAV body axes [m/s^2] (1 g up when level) */
    double battery_v;            /* main battery terminal voltage (with sag) [V] */
    double battery_soc;          /* main battery state of charge 0..1 */
    double motor_current_A;      /* main battery current [A] */
    int rc_deploy;               /* 1: the operator commands deployment (RC channel) */
    int rc_pulse_us;             /* RC channel pulse width: 1000 idle, 2000 deploy [us] */
    int gps_valid;               /* 0 after a GPS loss */
    int on_ground;               /* 1 after touchdown */
} cs_sim_truth;

/* ---- what the recovery board drives ---- */
typedef struct {
    int relay;          /* 1 = relay energised: main motor power cut (active high) */
    double servo_us;    /* deployment servo pulse width [us]; the door opens parachute.door_time_s
                           after it moves nearer to parachute.servo_open_us than to servo_closed_us */
    int detected;       /* 1 once the trigger has decided to deploy (for the detection event) */
    const char *reason; /* deploy_trigger word: battery|freefall|geofence|operator|timer */
} cs_actuators;

/* A deployment trigger (firmware none = timer; SIL/PIL in src/fwlink). poll is called once
 * per sim step with the truth of the step's start; it updates *out (kept between calls).
 * Returns 0, or -1 on a firmware-link error (the run stops with status "error"). */
typedef struct cs_trigger {
    const char *name;
    int (*poll)(void *ctx, const cs_sim_truth *truth, double t_s, cs_actuators *out);
    void *ctx;
} cs_trigger;

/* The timer trigger of --firmware none: at scenario.deploy_time_s - parachute.door_time_s the
 * relay cuts the motor and the servo opens, so the door is open at deploy_time_s. ctx is a
 * caller-owned cs_timer_trigger. */
typedef struct {
    double fire_s;
    double open_us;
} cs_timer_trigger;
void cs_trigger_timer(const cs_model *m, cs_timer_trigger *ctx, cs_trigger *out);

/* ---- events, in mission order ---- */
enum { CS_EV_FAILURE = 0, CS_EV_DETECTION, CS_EV_MOTOR_CUT, CS_EV_DOOR_OPEN, CS_EV_PACK_EJECT,
       CS_EV_LINE_STRETCH, CS_EV_FULL_INFLATION, CS_EV_TOUCHDOWN,
       CS_EV_LINE_OVERLOAD /* multibody: a line loaded past its breaking strength */, CS_EV_COUNT };
const char *cs_event_name(int ev); /* "failure", "detection", "motor_cut", ... */

typedef struct {
    double t_s;
    int ev;
    char detail[96];
} cs_sim_event;

/* Phases of the trajectory.csv phase column. */
enum { CS_PH_CRUISE = 0, CS_PH_FAILURE, CS_PH_DEPLOYING, CS_PH_INFLATING, CS_PH_DESCENT,
       CS_PH_LANDED };
const char *cs_phase_name(int ph);

/* One logged row. */
typedef struct {
    double t_s;
    cs_dyn_sample d;
    int phase;
    double wind[3], rho, thrust_N, battery_v, battery_A;
} cs_sim_row;

typedef struct {
    const char *dynamics;      /* "lumped" (default) | "multibody" */
    const cs_trigger *trigger; /* NULL: the timer trigger */
    int start_under_canopy;    /* 1: validation start, fully inflated, at pos/vel/quat/omega */
    double pos[3], vel[3], quat[4], omega[3];
    unsigned force_mask;       /* CS_F_* (default CS_F_ALL) */
    double t_max_s;            /* default scenario.duration_s */
    int keep_log;              /* 1 (default): keep rows at sim.log_hz for the outputs */
    int stop_at_touchdown;     /* 1 (default): end at touchdown + sim.settle_s */
    /* optional progress callback (frac 0..1), called only for runs longer than a second */
    void (*progress)(const char *what, double frac, int done);
} cs_sim_options;

void cs_sim_options_default(cs_sim_options *o);

typedef struct cs_sim cs_sim;

/* Create a run. NULL on error with the message in err (unknown dynamics, bad tables). */
cs_sim *cs_sim_create(const cs_model *m, const cs_sim_options *o, char *err, size_t errsz);
void cs_sim_destroy(cs_sim *s);
/* One fixed step: 0 running, 1 finished, -1 diverged (diagnostic in cs_sim_message),
 * -2 trigger error. */
int cs_sim_step(cs_sim *s);
/* Step until finished. 0 ok, 1 diverged or trigger error. Measures the loop's wall time. */
int cs_sim_run(cs_sim *s);

const cs_model *cs_sim_model(const cs_sim *s);
double cs_sim_time(const cs_sim *s);
const cs_dyn_sample *cs_sim_state(const cs_sim *s);
int cs_sim_phase(const cs_sim *s);
const char *cs_sim_message(const cs_sim *s);
const cs_sim_row *cs_sim_rows(const cs_sim *s, size_t *n);
const cs_sim_event *cs_sim_events(const cs_sim *s, size_t *n);
/* Fill the summary keys the run determines (leaves model/dynamics/firmware/seed alone). */
void cs_sim_fill_summary(const cs_sim *s, cs_summary *out);

/* Outputs into the staging directory: trajectory.csv, events.csv, scene.json, plots/.
 * 0 ok, -1 I/O error. */
int cs_sim_write_outputs(const cs_sim *s, const cs_outdir *o);
int cs_sim_write_trajectory(const cs_sim *s, const char *path);
int cs_sim_write_events(const cs_sim *s, const char *path);
int cs_sim_write_scene(const cs_model *m, const char *path);
int cs_sim_write_plots(const cs_sim *s, const char *dir);
/* Multibody runs: node positions of every line per log row (lines.csv). 0 ok or nothing to
 * write, -1 I/O error. */
int cs_sim_write_lines(const cs_sim *s, const char *path);
/* Multibody runs: the line node log, rows x stride doubles (NULL for other models). */
const double *cs_sim_lines_log(const cs_sim *s, size_t *stride, int *lines, int *segments);
#endif
