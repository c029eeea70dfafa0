/* Command-line options of montecarlo and sweep (the same words and messages as the other
 * commands), model loading, signals and the progress bar. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "batch_internal.h"

double cs_mc_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int known(const char *cmd, const char *opt)
{
    static const char *common[] = {"out", "force", "json", "set", "jobs", "firmware",
                                   "dynamics", "seed", NULL};
    static const char *mc[] = {"samples", "disperse", "until-ci", "require", NULL};
    static const char *sw[] = {"grid", NULL};
    for (int i = 0; common[i]; i++)
        if (!strcmp(opt, common[i])) return 1;
    const char **x = !strcmp(cmd, "sweep") ? sw : mc;
    for (int i = 0; x[i]; i++)
        if (!strcmp(opt, x[i])) return 1;
    return 0;
}

#define USAGE_ERR(...)                                                                          \
    do {                                                                                        \
        if (!quiet) {                                                                           \
            fprintf(stderr, "chutesim %s: ", cmd);                                              \
            fprintf(stderr, __VA_ARGS__);                                                       \
            fprintf(stderr, "\n");                                                              \
        }                                                                                       \
        return 2;                                                                               \
    } while (0)

static int real_arg(const char *v, double *x)
{
    char *end;
    *x = strtod(v, &end);
    return *v && !*end && isfinite(*x);
}

int cs_mc_parse(cs_mc_args *a, int argc, char **argv, const char *cmd, const char *usage,
                int quiet)
{
    memset(a, 0, sizeof *a);
    a->seed = -1;
    a->dynamics = "lumped";
    a->firmware = "sil";
    a->samples = 1000;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    a->jobs = ncpu > 0 ? (int)ncpu : 1;
    a->until_ci = NAN;
    a->require = NAN;
    int npos = 0;
    for (int i = 0; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
            if (!quiet) fputs(usage, stdout);
            return 3;
        }
        if (s[0] == '-' && s[1] == '-') {
            char opt[64];
            snprintf(opt, sizeof opt, "%s", s + 2);
            const char *v = NULL;
            char *eq = strchr(opt, '=');
            if (eq) {
                *eq = 0;
                v = strchr(s, '=') + 1;
            }
            if (!known(cmd, opt))
                USAGE_ERR("unknown option '%s' (see chutesim %s --help)", s, cmd);
            if (!strcmp(opt, "json")) {
                a->json = 1;
                continue;
            }
            if (!strcmp(opt, "force")) {
                a->force = 1;
                continue;
            }
            if (!v) {
                if (i + 1 >= argc)
                    USAGE_ERR("option %s needs a value (see chutesim %s --help)", s, cmd);
                v = argv[++i];
            }
            double x;
            if (!strcmp(opt, "out")) {
                a->out_dir = v;
            } else if (!strcmp(opt, "set")) {
                if (a->nsets >= CS_MC_MAX_ARGS) USAGE_ERR("too many --set (max %d)", CS_MC_MAX_ARGS);
                a->sets[a->nsets++] = v;
            } else if (!strcmp(opt, "disperse")) {
                if (a->ndisperse >= CS_MC_MAX_ARGS)
                    USAGE_ERR("too many --disperse (max %d)", CS_MC_MAX_ARGS);
                a->disperse[a->ndisperse++] = v;
            } else if (!strcmp(opt, "grid")) {
                if (a->ngrid >= CS_SWEEP_MAX_GRID)
                    USAGE_ERR("--grid %s: too many grid keys (allowed: at most %d)", v,
                              CS_SWEEP_MAX_GRID);
                a->grid[a->ngrid++] = v;
            } else if (!strcmp(opt, "dynamics")) {
                if (strcmp(v, "lumped") && strcmp(v, "multibody"))
                    USAGE_ERR("--dynamics %s: unknown model (allowed: lumped|multibody)", v);
                a->dynamics = v;
            } else if (!strcmp(opt, "firmware")) {
                if (strcmp(v, "none") && strcmp(v, "sil") && strcmp(v, "pil"))
                    USAGE_ERR("--firmware %s: unknown mode (allowed: none|sil|pil)", v);
                a->firmware = v;
            } else if (!strcmp(opt, "seed")) {
                if (!real_arg(v, &x) || x < 0 || x > 2147483647 || x != floor(x))
                    USAGE_ERR("--seed %s: not an integer (allowed: 0 .. 2147483647)", v);
                a->seed = (long)x;
            } else if (!strcmp(opt, "samples")) {
                if (!real_arg(v, &x) || x < 1 || x > 1e9 || x != floor(x))
                    USAGE_ERR("--samples %s: not a count (allowed: integer 1 .. 1000000000)", v);
                a->samples = (long)x;
                a->samples_given = 1;
            } else if (!strcmp(opt, "jobs")) {
                if (!real_arg(v, &x) || x < 1 || x > 256 || x != floor(x))
                    USAGE_ERR("--jobs %s: not a count (allowed: integer 1 .. 256)", v);
                a->jobs = (int)x;
            } else if (!strcmp(opt, "until-ci")) {
                if (!real_arg(v, &x) || !(x > 0 && x < 1))
                    USAGE_ERR("--until-ci %s: bad width (allowed: 0 < W < 1, the width of the "
                              "95 %% interval of the safe fraction)", v);
                a->until_ci = x;
            } else if (!strcmp(opt, "require")) {
                if (!real_arg(v, &x) || !(x >= 0 && x <= 1))
                    USAGE_ERR("--require %s: bad fraction (allowed: 0 .. 1)", v);
                a->require = x;
            }
            continue;
        }
        if (npos >= 1) USAGE_ERR("unexpected argument '%s' (see chutesim %s --help)", s, cmd);
        a->model_path = s;
        npos++;
    }
    if (!a->model_path) a->model_path = "models/slybird.ini";
    if (!isnan(a->until_ci) && !a->samples_given) a->samples = 100000;
    if (!strcmp(cmd, "sweep") && a->ngrid == 0)
        USAGE_ERR("needs at least one --grid KEY=LO:HI:STEP (see chutesim sweep --help)");
    return 0;
}

int cs_mc_load_model(const cs_mc_args *a, cs_model *m, int quiet)
{
    char err[1024];
    if (cs_model_load(m, a->model_path, err, sizeof err)) {
        if (!quiet) fprintf(stderr, "chutesim: %s\n", err);
        return 2;
    }
    for (int i = 0; i < a->nsets; i++)
        if (cs_model_set(m, a->sets[i], err, sizeof err)) {
            if (!quiet) fprintf(stderr, "chutesim: %s\n", err);
            return 2;
        }
    if (a->seed >= 0) m->sim_seed = (int)a->seed;
    return 0;
}

volatile sig_atomic_t cs_mc_stop;
static struct sigaction g_old_int, g_old_term;

static void on_signal(int sig) { cs_mc_stop = sig; }

void cs_mc_signals_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &g_old_int);
    sigaction(SIGTERM, &sa, &g_old_term);
}

void cs_mc_signals_restore(void)
{
    sigaction(SIGINT, &g_old_int, NULL);
    sigaction(SIGTERM, &g_old_term, NULL);
}

static void fmt_dur(double s, char *b, size_t n)
{
    if (!(s >= 0) || s > 1e8) snprintf(b, n, "?");
    else if (s < 60) snprintf(b, n, "%.0fs", s);
    else if (s < 3600) snprintf(b, n, "%dm%02ds", (int)(s / 60), (int)s % 60);
    else snprintf(b, n, "%dh%02dm", (int)(s / 3600), (int)(s / 60) % 60);
}

/* Progress on stderr. On a terminal: a bar redrawn at most 10 times a second. Elsewhere (a
 * batch log, Slurm's output file): nothing for the first 10 s, then a line at each 10 % and
 * at least once a minute, and a last line if any was written. Both give the elapsed time and
 * the estimated time left at the rate so far. */
