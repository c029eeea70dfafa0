/* chutesim params: every parameter with value, unit, range and doc. */
#include <stdio.h>

#include "cli.h"

static const char *k_usage =
    "usage: chutesim params [MODEL] [--markdown] [--set S.K=V]...\n"
    "  Lists every parameter: section.key, value, unit, allowed range, meaning.\n"
    "  --markdown prints the model-file reference table used in README.md.\n";

int cs_cmd_params(int argc, char **argv)
{
    cs_cli c;
    int r = cs_cli_parse(&c, argc, argv, "params", "set,markdown", k_usage);
    if (r) return r == 3 ? 0 : r;
    cs_model m;
    if (c.markdown && c.npositional == 0 && c.nsets == 0)
        cs_model_default(&m);
    else if (cs_cli_load_model(&c, &m))
        return 2;
    cs_model_print(stdout, &m, c.markdown);
    return 0;
}
