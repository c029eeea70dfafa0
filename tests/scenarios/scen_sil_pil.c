/* scen_sil_pil: the whole scenario matrix with the firmware as SIL (the core linked in) and
 * as PIL (recovery.elf under simavr): the same rows pass with both (exit 1 when any fails),
 * every failed row is one of the known failures below with its reason, and both reach the same
 * decisions: same deployment, same firmware trigger, servo open command and door-open
 * times within one firmware loop period (20 ms). Also checks the contract's document shape
 * (firmware, rows with every ROW key, passed, failed) and at least 20 rows. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "scen_util.h"

static char g_tmp[256];

/* The rows known to fail today and why (the verdict of chutesim run with the default
 * [safety] impact_energy_max_J = 73 J). A failure outside this list fails the test; a
 * listed row that passes is reported (the list is out of date). */
static const struct {
    const char *name, *why;
} k_known[] = {
    /* 3.5 kg deep stall sinks below the sink trigger's 10 m/s: a real finding */
    {"cruise_loc_elevator_calm_min", "firmware missed the fall"},
    {"cruise_battery_wind_max", "impact energy"},          /* 5 m/s drift at 5 kg: ~120 J */
    {"climb_battery_turb_max", "impact energy"},
    {"turn_battery_wind_min", "impact energy"},
    {"cruise_tumble_operator_wind_max", "impact energy"},
    {"climb_tumble_operator_turb_min", "impact energy"},
    {"cruise_flyaway_wind_max", "impact energy"},
    {"climb_flyaway_turb_max", "impact energy"},
    {"turn_operator_turb_max", "impact energy"},
    {"approach_operator_wind_min", "impact energy"},
};

static const char *known_why(const char *name)
{
    for (size_t i = 0; i < sizeof k_known / sizeof k_known[0]; i++)
        if (!strcmp(k_known[i].name, name)) return k_known[i].why;
    return NULL;
}

static cJSON *matrix(const char *fw)
{
    char args[1024];
    snprintf(args, sizeof args, "scenarios --firmware %s --json --force --out %s/%s", fw, g_tmp, fw);
    scen_cmd c = scen_run(g_tmp, args);
    cJSON *d = cJSON_Parse(c.out);
    int failed = d ? (int)scen_num(d, "failed") : -1;
    if (c.status != (failed > 0 ? 1 : 0))
        print_message("%s: exit %d\n%s\n%s\n", fw, c.status, c.out, c.err);
    assert_int_equal(c.status, failed > 0 ? 1 : 0); /* exit 1 exactly when a row failed */
    scen_free(&c);
    assert_non_null(d);
    assert_string_equal(scen_str(d, "firmware"), fw);
    const cJSON *rows = cJSON_GetObjectItemCaseSensitive(d, "rows");
    assert_true(cJSON_IsArray(rows));
    int n = cJSON_GetArraySize(rows);
    assert_true(n >= 20);
    assert_int_equal((int)scen_num(d, "passed") + failed + (int)scen_num(d, "not_judged"), n);
    const cJSON *r;
    cJSON_ArrayForEach(r, rows) {
        for (size_t k = 0; k < SCEN_N_ROW_KEYS; k++)
            if (!cJSON_GetObjectItemCaseSensitive(r, scen_row_keys[k]))
                fail_msg("%s: row %s lacks key %s", fw, scen_str(r, "name"), scen_row_keys[k]);
        const cJSON *pass = cJSON_GetObjectItemCaseSensitive(r, "pass");
        const char *name = scen_str(r, "name"), *kw = known_why(name);
        if (cJSON_IsFalse(pass)) {
            if (!kw) fail_msg("%s: row %s failed: %s", fw, name, scen_str(r, "why"));
            if (!strstr(scen_str(r, "why"), kw))
                fail_msg("%s: row %s failed for another reason: %s", fw, name, scen_str(r, "why"));
        } else if (cJSON_IsTrue(pass) && kw) {
            print_message("%s: known failure %s now passes: update k_known\n", fw, name);
        } else if (cJSON_IsNull(pass)) {
            assert_string_equal(name, "cruise_operator_low_min"); /* outside the envelope */
        }
    }
    return d;
}

static int close_or_both_null(double a, double b, double tol)
{
    if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
    return fabs(a - b) <= tol + 1e-9;
}

static void test_sil_pil_agree(void **state)
{
    (void)state;
    cJSON *s = matrix("sil"), *p = matrix("pil");
    const cJSON *rs = cJSON_GetObjectItemCaseSensitive(s, "rows");
    const cJSON *rp = cJSON_GetObjectItemCaseSensitive(p, "rows");
    assert_int_equal(cJSON_GetArraySize(rs), cJSON_GetArraySize(rp));
    for (int i = 0; i < cJSON_GetArraySize(rs); i++) {
        const cJSON *a = cJSON_GetArrayItem(rs, i), *b = cJSON_GetArrayItem(rp, i);
        const char *name = scen_str(a, "name");
        assert_string_equal(name, scen_str(b, "name"));
        assert_int_equal(cJSON_IsTrue(cJSON_GetObjectItem(a, "deployed")),
                         cJSON_IsTrue(cJSON_GetObjectItem(b, "deployed")));
        if (strcmp(scen_str(a, "trigger"), scen_str(b, "trigger")) != 0)
            fail_msg("%s: trigger sil %s, pil %s", name, scen_str(a, "trigger"), scen_str(b, "trigger"));
        double so = scen_num(a, "servo_open_time_s"), po = scen_num(b, "servo_open_time_s");
        double sd = scen_num(a, "deploy_time_s"), pd = scen_num(b, "deploy_time_s");
        print_message("%-32s %-9s servo open sil %8.3f pil %8.3f  door sil %8.3f pil %8.3f\n", name,
                      scen_str(a, "trigger"), so, po, sd, pd);
        /* the decision (servo open command, firmware log) within one loop period; the door
         * (pin level: a servo pulse width is known at its falling edge, up to 2 ms later) */
        if (!close_or_both_null(so, po, 0.020) || !close_or_both_null(sd, pd, 0.022))
            fail_msg("%s: SIL and PIL deployment times differ by more than 20 ms", name);
    }
    cJSON_Delete(s);
    cJSON_Delete(p);
}

int main(void)
{
    snprintf(g_tmp, sizeof g_tmp, "/tmp/scen_sil_pil.XXXXXX");
    if (!mkdtemp(g_tmp)) return 1;
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_sil_pil_agree)};
    int r = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    if (system(cmd)) r |= 0;
    return r;
}
