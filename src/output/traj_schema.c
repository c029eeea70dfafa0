/* trajectory.csv column names, from traj_schema.def. */
#include "traj_schema.h"

const char *const cs_traj_names[CS_TC_COUNT] = {
#define CS_TRAJ(id, sep, name, fmt, value, use) name,
#include "traj_schema.def"
#undef CS_TRAJ
};
