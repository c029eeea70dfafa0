/* The recovery test matrix runner (after ASTM F3322: flight states x failures x minimum /
 * maximum take-off mass x calm / wind / turbulence x altitudes, automatic and manual
 * release) with the firmware in the loop and the lumped dynamics. The rows are the
 * vehicle's data: a file beside the model (models/NAME.scenarios, parsed and validated by
 * src/vehicle/scenario_table.h); there is no built-in table. Each row passes on the safety
 * outcome alone (cs_scen_table_judge): deployed when the failure calls for it, fully
 * inflated before touchdown, impact within the model's [safety] impact_energy_max_J (the
 * criterion of chutesim run) and the vertical descent within [matrix] descent_max_mps; a
 * failure the firmware missed is a failed row with the reason; a row outside the envelope
 * (EXPECT outside, or its wind above [matrix] wind_limit_mps) is reported as outside and
 * counted apart, never as a pass. A row that would pass fails on the run's structural
 * verdict (a line, the riser or the attachment overloaded) or a pack contact (issue 25). */
#ifndef CS_SCENARIOS_H
#define CS_SCENARIOS_H
#include <cjson/cJSON.h>
#include <stddef.h>

#include "mission.h"
#include "model.h"
#include "scenario_table.h"

/* The matrix file beside a model: MODEL with its ".ini" replaced by ".scenarios" (appended
 * when MODEL does not end in .ini). */
void cs_scen_matrix_path(const char *model_path, char *out, size_t n);

/* What one row's run showed (a plain struct: workers send it through a pipe). */
typedef struct {
    int deployed, landed, ran, status_ok, inflated;
    int relay; /* the relay cut the motor (motor_cut event) */
    char trigger[16], fw_trigger[16], faa[32], status[16];
    double latency_s, altitude_loss_m, landing_speed_mps, impact_energy_J, descent_mps;
    double impact_limit_J;      /* the row model's [safety] impact_energy_max_J */
    double fail_alt_m, fail_t_s, servo_open_s, deploy_time_s, full_inflation_alt_m;
    double peak_force_N, sim_time_s, wall_s;
    int outcome;                /* cs_mission_verdict's (CS_VERDICT_*) */
    char reasons[400];          /* the verdict's reasons, "; "-joined ("" when safe) */
    double riser_N, line_N, margin; /* the structural verdict: peak riser, single-line load
                                       [N] and the smallest margin allowed / load - 1 */
    char line_el[32], contact[16]; /* the single-line load's element; the part the pack
                                      struck before line stretch ("" none) */
    double stretch_mps, max_deploy_mps; /* air speed at line stretch; the row model's
                                           design.max_deploy_speed_mps (0: not declared) */
    char struct_why[200];       /* the structural or contact reasons ("" none): a deploy row
                                   that meets them fails */
    int input_error;            /* 1: the row could not run (message) */
    char message[600];
} cs_scen_result;

/* Runs one row of t and writes dir (created): summary.json, firmware_events.csv, model.ini.
 * 0 ok (result filled), 2 input error (res->message), -1 I/O error. */
int cs_scen_run_row(const cs_model *base, const cs_scen_table *t, const cs_scen_row *r,
                    const char *firmware, const char *dir, cs_scen_result *res);

/* Runs t->rows[sel[0..nsel)] into stage_dir/<name>/ in up to `jobs` worker processes (1: in
 * this process); res is indexed like t->rows. 0 ok, 2 a row had an input error (its message
 * in res), -1 I/O error. progress may be NULL. */
int cs_scen_run_matrix(const cs_model *base, const cs_scen_table *t, const int *sel, int nsel,
                       const char *firmware, const char *stage_dir, int jobs,
                       cs_mission_progress_fn progress, cs_scen_result *res);

/* The row's verdict from its run: CS_SCEN_PASS, CS_SCEN_FAIL or CS_SCEN_OUTSIDE, the reason
 * in why (may be NULL). */
int cs_scen_judge(const cs_scen_table *t, const cs_scen_row *r, const cs_scen_result *x,
                  char *why, size_t whysz);

typedef struct {
    int passed, failed, outside;
    double wall_s, sim_s;
} cs_scen_totals;
/* The text under the table: each column and the pass rule. */
const char *cs_scen_legend(void);
/* The report: scenarios.json document (caller frees), the text table in table, counts. */
cJSON *cs_scen_report(const cs_scen_table *t, const int *sel, int nsel, const cs_scen_result *res,
                      const char *firmware, char *table, size_t tablesz, cs_scen_totals *tot);
#endif
