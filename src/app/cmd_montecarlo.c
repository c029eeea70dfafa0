/* chutesim montecarlo: dispersed missions on a pool of worker processes (src/batch). */
#include "batch.h"
#include "cli.h"

int cs_cmd_montecarlo(int argc, char **argv)
{
    return cs_montecarlo_main(argc, argv, cs_batch_exec_pool());
}
