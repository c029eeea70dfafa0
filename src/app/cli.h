/* Command-line options shared by the commands. */
#ifndef CS_CLI_H
#define CS_CLI_H
#include "model.h"

typedef struct {
    const char *model_path;
    const char *out_dir;
    const char *dynamics;   /* 2dof | lumped | multibody */
    const char *firmware;   /* none | sil | pil */
    const char *only;
    int json, force, render, markdown, video;
    long seed;              /* -1: the model's sim.seed */
    int width, height;
    double fps;
    const char *sets[64];
    int nsets;
    const char *positional[4];
    int npositional;
} cs_cli;

/* Parse argv after the command word. allowed: option names accepted by the command
 * (e.g. "json,set,out"). 0 ok, 2 usage error (message printed), 3 --help printed. */
int cs_cli_parse(cs_cli *c, int argc, char **argv, const char *cmd, const char *allowed,
                 const char *usage);
/* Load MODEL (default models/slybird.ini) and apply --set overrides. 0 or 2 (printed). */
int cs_cli_load_model(const cs_cli *c, cs_model *m);
/* Progress bar on stderr when it is a terminal. */
void cs_progress(const char *what, double frac, int done);

int cs_cmd_design(int argc, char **argv);
int cs_cmd_run(int argc, char **argv);
int cs_cmd_params(int argc, char **argv);
int cs_cmd_compare(int argc, char **argv);
int cs_cmd_scenarios(int argc, char **argv);
int cs_cmd_render(int argc, char **argv);
int cs_cmd_montecarlo(int argc, char **argv);
int cs_cmd_sweep(int argc, char **argv);
#endif
