/* The worker pool: `jobs` forked processes (ODE and the sensor models keep process-wide
 * state, so samples never share a process concurrently). The parent hands out sample
 * indices one at a time over a command pipe (two outstanding per worker, so a worker never
 * waits), workers send each cs_batch_result back over their result pipe, and the parent
 * hands results to the sink in index order through a bounded reorder window: memory is
 * constant in the number of samples. */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "batch.h"

#define MAX_JOBS 256
#define PER_WORKER 2 /* indices outstanding per worker */

void cs_batch_run_one(const cs_batch_job *j, int64_t i, cs_batch_result *r)
{
    memset(r, 0, sizeof *r);
    r->index = i;
    struct timespec c0, c1;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    static cs_model m; /* static: the model is large for a worker's stack */
    char err[1024];
    int rc = j->make(j, i, &m, r, err, sizeof err);
    if (rc == 0) rc = cs_batch_mission(&m, j->dynamics, j->firmware, &r->o, err, sizeof err);
    if (rc) {
        memset(&r->o, 0, sizeof r->o);
        r->o.status = CS_MO_ERROR;
        snprintf(r->o.message, sizeof r->o.message, "%s", err);
        snprintf(r->o.reason, sizeof r->o.reason, "error");
        snprintf(r->o.trigger, sizeof r->o.trigger, "none");
        snprintf(r->o.faa, sizeof r->o.faa, "n/a");
        double nan = 0.0 / 0.0;
        r->o.landing_x_m = r->o.landing_y_m = r->o.landing_speed_mps = r->o.impact_energy_J = nan;
        r->o.full_inflation_altitude_m = r->o.deploy_altitude_m = r->o.steady_descent_mps = nan;
        r->o.peak_riser_N = r->o.peak_line_N = r->o.load_fraction = nan;
        r->o.time_to_ground_s = r->o.sim_time_s = nan;
    }
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    r->cpu_s = (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
}

static int read_full(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n) {
        ssize_t k = read(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

static int write_full(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n) {
        ssize_t k = write(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

/* A stop signal to a worker (the whole process group: Ctrl-C, Slurm's scancel; or the
 * worker alone) goes to the parent, which decides: it keeps the finished samples and ends
 * with 128 + signal. The worker itself carries on until its command pipe closes. */
static pid_t g_pool_parent; /* the parent of this worker, set before fork */
static void worker_forward(int sig)
{
    /* never to a new parent (init, after the parent died): only to the pool's own */
    if (g_pool_parent > 1 && getppid() == g_pool_parent) kill(g_pool_parent, sig);
}

static void worker(const cs_batch_job *j, int cmd, int res)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = worker_forward;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    int64_t i;
    static cs_batch_result r;
    while (read_full(cmd, &i, sizeof i) == 0 && i >= 0) {
        cs_batch_run_one(j, i, &r);
        if (write_full(res, &r, sizeof r)) break;
    }
    _exit(0);
}

typedef struct {
    pid_t pid;
    int cmd, res;
    int outstanding;
} wk;

static void stop_workers(wk *w, int n)
{
    for (int k = 0; k < n; k++) {
        if (w[k].cmd >= 0) close(w[k].cmd);
        if (w[k].res >= 0) close(w[k].res);
        if (w[k].pid > 0) kill(w[k].pid, SIGKILL); /* SIGTERM would be forwarded back */
    }
    for (int k = 0; k < n; k++)
        if (w[k].pid > 0) waitpid(w[k].pid, NULL, 0);
}

int64_t cs_pool_run(const cs_batch_job *j, int64_t n, int jobs, cs_batch_sink sink, void *ctx,
                    volatile sig_atomic_t *stop)
{
    if (jobs < 1) jobs = 1;
    if (jobs > MAX_JOBS) jobs = MAX_JOBS;
    if (jobs > n) jobs = n > 0 ? (int)n : 1;
    if (jobs == 1) {
        static cs_batch_result r;
        int64_t i = 0;
        for (; i < n && !(stop && *stop); i++) {
            cs_batch_run_one(j, i, &r);
            if (stop && *stop) break; /* an interrupted sample is not handed over */
            if (sink(ctx, &r)) return i + 1;
        }
        return i;
    }
    void (*old_pipe)(int) = signal(SIGPIPE, SIG_IGN);
    wk w[MAX_JOBS];
    for (int k = 0; k < jobs; k++) w[k] = (wk){0, -1, -1, 0};
    fflush(NULL);
    g_pool_parent = getpid();
    for (int k = 0; k < jobs; k++) {
        int c[2], r[2];
        if (pipe(c) || pipe(r)) {
            perror("chutesim: pipe");
            stop_workers(w, k);
            signal(SIGPIPE, old_pipe);
            return -1;
        }
        pid_t pid = fork();
        if (pid < 0) {
            perror("chutesim: fork");
            close(c[0]), close(c[1]), close(r[0]), close(r[1]);
            stop_workers(w, k);
            signal(SIGPIPE, old_pipe);
            return -1;
        }
        if (pid == 0) {
            close(c[1]);
            close(r[0]);
            for (int q = 0; q < k; q++) close(w[q].cmd), close(w[q].res); /* siblings' ends */
            worker(j, c[0], r[1]);
        }
        close(c[0]);
        close(r[1]);
        w[k] = (wk){pid, c[1], r[0], 0};
    }
    /* reorder window: results [next_out, next_out + cap) */
    int64_t cap = (int64_t)jobs * PER_WORKER * 8;
    cs_batch_result *ring = malloc((size_t)cap * sizeof *ring);
    unsigned char *have = calloc((size_t)cap, 1);
    int64_t next_out = 0, next_assign = 0;
    int failed = 0, done = 0;
    struct pollfd pf[MAX_JOBS];
    while (!done && next_out < n && !(stop && *stop) && ring && have) {
        /* hand out indices */
        for (int k = 0; k < jobs; k++)
            while (w[k].outstanding < PER_WORKER && next_assign < n &&
                   next_assign < next_out + cap) {
                if (write_full(w[k].cmd, &next_assign, sizeof next_assign)) {
                    failed = 1;
                    break;
                }
                next_assign++;
                w[k].outstanding++;
            }
        if (failed) break;
        for (int k = 0; k < jobs; k++) pf[k] = (struct pollfd){w[k].res, POLLIN, 0};
        int pr = poll(pf, (nfds_t)jobs, 500);
        if (pr < 0 && errno == EINTR) continue;
        if (pr < 0) {
            failed = 1;
            break;
        }
        for (int k = 0; k < jobs && !failed; k++) {
            if (!(pf[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            cs_batch_result r;
            if (read_full(w[k].res, &r, sizeof r) || r.index < next_out || r.index >= next_out + cap) {
                failed = 1;
                break;
            }
            w[k].outstanding--;
            ring[r.index % cap] = r;
            have[r.index % cap] = 1;
        }
        while (!failed && next_out < n && have[next_out % cap] && !(stop && *stop)) {
            have[next_out % cap] = 0;
            int s = sink(ctx, &ring[next_out % cap]);
            next_out++;
            if (s) {
                done = 1;
                break;
            }
        }
    }
    /* a worker that ended during a stop (a signal it did not forward in time): the
     * samples handed over so far are a contiguous prefix, kept like any interrupt */
    if (failed && stop && *stop) failed = 0;
    if (failed)
        fprintf(stderr, "chutesim: a worker process ended unexpectedly after %lld samples\n",
                (long long)next_out);
    stop_workers(w, jobs);
    free(ring);
    free(have);
    signal(SIGPIPE, old_pipe);
    return failed ? -1 : next_out;
}

static int64_t pool_exec(void *self, const cs_batch_job *j, int64_t n, int jobs,
                         cs_batch_sink sink, void *ctx, volatile sig_atomic_t *stop)
{
    (void)self;
    return cs_pool_run(j, n, jobs, sink, ctx, stop);
}

const cs_batch_exec *cs_batch_exec_pool(void)
{
    static const cs_batch_exec e = {pool_exec, NULL, 1, 1, "chutesim", NULL};
    return &e;
}
