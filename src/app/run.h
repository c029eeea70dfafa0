/* 6-DOF run driver (lumped / multibody), implemented in src/dynamics via sim. */
#ifndef CS_RUN_H
#define CS_RUN_H
#include "model.h"
#include "outdir.h"
#include "summary.h"

/* Run the mission and write outputs into o's staging directory, filling s.
 * 0 ok, 1 run failed (diverged; partial outputs written), 2 input error, -1 I/O error. */
int cs_run_6dof(const cs_model *m, const char *dynamics, const char *firmware, cs_outdir *o,
                cs_summary *s);
double cs_wall_now(void);
int cs_write_model_ini(const cs_outdir *o, const cs_model *m);
#endif
