/* The recovery test matrix (after ASTM F3322: flight states x failures x minimum / maximum
 * take-off mass x calm / wind / turbulence, automatic and manual release, the 3 s fall
 * shock-load case) with the firmware in the loop and the lumped dynamics. Each row states
 * what must happen and passes only when the run shows it:
 *   a row without a failure the firmware must act on (none, gps_loss under the default
 *   policy): no deployment and no firmware trigger (outcome "flying");
 *   a row with one: deployed by the expected trigger and the recovery's verdict safe
 *   (cs_mission_verdict, the same criterion as chutesim run: deployed, fully inflated
 *   before touchdown, impact energy within [safety] impact_energy_max_J).
 * A row the firmware should have caught and did not is a failed row ("firmware missed the
 * fall"), never an expected outcome. A row outside the vehicle's envelope (deployed below
 * the height the canopy needs to inflate) is run and reported but not judged (pass null).
 * The runner takes the rows as data (cs_scen_matrix() is the built-in table). */
#ifndef CS_SCENARIOS_H
#define CS_SCENARIOS_H
#include <cjson/cJSON.h>
#include <stddef.h>

#include "mission.h"
#include "model.h"

/* outcomes (the verdict's, mission.h); CS_SCEN_OUTSIDE as an expectation: not judged */
enum { CS_SCEN_SAFE = CS_VERDICT_SAFE, CS_SCEN_UNSAFE = CS_VERDICT_UNSAFE,
       CS_SCEN_FLYING = CS_VERDICT_FLYING, CS_SCEN_OUTSIDE };
enum { CS_SCEN_CALM = 0, CS_SCEN_WIND, CS_SCEN_TURB };      /* wind cases */
const char *cs_scen_outcome_name(int outcome); /* "safe" | "unsafe" | "flying" */

/* The failure comes at 8 s: the board has booted (1 s) and armed on GPS ground speed
 * (>= 4 m/s for 3 s) by ~4.5 s, and the free-fall hold-off (1 s after arming) is over. */
#define CS_SCEN_T_FAIL 8.0
#define CS_SCEN_MASS_SPLIT_KG 4.25 /* rows below this nominal mass are the vehicle's minimum-mass rows */

typedef struct {
    const char *name, *state, *failure; /* failure word of the row (freefall_3s is a motor
                                           failure with a manual release 3 s later) */
    double mass_kg;
    int wind;                   /* CS_SCEN_CALM | _WIND | _TURB */
    double alt_m;
    int expect_deploy;
    const char *expect_trigger; /* firmware trigger word(s) when a deployment is expected
                                   ("freefall|sink|tumble": any of them) */
    int expect_outcome;         /* CS_SCEN_SAFE | _FLYING | _OUTSIDE (not judged) */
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
    int outcome;                /* cs_mission_verdict's */
    char reasons[400];          /* the verdict's reasons, "; "-joined ("" when safe) */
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

/* Verdict of a row: 1 pass, 0 fail, -1 not judged (outside the envelope). When why is not
 * NULL it gets the failure's reason ("firmware missed the fall", "deployed by battery,
 * expected operator", the verdict's reasons, ...; "" on a pass). */
int cs_scen_pass(const cs_scen_row *r, const cs_scen_result *x);
int cs_scen_judge(const cs_scen_row *r, const cs_scen_result *x, char *why, size_t whysz);

/* The report: scenarios.json document (caller frees) and the text table in table; counts. */
typedef struct {
    int passed, failed, not_judged;
    double wall_s, sim_s;
} cs_scen_totals;
/* The text under the table: each column and the pass rule. */
const char *cs_scen_legend(void);
cJSON *cs_scen_report(const cs_scen_row *rows, const int *sel, int nsel, const cs_scen_result *res,
                      const char *firmware, char *table, size_t tablesz, cs_scen_totals *tot);
#endif
