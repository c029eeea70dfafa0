/* scen_cli: the scenarios command line: --only with PIL for three rows (operator, geofence,
 * free fall) through --json (the contract's ROW keys, one row, passed 1), the table on
 * stdout without --json, the per-row outputs (summary.json with deploy_trigger from the
 * firmware, firmware_events.csv), and the input errors (exit 2): an unknown --only name
 * (the message lists the names), --firmware none, an existing output without --force. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "scen_util.h"

static char g_tmp[256];

static void only_pil(const char *name, const char *trigger)
{
    char args[1024];
    snprintf(args, sizeof args, "scenarios --firmware pil --json --force --only %s --out %s/%s", name,
             g_tmp, name);
    scen_cmd c = scen_run(g_tmp, args);
    if (c.status != 0) print_message("exit %d\n%s\n%s\n", c.status, c.out, c.err);
    assert_int_equal(c.status, 0);
    cJSON *d = cJSON_Parse(c.out);
    assert_non_null(d);
    assert_string_equal(scen_str(d, "firmware"), "pil");
    const cJSON *rows = cJSON_GetObjectItemCaseSensitive(d, "rows");
    assert_int_equal(cJSON_GetArraySize(rows), 1);
    const cJSON *r = cJSON_GetArrayItem(rows, 0);
    for (size_t k = 0; k < SCEN_N_ROW_KEYS; k++)
        assert_non_null(cJSON_GetObjectItemCaseSensitive(r, scen_row_keys[k]));
    assert_string_equal(scen_str(r, "name"), name);
    assert_string_equal(scen_str(r, "trigger"), trigger);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(r, "deployed")));
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(r, "pass")));
    double lat = scen_num(r, "latency_s");
    assert_true(lat > 0.5 && lat < 60);
    assert_true(isfinite(scen_num(r, "landing_speed_mps")));
    assert_int_equal((int)scen_num(d, "passed"), 1);
    assert_int_equal((int)scen_num(d, "failed"), 0);
    cJSON_Delete(d);
    scen_free(&c);
    /* per-row outputs */
    char path[1400];
    snprintf(path, sizeof path, "%s/%s/scenarios.json", g_tmp, name);
    assert_int_equal(access(path, R_OK), 0);
    snprintf(path, sizeof path, "%s/%s/%s/summary.json", g_tmp, name, name);
    char *sj = scen_slurp(path);
    cJSON *s = cJSON_Parse(sj);
    assert_non_null(s);
    assert_string_equal(scen_str(s, "deploy_trigger"), trigger);
    assert_string_equal(scen_str(s, "firmware"), "pil");
    cJSON_Delete(s);
    free(sj);
    snprintf(path, sizeof path, "%s/%s/%s/firmware_events.csv", g_tmp, name, name);
    char *ev = scen_slurp(path);
    assert_true(strncmp(ev, "t_s,from,to,cause\n", 18) == 0);
    assert_non_null(strstr(ev, ",armed,"));
    assert_non_null(strstr(ev, ",deploy,"));
    free(ev);
}

static void test_only_pil_three(void **state)
{
    (void)state;
    only_pil("cruise_operator_calm_min", "operator");
    only_pil("cruise_flyaway_calm_min", "geofence");
    only_pil("cruise_drop_clean_max", "freefall");
}

static void test_table(void **state)
{
    (void)state;
    char args[1024];
    snprintf(args, sizeof args, "scenarios --only cruise_battery_calm_min --force --out %s/table", g_tmp);
    scen_cmd c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 0);
    assert_non_null(strstr(c.out, "cruise_battery_calm_min"));
    assert_non_null(strstr(c.out, "PASS"));
    assert_non_null(strstr(c.out, "battery"));
    scen_free(&c);
    /* the same directory again without --force: chutesim replaces its own earlier run */
    snprintf(args, sizeof args, "scenarios --only cruise_battery_calm_min --out %s/table", g_tmp);
    c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 0);
    scen_free(&c);
    /* a directory it did not write needs --force: input error */
    char foreign[1024];
    snprintf(foreign, sizeof foreign, "%s/foreign", g_tmp);
    assert_int_equal(mkdir(foreign, 0777), 0);
    snprintf(args, sizeof args, "scenarios --only cruise_battery_calm_min --out %s", foreign);
    c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 2);
    assert_non_null(strstr(c.err, "exists (use --force"));
    scen_free(&c);
}

