/* The common ending of run, compare and scenarios: commit the staging directory, then print
 * the JSON document (--json) or the command's text. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int cs_app_finish(const char *cmd, cs_outdir *o, int io_err, const cJSON *doc, int json,
                  void (*text)(void *ctx, const char *final_dir), void *ctx)
{
    char err[1024];
    if (io_err) {
        fprintf(stderr, "chutesim %s: cannot write the outputs in %s\n", cmd, o->stage_dir);
        cs_outdir_abort(o);
        return 1;
    }
    if (cs_outdir_commit(o, err, sizeof err)) {
        fprintf(stderr, "chutesim %s: %s\n", cmd, err);
        return 1;
    }
    if (json) {
        char *t = cJSON_Print(doc);
        puts(t);
        free(t);
    } else if (text) {
        text(ctx, o->final_dir);
    }
    return 0;
}

int cs_app_begin(const char *cmd, const cs_cli *c, const char *model_name, const char *suffix,
                 cs_outdir *o)
{
    char outd[1024], err[1024];
    if (c->out_dir)
        snprintf(outd, sizeof outd, "%s", c->out_dir);
    else
        snprintf(outd, sizeof outd, "renders/%s-%s", model_name, suffix);
    if (cs_outdir_begin(o, outd, c->force, err, sizeof err)) {
        fprintf(stderr, "chutesim %s: %s\n", cmd, err);
        return 2;
    }
    return 0;
}
