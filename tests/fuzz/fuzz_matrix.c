/* libFuzzer harness: the scenario-matrix reader (cs_scen_table_load_text) against the
 * Slybird model. Invariants: the result is 0 or 2; an error names the file first and
 * leaves the table empty; a table that loads has 1.. rows, each with at most
 * CS_SCEN_SET_MAX overrides, a name that fits, a positive line number, and a model built
 * from every row (cs_scen_table_row_model) validates. Build: scripts/fuzz.sh or CTest
 * matrix_fuzz_short. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "scenario_table.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok)
{
    if (!ok) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cs_model base;
    static int init;
    if (!init) {
        cs_model_default(&base);
        base.uav_mass_min_kg = 3.5;
        base.uav_mass_max_kg = 5.0;
        init = 1;
    }
    cs_scen_table t;
    char err[2048];
    int rc = cs_scen_table_load_text("fuzz.scenarios", (const char *)data, size, &base, &t, err,
                                     sizeof err);
    check(rc == 0 || rc == 2);
    if (rc) {
        check(strncmp(err, "fuzz.scenarios", 14) == 0);
        check(t.n == 0 && t.rows == NULL);
        return 0;
    }
    check(t.n >= 1);
    for (size_t i = 0; i < t.n; i++) {
        const cs_scen_row *r = &t.rows[i];
        check(r->n_set >= 0 && r->n_set <= CS_SCEN_SET_MAX);
        check(r->line >= 1 && memchr(r->name, 0, sizeof r->name));
        static cs_model m;
        if (cs_scen_table_row_model(&t, r, &base, &m, err, sizeof err) == 0)
            check(cs_model_validate(&m, err, sizeof err) == 0);
    }
    cs_scen_table_free(&t);
    return 0;
}
