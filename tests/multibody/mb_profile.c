/* Profiling driver (not a test): the multibody model hanging under its canopy in steady
 * descent, stepped for T seconds at the model's step, driven through cs_dyn_ops only.
 *   mb_profile [segments] [seconds] [section.key=value ...]   (from the source root;
 *   default 8 segments, 2 s)
 * Use it under callgrind for instruction counts of the under-canopy step. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atmosphere.h"
#include "dyn.h"
#include "multibody.h"

static double env_density(const cs_sim_env *e, double alt)
{
    return cs_atm_density(e->m, alt);
}

static void env_wind(const cs_sim_env *e, const double p[3], double out[3])
{
    (void)e;
    (void)p;
    out[0] = out[1] = out[2] = 0;
}

int main(int argc, char **argv)
{
    cs_model m;
    char err[512];
    if (cs_model_load(&m, "models/slybird.ini", err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    m.multibody_segments = argc > 1 ? atoi(argv[1]) : 8;
    double T = argc > 2 ? atof(argv[2]) : 2;
    for (int i = 3; i < argc; i++)
        if (cs_model_set(&m, argv[i], err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
    cs_sim_env env = {&m, 0, {0, 0, 0}, env_density, env_wind};
    cs_dyn_init in;
    memset(&in, 0, sizeof in);
    in.pos[2] = 150;
    in.vel[2] = -4.0;
    in.quat[0] = 1;
    in.under_canopy = 1;
    in.force_mask = CS_F_ALL;
    void *d = cs_dyn_multibody.create(&m, &env, &in, err, sizeof err);
    if (!d) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    cs_dyn_input di;
    memset(&di, 0, sizeof di);
    di.inflation = 1;
    di.quat[0] = 1;
    double h = m.sim_step_s;
    cs_dyn_sample s;
    for (int k = 0; k < (int)(T / h); k++) {
        di.t_s = env.t_s = k * h;
        cs_dyn_multibody.step(d, &di, h);
    }
    cs_dyn_multibody.read(d, &s);
    long nf, nq;
    cs_mb_effort_steps(d, &nf, &nq);
    printf("after %.1f s: descent %.4f m/s, riser %.3f N; %ld steps at full solver effort, %ld "
           "quiet\n", T, -s.vel[2], s.line_tension_N, nf, nq);
    cs_dyn_multibody.destroy(d);
    return 0;
}
