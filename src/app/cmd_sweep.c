/* chutesim sweep: one mission per point of a parameter grid (src/batch). */
#include "batch.h"
#include "cli.h"

int cs_cmd_sweep(int argc, char **argv)
{
    return cs_sweep_main(argc, argv, cs_batch_exec_pool());
}
