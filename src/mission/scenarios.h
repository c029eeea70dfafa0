/* The recovery test matrix (after ASTM F3322: flight states x failures x minimum / maximum
 * take-off mass x calm / wind / turbulence, automatic and manual release, the 3 s fall
 * shock-load case) with the firmware in the loop and the lumped dynamics. Each row states
 * what must happen (deploy or not, the firmware's trigger, safe / unsafe / still flying) and
 * passes when the run shows exactly that; rows that are unsafe by physics (too low to
 * inflate) or by a known limit of the firmware (a tumbling airframe is not in free fall) are
 * expected "unsafe", not hidden. The runner takes the rows as data (cs_scen_matrix() is the
 * built-in table). */
#ifndef CS_SCENARIOS_H
#define CS_SCENARIOS_H
#include <cjson/cJSON.h>
#include <stddef.h>

#include "mission.h"
#include "model.h"

enum { CS_SCEN_SAFE = 0, CS_SCEN_UNSAFE, CS_SCEN_FLYING };  /* outcomes */
enum { CS_SCEN_CALM = 0, CS_SCEN_WIND, CS_SCEN_TURB };      /* wind cases */
const char *cs_scen_outcome_name(int outcome); /* "safe" | "unsafe" | "flying" */

/* The failure comes at 8 s: the board has booted (1 s) and armed on GPS ground speed
 * (>= 4 m/s for 3 s) by ~4.5 s, and the free-fall hold-off (1 s after arming) is over. */
#define CS_SCEN_T_FAIL 8.0

/* A landing is safe when the canopy was fully inflated above the ground and the vertical
 * descent over the last second (steady_descent_mps) is at most 1.5 x the design descent
 * speed (design.descent_speed_mps, paper 1.2: 4 m/s). The horizontal drift with the wind
 * is in landing_speed_mps / impact_energy_J, reported with its FAA category. */
#define CS_SCEN_SAFE_LANDING_FACTOR 1.5

typedef struct {
    const char *name, *state, *failure; /* failure word of the row (freefall_3s is a motor
                                           failure with a manual release 3 s later) */
    double mass_kg;
    int wind;                   /* CS_SCEN_CALM | _WIND | _TURB */
    double alt_m;
    int expect_deploy;
    const char *expect_trigger; /* firmware trigger word when a deployment is expected */
    int expect_outcome;         /* CS_SCEN_SAFE | _UNSAFE | _FLYING */
    double operator_after_s;    /* the operator moves the RC switch this long after the
                                   failure (< 0: never); the firmware's 0.5 s persistence
                                   follows */
    const char *extra;          /* further overrides "s.k=v s.k=v" */
    const char *why;
} cs_scen_row;

/* The built-in matrix (26 rows). */
const cs_scen_row *cs_scen_matrix(size_t *n);

/* What one row's run showed (a plain struct: workers send it through a pipe). */
typedef struct {
    int deployed, landed, ran, status_ok;
    char trigger[16], fw_trigger[16], faa[32], status[16];
    double latency_s, altitude_loss_m, landing_speed_mps, impact_energy_J;
    double fail_alt_m, fail_t_s, servo_open_s, deploy_time_s, full_inflation_alt_m;
    double peak_force_N, sim_time_s, wall_s;
    int outcome;
    int input_error;            /* 1: the row could not run (message) */
    char message[600];
} cs_scen_result;

/* The row's model: the base model with the row's overrides. 0, or 2 with the message. */
int cs_scen_row_model(const cs_model *base, const cs_scen_row *r, cs_model *m, char *err,
                      size_t errsz);

/* Runs one row and writes dir (created): summary.json, firmware_events.csv, model.ini.
 * 0 ok (result filled), 2 input error (res->message), -1 I/O error. */
int cs_scen_run_row(const cs_model *base, const cs_scen_row *r, const char *firmware,
                    const char *dir, cs_scen_result *res);

/* Runs rows[sel[0..nsel)] into stage_dir/<name>/ in up to `jobs` worker processes (1: in
 * this process); res is indexed like rows. 0 ok, 2 a row had an input error (its message
 * in res), -1 I/O error. progress may be NULL. */
int cs_scen_run_matrix(const cs_model *base, const cs_scen_row *rows, const int *sel, int nsel,
                       const char *firmware, const char *stage_dir, int jobs,
                       cs_mission_progress_fn progress, cs_scen_result *res);

/* Verdict of a row: 1 pass. */
int cs_scen_pass(const cs_scen_row *r, const cs_scen_result *x);

/* The report: scenarios.json document (caller frees) and the text table in table; counts. */
typedef struct {
    int passed, failed;
    double wall_s, sim_s;
} cs_scen_totals;
cJSON *cs_scen_report(const cs_scen_row *rows, const int *sel, int nsel, const cs_scen_result *res,
                      const char *firmware, char *table, size_t tablesz, cs_scen_totals *tot);
#endif
