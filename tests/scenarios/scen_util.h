/* Helpers of the scenarios CLI tests: run chutesim ($CHUTESIM) with arguments, capture its
 * stdout and stderr, parse the scenario JSON. */
#ifndef SCEN_UTIL_H
#define SCEN_UTIL_H
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct {
    int status;   /* exit status */
    char *out;    /* stdout (malloc) */
    char *err;    /* stderr (malloc) */
} scen_cmd;

static char *scen_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return calloc(1, 1);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = calloc(1, (size_t)n + 1);
    if (b && n > 0 && fread(b, 1, (size_t)n, f) != (size_t)n) b[0] = 0;
    fclose(f);
    return b;
}

/* Runs "$CHUTESIM args" (args already shell-quoted); the tmp prefix holds the captures. */
static scen_cmd scen_run(const char *tmp, const char *args)
{
    scen_cmd r;
    const char *exe = getenv("CHUTESIM");
    if (!exe || !exe[0]) exe = "build/chutesim";
    char cmd[4096], po[1200], pe[1200];
    snprintf(po, sizeof po, "%s/stdout.txt", tmp);
    snprintf(pe, sizeof pe, "%s/stderr.txt", tmp);
    snprintf(cmd, sizeof cmd, "%s %s >%s 2>%s", exe, args, po, pe);
    int st = system(cmd);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = scen_slurp(po);
    r.err = scen_slurp(pe);
    return r;
}

static void scen_free(scen_cmd *c)
{
    free(c->out);
    free(c->err);
}

static const char *const scen_row_keys[] = {
    "name", "flight_state", "failure", "mass_kg", "wind", "expect_deploy", "deployed", "trigger",
    "latency_s", "altitude_loss_m", "landing_speed_mps", "impact_energy_J", "pass", "why"};
#define SCEN_N_ROW_KEYS (sizeof scen_row_keys / sizeof scen_row_keys[0])

static double scen_num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *scen_str(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : "";
}
#ifdef cmocka_unit_test
/* main() of a scenarios test that writes in a temporary directory: tmp (a char array) gets
 * /tmp/NAME.XXXXXX, the group runs, the directory is removed (cmocka.h comes first). */
static int scen_run_in_tmp(char *tmp, size_t n, const char *name, const struct CMUnitTest *t,
                           size_t count)
{
    snprintf(tmp, n, "/tmp/%s.XXXXXX", name);
    if (!mkdtemp(tmp)) return 1;
    int r = _cmocka_run_group_tests(name, t, count, NULL, NULL);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd)) r |= 0;
    return r;
}
#define SCEN_RUN_IN_TMP(tmp, name, tests) \
    scen_run_in_tmp(tmp, sizeof tmp, name, tests, sizeof tests / sizeof tests[0])
#endif
#endif
