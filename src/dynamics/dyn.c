#include <string.h>

#include "dyn.h"
#include "multibody.h"

const cs_dyn_ops *cs_dyn_find(const char *name)
{
    if (!strcmp(name, "lumped")) return &cs_dyn_lumped;
    if (!strcmp(name, "multibody")) return &cs_dyn_multibody;
    return NULL;
}
