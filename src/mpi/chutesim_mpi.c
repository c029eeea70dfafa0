/* chutesim-mpi: `montecarlo` and `sweep` with the samples split over MPI ranks. The only
 * code of the project that includes mpi.h.
 *
 * The samples are run in rounds of ROUND_PER_RANK x ranks indices; in a round rank r runs
 * the indices start + r, start + r + R, ... . Rank 0 gathers the round's results
 * (MPI_Gatherv of the fixed-size cs_batch_result records), hands them to the command's sink
 * in index order (samples.csv is written there, streamed) and broadcasts whether to go on
 * (--until-ci, SIGINT/SIGTERM on rank 0). A sample's result depends only on (seed, index), so
 * any rank count gives the same samples.csv as chutesim --jobs J. --jobs is ignored: one
 * process per rank. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"

#define ROUND_PER_RANK 32

typedef struct {
    int rank, size;
} mpi_self;

static int64_t mpi_run(void *self, const cs_batch_job *j, int64_t n, int jobs,
                       cs_batch_sink sink, void *ctx, volatile sig_atomic_t *stop)
{
    const mpi_self *m = self;
    (void)jobs;
    const int64_t per = ROUND_PER_RANK, B = per * m->size;
    const size_t rs = sizeof(cs_batch_result);
    cs_batch_result *mine = malloc((size_t)per * rs);
    char *all = m->rank == 0 ? malloc((size_t)B * rs) : NULL;
    int *counts = malloc((size_t)m->size * sizeof *counts),
        *displs = malloc((size_t)m->size * sizeof *displs);
    int ok = mine && counts && displs && (m->rank != 0 || all);
    int all_ok = 0;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    int64_t delivered = 0;
    int go = all_ok;
    for (int64_t start = 0; start < n && go; start += B) {
        int cnt = 0;
        for (int64_t i = start + m->rank; i < start + B && i < n; i += m->size)
            cs_batch_run_one(j, i, &mine[cnt++]);
        int bytes = (int)(cnt * rs);
        MPI_Gather(&bytes, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
        if (m->rank == 0) {
            displs[0] = 0;
            for (int r = 1; r < m->size; r++) displs[r] = displs[r - 1] + counts[r - 1];
        }
        MPI_Gatherv(mine, bytes, MPI_BYTE, all, counts, displs, MPI_BYTE, 0, MPI_COMM_WORLD);
        if (m->rank == 0) {
            for (int64_t i = start; i < start + B && i < n; i++) {
                if (stop && *stop) {
                    go = 0;
                    break;
                }
                int64_t r = (i - start) % m->size, k = (i - start) / m->size;
                const cs_batch_result *res =
                    (const cs_batch_result *)(all + displs[r] + (size_t)k * rs);
                delivered++;
                if (sink(ctx, res)) {
                    go = 0;
                    break;
                }
            }
        }
        MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    }
    free(mine);
    free(all);
    free(counts);
    free(displs);
    if (!all_ok) {
        if (m->rank == 0) fprintf(stderr, "chutesim-mpi: out of memory\n");
        return -1;
    }
    return delivered;
}

static int mpi_sync(void *self, int rc)
{
    (void)self;
    int worst = 0;
    MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return worst;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    mpi_self s;
    MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &s.size);
    cs_batch_exec ex = {mpi_run, &s, s.rank == 0, s.size, "chutesim-mpi", mpi_sync};
    int rc = 2;
    if (argc >= 2 && !strcmp(argv[1], "montecarlo"))
        rc = cs_montecarlo_main(argc - 2, argv + 2, &ex);
    else if (argc >= 2 && !strcmp(argv[1], "sweep"))
        rc = cs_sweep_main(argc - 2, argv + 2, &ex);
    else if (s.rank == 0)
        fprintf(stderr, "usage: mpirun -np R chutesim-mpi montecarlo|sweep [options of chutesim "
                        "montecarlo|sweep]\n");
    MPI_Finalize();
    return rc;
}