static void test_bad_input(void **state)
{
    (void)state;
    char args[1024];
    snprintf(args, sizeof args, "scenarios --json --only no_such_row --out %s/bad", g_tmp);
    scen_cmd c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 2);
    assert_string_equal(c.out, "");
    assert_non_null(strstr(c.err, "no_such_row"));
    assert_non_null(strstr(c.err, "cruise_battery_calm_min")); /* lists the names */
    assert_non_null(strstr(c.err, "freefall_3s_calm_max"));
    scen_free(&c);
    snprintf(args, sizeof args, "scenarios --firmware none --out %s/bad2", g_tmp);
    c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 2);
    scen_free(&c);
    snprintf(args, sizeof args, "scenarios --set scenario.nokey=1 --out %s/bad3", g_tmp);
    c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 2);
    scen_free(&c);
}

/* A failed row makes scenarios exit 1, with its reason in the row and under the table. */
static void test_failed_rows(void **state)
{
    (void)state;
    char args[1024];
    /* the tumbling motor failure: the firmware misses the fall (until the fall detector) */
    snprintf(args, sizeof args, "scenarios --only cruise_loc_elevator_calm_min --json --force --out %s/miss", g_tmp);
    scen_cmd c = scen_run(g_tmp, args);
    cJSON *d = cJSON_Parse(c.out);
    assert_non_null(d);
    const cJSON *r = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(d, "rows"), 0);
    if (cJSON_IsFalse(cJSON_GetObjectItem(r, "pass"))) {
        assert_int_equal(c.status, 1);
        assert_non_null(strstr(scen_str(r, "why"), "firmware missed the fall"));
        assert_string_equal(scen_str(r, "verdict"), "unsafe");
    } else { /* the fall detector caught it */
        assert_int_equal(c.status, 0);
        assert_true(cJSON_IsTrue(cJSON_GetObjectItem(r, "deployed")));
    }
    cJSON_Delete(d);
    scen_free(&c);
    /* a safe row made unsafe by a low [safety] limit: the run's criterion, exit 1 */
    snprintf(args, sizeof args,
             "scenarios --only cruise_battery_calm_min --set safety.impact_energy_max_J=5 --force --out %s/low",
             g_tmp);
    c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 1);
    assert_non_null(strstr(c.out, "FAIL"));
    assert_non_null(strstr(c.out, "above the [safety] limit 5 J"));
    assert_non_null(strstr(c.out, "columns: trigger ="));  /* the legend */
    assert_non_null(strstr(c.out, "0 passed, 1 failed"));
    scen_free(&c);
    /* the 8 m row is outside the envelope: not judged, not a failure */
    snprintf(args, sizeof args, "scenarios --only cruise_operator_low_min --json --force --out %s/env", g_tmp);
    c = scen_run(g_tmp, args);
    assert_int_equal(c.status, 0);
    d = cJSON_Parse(c.out);
    r = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(d, "rows"), 0);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(r, "pass")));
    assert_int_equal((int)scen_num(d, "not_judged"), 1);
    cJSON_Delete(d);
    scen_free(&c);
}

int main(void)
{
    snprintf(g_tmp, sizeof g_tmp, "/tmp/scen_cli.XXXXXX");
    if (!mkdtemp(g_tmp)) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_only_pil_three),
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_failed_rows),
    };
    int r = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    if (system(cmd)) r |= 0;
    return r;
}
