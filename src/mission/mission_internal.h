/* Private to src/mission. */
#ifndef CS_MISSION_INTERNAL_H
#define CS_MISSION_INTERNAL_H
#include "mission.h"

/* The 2-DOF mission (starts at deployment; firmware none only): fills r->summary and writes
 * trajectory.csv and plots/ when asked. 0 ok, 1 diverged, 2 input error, -1 I/O error. */
int cs_mission_run_2dof(const cs_model *m, const cs_mission_opts *o, cs_mission_result *r);
#endif
