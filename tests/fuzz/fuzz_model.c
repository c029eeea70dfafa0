/* libFuzzer harness: the strict model reader (cs_model_load_text) and --set
 * (cs_model_set_all). Input: a model file; if it starts with "--set\n", the following lines
 * are --set assignments (at most 16) applied to the default model instead.
 * Invariants: the result is 0 or 2; an error names the file (or the --set) first; a
 * model that loads validates, holds every value inside its allowed range, and survives a
 * write/load round trip unchanged. Build: scripts/fuzz.sh or CTest model_fuzz_short. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok)
{
    if (!ok) abort();
}

static void check_ranges(const cs_model *m)
{
    size_t n;
    const cs_param_info *p = cs_params(&n);
    char err[2048];
    check(cs_model_validate(m, err, sizeof err) == 0);
    for (size_t i = 0; i < n; i++) {
        const char *b = (const char *)m + p[i].offset;
        switch (p[i].type) {
        case CS_PT_REAL: {
            double v = *(const double *)b;
            check(v >= p[i].lo && v <= p[i].hi);
            break;
        }
        case CS_PT_INT:
        case CS_PT_BOOL: {
            int v = *(const int *)b;
            check(v >= p[i].lo && v <= p[i].hi);
            break;
        }
        case CS_PT_ENUM: {
            int v = *(const int *)b;
            check(v >= 0 && v < p[i].nwords);
            break;
        }
        case CS_PT_TABLE: {
            const cs_table *t = (const cs_table *)b;
            check(t->n >= 1 && t->n <= CS_TABLE_MAX);
            for (int k = 0; k < t->n; k++) check(t->v[k] >= p[i].lo && t->v[k] <= p[i].hi);
            break;
        }
        }
    }
}

static void round_trip(const cs_model *a)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    check(f != NULL);
    check(cs_model_write_ini(f, a) == 0);
    fclose(f);
    cs_model *b = malloc(sizeof *b);
    char err[2048];
    check(b != NULL);
    int r = cs_model_load_text(b, "roundtrip.ini", buf, len, err, sizeof err);
    if (r) fprintf(stderr, "round trip: %s\n", err);
    check(r == 0);
    size_t n;
    const cs_param_info *p = cs_params(&n);
    for (size_t i = 0; i < n; i++) {
        char va[1024], vb[1024];
        cs_param_format(a, &p[i], va, sizeof va);
        cs_param_format(b, &p[i], vb, sizeof vb);
        check(strcmp(va, vb) == 0);
    }
    free(b);
    free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cs_model m;
    char err[2048];
    err[0] = 0;
    if (size >= 6 && memcmp(data, "--set\n", 6) == 0) {
        char *text = malloc(size - 6 + 1);
        check(text != NULL);
        memcpy(text, data + 6, size - 6);
        text[size - 6] = 0;
        const char *sets[16];
        int n = 0;
        for (char *s = text, *nl; n < 16 && *s; s = nl + 1) {
            nl = strchr(s, '\n');
            if (nl) *nl = 0;
            sets[n++] = s;
            if (!nl) break;
        }
        cs_model_default(&m);
        int r = cs_model_set_all(&m, sets, n, err, sizeof err);
        check(r == 0 || r == 2);
        if (r == 0)
            check_ranges(&m);
        else
            check(strncmp(err, "--set ", 6) == 0);
        free(text);
        return 0;
    }
    int r = cs_model_load_text(&m, "fuzz.ini", (const char *)data, size, err, sizeof err);
    check(r == 0 || r == 2);
    if (r == 2) {
        /* "fuzz.ini: ..." or "fuzz.ini:N: ..." with N >= 1 (never line 0) */
        check(strncmp(err, "fuzz.ini:", 9) == 0);
        if (err[9] != ' ') {
            char *end;
            long line = strtol(err + 9, &end, 10);
            check(line >= 1 && end > err + 9 && *end == ':');
        }
        return 0;
    }
    check_ranges(&m);
    round_trip(&m);
    return 0;
}