void cs_mc_progress(const char *what, long done, long total, const char *extra, int final)
{
    static int tty = -1, lines;
    static double last, start, last_line;
    static long done0, last_decile, last_done = -1;
    double t = cs_mc_now();
    if (tty < 0) {
        tty = isatty(2);
        start = last_line = t;
        done0 = done;
    }
    double f = total > 0 ? (double)done / total : 0;
    if (f > 1) f = 1;
    long dec = (long)(f * 10);
    if (!tty ? (final ? lines == 0 || done == last_done
                      : (t - start < 10 || (dec == last_decile && t - last_line < 60)))
             : (!final && t - last < 0.1))
        return; /* called once a sample: the times are formatted only for a line written */
    char el[32], left[32];
    fmt_dur(t - start, el, sizeof el);
    fmt_dur(done > done0 ? (t - start) / (double)(done - done0) * (double)(total - done) : -1,
            left, sizeof left);
    if (!tty) {
        last_decile = dec;
        last_done = done;
        last_line = t;
        lines++;
        fprintf(stderr, "%s: %ld/%ld (%.0f %%) %s%s%s elapsed, %s left\n", what, done, total,
                100 * f, extra ? extra : "", extra && extra[0] ? ", " : "", el, final ? "0s" : left);
        fflush(stderr);
        return;
    }
    last = t;
    int w = 30, k = (int)(f * w);
    char bar[40];
    for (int i = 0; i < w; i++) bar[i] = i < k ? '#' : '.';
    bar[w] = 0;
    fprintf(stderr, "\r%s [%s] %ld/%ld %s%s%s elapsed, %s left   ", what, bar, done, total,
            extra ? extra : "", extra && extra[0] ? ", " : "", el, final ? "0s" : left);
    if (final) fputc('\n', stderr);
    fflush(stderr);
}

int cs_batch_outdir_begin(const char *cmd, const cs_mc_args *a, const char *model,
                          const char *suffix, const cs_batch_exec *ex, cs_outdir *o)
{
    char outd[1100], err[2048];
    if (a->out_dir)
        snprintf(outd, sizeof outd, "%s", a->out_dir);
    else
        snprintf(outd, sizeof outd, "renders/%s-%s", model, suffix);
    if (cs_outdir_begin(o, outd, a->force, err, sizeof err)) {
        fprintf(stderr, "chutesim %s: %s\n", cmd, err);
        if (ex->sync) ex->sync(ex->self, 2);
        return 2;
    }
    return 0;
}
