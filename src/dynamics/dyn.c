#include <string.h>

#include "dyn.h"

const cs_dyn_ops *cs_dyn_find(const char *name)
{
    if (!strcmp(name, "lumped")) return &cs_dyn_lumped;
    return NULL; /* multibody: add &cs_dyn_multibody here when it exists */
}
