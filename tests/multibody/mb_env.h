/* Shared set-up of the multibody tests and the profiling driver: a calm environment with the
 * model's atmosphere, and the initial state of a system hanging under its full canopy. */
#ifndef MB_ENV_H
#define MB_ENV_H
#include <string.h>

#include "atmosphere.h"
#include "dyn.h"

static inline double env_density(const cs_sim_env *e, double alt)
{
    return cs_atm_density(e->m, alt);
}

static inline void env_wind(const cs_sim_env *e, const double p[3], double out[3])
{
    (void)e;
    (void)p;
    out[0] = out[1] = out[2] = 0;
}

/* Under canopy at altitude z [m] descending at vz [m/s], level, forces in mask. */
static inline void mb_canopy_init(cs_dyn_init *in, double z, double vz, unsigned mask)
{
    memset(in, 0, sizeof *in);
    in->pos[2] = z;
    in->vel[2] = vz;
    in->quat[0] = 1;
    in->under_canopy = 1;
    in->force_mask = mask;
}

/* Step input at full inflation, level. */
static inline void mb_full_input(cs_dyn_input *di)
{
    memset(di, 0, sizeof *di);
    di->inflation = 1;
    di->quat[0] = 1;
}
#endif
