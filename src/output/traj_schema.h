/* trajectory.csv column ids and names, from traj_schema.def. */
#ifndef CS_TRAJ_SCHEMA_H
#define CS_TRAJ_SCHEMA_H

enum {
#define CS_TRAJ(id, sep, name, fmt, value, use) CS_TC_##id,
#include "traj_schema.def"
#undef CS_TRAJ
    CS_TC_COUNT
};

/* Header name of column CS_TC_<id>. */
extern const char *const cs_traj_names[CS_TC_COUNT];
#endif
