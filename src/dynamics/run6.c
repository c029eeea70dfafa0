/* Placeholder until the 6-DOF models land: says so honestly. */
#include <stdio.h>

#include "run.h"

int cs_run_6dof(const cs_model *m, const char *dynamics, const char *firmware, cs_outdir *o,
                cs_summary *s)
{
    (void)m;
    (void)o;
    (void)s;
    (void)firmware;
    fprintf(stderr, "chutesim run: --dynamics %s is not implemented yet\n", dynamics);
    return 2;
}
