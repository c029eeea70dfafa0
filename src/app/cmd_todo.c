/* Commands not built yet: they say so and exit 2 instead of pretending. */
#include <stdio.h>

#include "cli.h"

static int todo(const char *cmd, const char *issue)
{
    fprintf(stderr, "chutesim %s: not implemented yet (%s)\n", cmd, issue);
    return 2;
}

int cs_cmd_scenarios(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return todo("scenarios", "needs the firmware in the loop");
}

