#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aero.h"
#include "dyn.h"
#include "multibody.h"

const cs_dyn_ops *cs_dyn_find(const char *name)
{
    if (!strcmp(name, "lumped")) return &cs_dyn_lumped;
    if (!strcmp(name, "multibody")) return &cs_dyn_multibody;
    return NULL;
}

void *cs_dyn_alloc(size_t size, const cs_model *m, cs_aero **aero, char *err, size_t errsz)
{
    void *p = calloc(1, size);
    if (!p) {
        snprintf(err, errsz, "out of memory");
        return NULL;
    }
    *aero = cs_aero_create(m, err, errsz);
    if (!*aero) {
        free(p);
        return NULL;
    }
    return p;
}
