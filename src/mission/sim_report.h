/* A sim run's report (src/mission): the summary.json keys it determined and its output
 * files. The sim (src/dynamics/sim.h) keeps results; this turns them into the contract's
 * files. */
#ifndef CS_SIM_REPORT_H
#define CS_SIM_REPORT_H
#include "outdir.h"
#include "sim.h"
#include "summary.h"

/* Fill the summary keys the run determines (leaves model/dynamics/firmware/seed alone). */
void cs_sim_fill_summary(const cs_sim *s, cs_summary *out);

/* Outputs into the staging directory: trajectory.csv, events.csv, scene.json, lines.csv
 * (multibody) and plots/. 0 ok, -1 I/O error (a failed plot is not one). */
int cs_sim_write_outputs(const cs_sim *s, const cs_outdir *o);
int cs_sim_write_trajectory(const cs_sim *s, const char *path);
int cs_sim_write_events(const cs_sim *s, const char *path);
int cs_sim_write_scene(const cs_model *m, const char *path);
int cs_sim_write_plots(const cs_sim *s, const char *dir);
/* Multibody runs: node positions of every line per log row (lines.csv). 0 ok or nothing to
 * write, -1 I/O error. */
int cs_sim_write_lines(const cs_sim *s, const char *path);
#endif
