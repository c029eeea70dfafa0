/* chutesim: parachute recovery simulator for small UAVs. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

#ifndef CS_VERSION
#define CS_VERSION "0.1.0"
#endif

static void usage(FILE *f)
{
    fputs("chutesim " CS_VERSION " - parachute recovery simulator for small UAVs\n"
          "\n"
          "usage:\n"
          "  chutesim design    [MODEL] [--json]\n"
          "  chutesim run       [MODEL] [--dynamics 2dof|lumped|multibody] [--firmware none|sil|pil]\n"
          "                             [--render] [--out DIR] [--force] [--json] [--seed N] [--set S.K=V]...\n"
          "  chutesim compare   [MODEL] [--out DIR] [--json] [--render] [--set S.K=V]...\n"
          "  chutesim scenarios [MODEL] [--firmware sil|pil] [--out DIR] [--json] [--only NAME]\n"
          "  chutesim render    RUN_DIR [--width W] [--height H] [--fps F]\n"
          "  chutesim params    [MODEL]\n"
          "  chutesim montecarlo [MODEL] [--samples N] [--jobs J] [--disperse KEY=SPEC]... [--until-ci W]\n"
          "                             [--require P] [--firmware ...] [--out DIR] [--force] [--json] [--seed N]\n"
          "  chutesim sweep     [MODEL] --grid KEY=LO:HI:STEP [--grid ...] [--jobs J] [--out DIR] [--json]\n"
          "  chutesim --help | --version;  chutesim COMMAND --help\n"
          "\n"
          "MODEL defaults to models/slybird.ini. Exit: 0 ok, 1 run failed, 2 usage/input error.\n",
          f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) {
        puts("chutesim " CS_VERSION);
        return 0;
    }
    struct {
        const char *name;
        int (*fn)(int, char **);
    } cmds[] = {{"design", cs_cmd_design},   {"run", cs_cmd_run},
                {"params", cs_cmd_params},   {"compare", cs_cmd_compare},
                {"scenarios", cs_cmd_scenarios}, {"render", cs_cmd_render},
                {"montecarlo", cs_cmd_montecarlo}, {"sweep", cs_cmd_sweep}};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (!strcmp(cmd, cmds[i].name)) return cmds[i].fn(argc - 2, argv + 2);
    fprintf(stderr, "chutesim: unknown command '%s' (allowed: design, run, compare, scenarios, "
                    "render, params, montecarlo, sweep)\n",
            cmd);
    return 2;
}
