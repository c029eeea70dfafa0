/* cs_batch: many missions from one model. Dispersion specs ([dispersion] and --disperse),
 * per-sample seeding, one lean mission per sample, a pool of forked worker processes,
 * statistics (Wilson interval, landing ellipses, percentiles, Spearman) and the outputs of
 * `chutesim montecarlo` and `chutesim sweep` (docs/MONTECARLO.md).
 *
 * Reproducibility: sample i's inputs and outcome are a function of (seed, i) alone. The
 * sample seed is cs_batch_sample_seed(seed, i); each dispersed key draws from its own GSL
 * generator seeded from (sample seed, key name); the mission's sim.seed is derived from
 * the sample seed too. Where a sample runs (which worker, which MPI rank) cannot change it. */
#ifndef CS_BATCH_H
#define CS_BATCH_H
#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "model.h"

#define CS_BATCH_MAX_DISP 32
#define CS_BATCH_MAX_CHOICE 16

/* ---- dispersions ------------------------------------------------------------------- */
typedef enum { CS_DS_NORMAL_ABOUT = 0, CS_DS_NORMAL, CS_DS_UNIFORM, CS_DS_CHOICE } cs_disp_kind;

typedef struct {
    const cs_param_info *p;
    char key[128];              /* "section.key" */
    cs_disp_kind kind;
    double mean, sigma, lo, hi; /* normal: mean (model value for NORMAL_ABOUT), sigma;
                                   uniform: lo, hi */
    int nchoice;
    char choice[CS_BATCH_MAX_CHOICE][48]; /* choice words, as written */
    double choice_val[CS_BATCH_MAX_CHOICE]; /* their values (enum: the word's index) */
    char origin[300];           /* "FILE:LINE" or "--disperse KEY=SPEC" */
} cs_disp;

typedef struct {
    int n;
    cs_disp d[CS_BATCH_MAX_DISP];
} cs_disp_set;

/* Parse SPEC for KEY ("section.key") against the model base (after --set). origin names the
 * place for messages. 0, or 2 with "ORIGIN: KEY = SPEC: what is wrong (allowed: ...)". */
int cs_disp_parse(cs_disp *d, const char *key, const char *spec, const cs_model *base,
                  const char *origin, char *err, size_t errsz);
/* Add or replace (same key) one dispersion. 0 or 2. */
int cs_disp_set_put(cs_disp_set *s, const cs_disp *d, char *err, size_t errsz);
/* Read the [dispersion] section of the model file (other sections are the model loader's).
 * 0 or 2 with FILE:LINE in the message. */
int cs_disp_load_file(cs_disp_set *s, const char *path, const cs_model *base, char *err,
                      size_t errsz);
/* cs_disp_load_file of a model text in memory (path names it in messages). */
int cs_disp_load_text(cs_disp_set *s, const char *path, const char *text, size_t len,
                      const cs_model *base, char *err, size_t errsz);
/* One --disperse argument "KEY=SPEC". 0 or 2. */
int cs_disp_add_arg(cs_disp_set *s, const char *arg, const cs_model *base, char *err,
                    size_t errsz);

/* splitmix64 finaliser and the per-sample seed (seed, i) -> 64-bit sample seed. */
uint64_t cs_splitmix64(uint64_t x);
uint64_t cs_batch_sample_seed(uint64_t seed, uint64_t index);
/* sim.seed of a sample: the top 31 bits of the sample seed. */
int cs_batch_sim_seed(uint64_t sample_seed);

/* Draw every dispersion for one sample into values[] (numeric value, or the index of the
 * choice for choice specs) and apply them to *out (a copy of base) through cs_model_set,
 * with the sample's sim.seed. 0, or 2 with the message in err. */
int cs_disp_apply(const cs_disp_set *s, const cs_model *base, uint64_t sample_seed,
                  cs_model *out, double *values, char *err, size_t errsz);
/* The text a dispersed value is written as in samples.csv and applied with --set
 * (shortest round-trip %g, or the choice word). */
void cs_disp_format(const cs_disp *d, double value, char *buf, size_t n);

/* ---- one mission ------------------------------------------------------------------- */
enum { CS_MO_OK = 0, CS_MO_DIVERGED = 1, CS_MO_ERROR = 2 };

typedef struct {
    int status;                 /* CS_MO_* */
    int deployed, landed, safe;
    char trigger[16];           /* deploy_trigger word or "none" */
    char reason[96];            /* why unsafe ("safe" when safe), the verdict's first reason whole */
    char faa[32];               /* cs_faa_category of the impact energy */
    double landing_x_m, landing_y_m, landing_speed_mps, impact_energy_J;
    double full_inflation_altitude_m, deploy_altitude_m, steady_descent_mps;
    double time_to_ground_s, sim_time_s, wall_s;
    /* the structural verdict: peak riser and single-line load [N], the load fraction (the
     * largest load / allowed over lines, riser and attachment: 1 / (1 + structural_margin),
     * > 1 overloaded; NaN before line stretch) and 1 when the pack struck the airframe */
    double peak_riser_N, peak_line_N, load_fraction;
    int pack_contact;
    char message[160];          /* diagnostic for status != ok */
} cs_mission_outcome;

