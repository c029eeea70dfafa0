/* ODE's lifetime and random-number policy.
 *
 * Lifetime: one reference count for the process, one per live world. Every model makes its
 * world with cs_ode_world_create() and ends it with cs_ode_world_destroy(); the first world
 * initialises ODE (dInitODE2), the end of the last closes it (dCloseODE). The count is a
 * plain int: create and destroy models from one thread.
 *
 * Random numbers. A mission draws from three generators, each seeded from sim.seed:
 *  - the turbulence (GSL, owned by the sim's environment, one per mission);
 *  - the sensor noise (the vehicle layer's own generator, one per mission);
 *  - ODE's dRandGetSeed/dRandSetSeed generator, used by dWorldQuickStep to reorder its
 *    constraint rows (the multibody model). This one is ODE's single process-wide state:
 *    it is NOT per world and NOT thread-safe.
 * What that means:
 *  - Missions run one after another in one process are each reproducible: the multibody
 *    model seeds the generator with sim.seed in its create() (cs_ode_seed), so a mission
 *    does not depend on what ran before it. The lumped model uses dWorldStep, which draws
 *    nothing.
 *  - Two multibody missions stepped in turn in one process (interleaved, e.g. a compare
 *    stepping both models side by side) share the stream: each one's QuickStep ordering then
 *    depends on the other's progress, and neither is reproducible on its own.
 *  - Threads: multibody missions must not run in threads of one process (shared generator,
 *    shared reference count, ODE built without per-thread data).
 * A batch driver (Monte Carlo, sweeps) therefore runs its missions sequentially inside a
 * process and gets parallelism from worker processes (fork/exec, MPI ranks), one mission at
 * a time per worker, each mission seeded from its own sample seed. */
#include "ode_life.h"

static int g_users;

dWorldID cs_ode_world_create(void)
{
    if (g_users++ == 0) dInitODE2(0);
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, 0);
    return w;
}

void cs_ode_world_destroy(dWorldID w)
{
    dWorldDestroy(w);
    if (g_users > 0 && --g_users == 0) dCloseODE();
}

void cs_ode_seed(unsigned long seed)
{
    dRandSetSeed(seed);
}

int cs_ode_users(void)
{
    return g_users;
}
