/* The common beginning and ending of run, compare and scenarios: stop handlers and the
 * staging directory; commit it (or remove it on an I/O error or a stop signal), then print
 * the JSON document (--json) or the command's text. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int cs_app_stopped(const char *cmd, cs_outdir *o)
{
    if (!cs_stop_requested()) return 0;
    cs_outdir_abort(o);
    fprintf(stderr, "chutesim %s: interrupted by signal %d; nothing written\n", cmd,
            cs_stop_requested());
    return cs_stop_exit_code(1);
}

int cs_app_finish(const char *cmd, cs_outdir *o, int io_err, const cJSON *doc, int json,
                  void (*text)(void *ctx, const char *final_dir), void *ctx)
{
    char err[1024];
    int st = cs_app_stopped(cmd, o);
    if (st) return st;
    if (io_err) {
        const char *why = cs_output_error();
        fprintf(stderr, "chutesim %s: cannot write the outputs in %s: %s; nothing written\n", cmd,
                o->final_dir, why[0] ? why : "a file could not be written");
        cs_outdir_abort(o);
        return 1;
    }
    if (cs_outdir_commit(o, err, sizeof err)) { /* the staging directory is already removed */
        fprintf(stderr, "chutesim %s: %s\n", cmd, err);
        return cs_stop_exit_code(1);
    }
    cs_outdir_say_replaced(cmd, o);
    if (json) {
        char *t = cJSON_Print(doc);
        if (t) puts(t);
        free(t);
    } else if (text) {
        text(ctx, o->final_dir);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) return 1;
    return 0;
}

int cs_app_begin(const char *cmd, const cs_cli *c, const char *model_name, const char *suffix,
                 cs_outdir *o)
{
    char defd[1024], err[1024];
    snprintf(defd, sizeof defd, "renders/%s-%s", model_name, suffix);
    const char *outd = c->out_dir ? c->out_dir : defd; /* never truncated: begin checks length */
    /* before the staging directory exists: from here on a signal only sets the flag, polled
     * once per step; the command then removes its staging directory and exits 128 + signal */
    cs_outdir_install_signal_handlers();
    /* a file-size limit (ulimit -f) is a failed write (EFBIG), not a kill by SIGXFSZ */
    signal(SIGXFSZ, SIG_IGN);
    int rc = cs_outdir_begin(o, outd, c->force, err, sizeof err);
    if (rc) {
        fprintf(stderr, "chutesim %s: %s\n", cmd, err);
        return rc;
    }
    return 0;
}