/* Runs one mission of model m (dynamics lumped|multibody, firmware none|sil|pil) on the lean
 * path: no log, no files. Fills *o (a diverged run is an outcome, status CS_MO_DIVERGED).
 * 0, or 2 with err for an input error (unknown dynamics, firmware that cannot be created).
 * This is the only place a Monte Carlo sample meets the simulator. */
int cs_batch_mission(const cs_model *m, const char *dynamics, const char *firmware,
                     cs_mission_outcome *o, char *err, size_t errsz);

/* ---- jobs, results and the worker pool --------------------------------------------- */
typedef struct {
    int64_t index;
    uint64_t seed64;            /* sample seed (montecarlo) */
    int32_t sim_seed;           /* sim.seed the mission ran with */
    int32_t pad;
    double cpu_s;               /* CPU seconds the sample took (its process's thread) */
    double in[CS_BATCH_MAX_DISP]; /* dispersed (or grid) inputs */
    cs_mission_outcome o;
} cs_batch_result;

typedef struct cs_batch_job cs_batch_job;
struct cs_batch_job {
    const cs_model *base;
    const char *dynamics, *firmware;
    /* Make sample i's model (a modified copy of base) and its inputs into r->in,
     * r->seed64, r->sim_seed. 0 or 2 (err). */
    int (*make)(const cs_batch_job *j, int64_t i, cs_model *m, cs_batch_result *r, char *err,
                size_t errsz);
    const void *ctx;
};
/* make + mission for index i (never fails: errors become status CS_MO_ERROR). */
void cs_batch_run_one(const cs_batch_job *j, int64_t i, cs_batch_result *r);

/* Results are handed over in index order; the sink returns 0 to go on, 1 to stop. */
typedef int (*cs_batch_sink)(void *ctx, const cs_batch_result *r);

/* Runs indices 0..n-1 on `jobs` forked worker processes (jobs 1: in this process), calling
 * sink in index order. *stop (may be NULL) is polled: when it becomes nonzero no more
 * results are handed over. Returns the number of results handed over, or -1 if the
 * workers could not be started or died (message on stderr). */
int64_t cs_pool_run(const cs_batch_job *j, int64_t n, int jobs, cs_batch_sink sink, void *ctx,
                    volatile sig_atomic_t *stop);

/* ---- statistics -------------------------------------------------------------------- */
/* Wilson score interval for k successes of n at normal quantile z (1.959964 for 95 %). */
void cs_wilson(long k, long n, double z, double *lo, double *hi);
/* Ellipse of a 2x2 covariance [[sxx, sxy], [sxy, syy]] at k sigma: semi-axes k*sqrt(eig),
 * angle of the major axis from +x, degrees in (-90, 90]. 0, or -1 if not finite. */
int cs_cov_ellipse(double sxx, double sxy, double syy, double k, double *semi_major,
                   double *semi_minor, double *angle_deg);
/* Percentile p (0..100) of x[0..n) (sorted in place), linear interpolation (type 7). */
double cs_percentile_sorted(const double *sorted, size_t n, double p);
/* Spearman rank correlation of x and y (pairs where both are finite; average ranks for
 * ties). NaN with fewer than 3 pairs or zero variance. */
double cs_spearman(const double *x, const double *y, size_t n);

/* ---- the commands (argument parsing, outputs) -------------------------------------- */
/* How a command's samples are executed: the fork pool (chutesim) or MPI (chutesim-mpi).
 * run has the contract of cs_pool_run; on an MPI rank other than 0 it returns after its
 * share with sink never called. is_root: 1 on the process that writes outputs. */
typedef struct {
    int64_t (*run)(void *self, const cs_batch_job *j, int64_t n, int jobs, cs_batch_sink sink,
                   void *ctx, volatile sig_atomic_t *stop);
    void *self;
    int is_root;
    int ranks;                  /* MPI ranks (1 for the pool) */
    const char *prog;           /* "chutesim" or "chutesim-mpi" */
    /* MPI: every rank passes its status before the run; returns the largest (NULL: pool) */
    int (*sync)(void *self, int rc);
} cs_batch_exec;

/* `montecarlo ARGS...` and `sweep ARGS...` (argv after the command word). Exit status. */
int cs_montecarlo_main(int argc, char **argv, const cs_batch_exec *ex);
int cs_sweep_main(int argc, char **argv, const cs_batch_exec *ex);
/* The fork-pool executor. */
const cs_batch_exec *cs_batch_exec_pool(void);
/* argv[0] of chutesim or chutesim-mpi: the commands printed for re-running a sample name
 * the chutesim beside it ("build/chutesim-mpi" -> "build/chutesim"; no directory: chutesim). */
void cs_batch_set_program(const char *argv0);
#endif
