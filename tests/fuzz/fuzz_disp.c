/* libFuzzer harness: the [dispersion] reader and specs (cs_disp_load_text, cs_disp_add_arg).
 * Input: a model text; if it starts with "--disperse\n", each following line is a --disperse
 * argument instead. Invariants: the result is 0 or 2; an error names its origin first; every
 * accepted spec draws, for a few sample seeds, a model that cs_model_set accepts (no spec is
 * accepted that fails later as a --set the user never typed) with each value inside the
 * parameter's range. Build: scripts/fuzz.sh or CTest disp_fuzz_short. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"
#include "model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok)
{
    if (!ok) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cs_model base, out;
    static int init;
    if (!init) {
        cs_model_default(&base);
        init = 1;
    }
    static cs_disp_set ds;
    memset(&ds, 0, sizeof ds);
    char err[4096];
    int rc;
    if (size >= 11 && !memcmp(data, "--disperse\n", 11)) {
        char *txt = malloc(size - 11 + 1);
        if (!txt) return 0;
        memcpy(txt, data + 11, size - 11);
        txt[size - 11] = 0;
        rc = 0;
        int n = 0;
        for (char *save = NULL, *l = strtok_r(txt, "\n", &save); l && !rc && n < 16;
             l = strtok_r(NULL, "\n", &save), n++) {
            rc = cs_disp_add_arg(&ds, l, &base, err, sizeof err);
            check(rc == 0 || rc == 2);
            if (rc) check(strncmp(err, "--disperse ", 11) == 0);
        }
        free(txt);
    } else {
        rc = cs_disp_load_text(&ds, "fuzz.ini", (const char *)data, size, &base, err, sizeof err);
        check(rc == 0 || rc == 2);
        if (rc) check(strncmp(err, "fuzz.ini", 8) == 0);
    }
    if (rc) return 0;
    double v[CS_BATCH_MAX_DISP];
    for (uint64_t seed = 1; seed <= 3; seed++) {
        check(cs_disp_apply(&ds, &base, seed * 0x9E3779B97F4A7C15ull, &out, v, err, sizeof err) ==
              0);
        for (int k = 0; k < ds.n; k++) check(v[k] >= ds.d[k].p->lo && v[k] <= ds.d[k].p->hi);
    }
    return 0;
}
