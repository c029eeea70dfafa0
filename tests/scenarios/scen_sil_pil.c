/* scen_sil_pil: the Slybird's whole scenario matrix (models/slybird.scenarios) with the
 * firmware as SIL (the core linked in) and as PIL (recovery.elf under simavr): every row
 * inside the envelope passes with both (exit 0), the rows outside it are reported as outside
 * (pass null, never true: the 12 m row, the deploy rows in turbulence or above the 2 m/s wind
 * limit), and both reach the same decisions: same deployment, same firmware trigger, servo open command and door-open
 * times within one firmware loop period (20 ms). Also checks the contract's document shape
 * (firmware, rows with every ROW key, passed, failed) and at least 25 rows. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "scen_util.h"

static char g_tmp[256];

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
    assert_true(n >= 25);
    assert_int_equal(failed, 0);
    int outside = (int)scen_num(d, "outside");
    assert_int_equal((int)scen_num(d, "passed") + failed + outside, n);
    assert_true(outside >= 5);
    const cJSON *r;
    cJSON_ArrayForEach(r, rows) {
        for (size_t k = 0; k < SCEN_N_ROW_KEYS; k++)
            if (!cJSON_GetObjectItemCaseSensitive(r, scen_row_keys[k]))
                fail_msg("%s: row %s lacks key %s", fw, scen_str(r, "name"), scen_row_keys[k]);
        const cJSON *pass = cJSON_GetObjectItemCaseSensitive(r, "pass");
        const char *name = scen_str(r, "name");
        print_message("%s %-28s %-7s %s\n", fw, name, scen_str(r, "result"), scen_str(r, "why"));
        if (cJSON_IsFalse(pass)) fail_msg("%s: row %s failed: %s", fw, name, scen_str(r, "why"));
        if (cJSON_IsNull(pass)) assert_non_null(strstr(scen_str(r, "why"), "outside the envelope"));
        /* a row that calls for a deployment passes only with one */
        if (cJSON_IsTrue(pass) && cJSON_IsTrue(cJSON_GetObjectItem(r, "expect_deploy")))
            assert_true(cJSON_IsTrue(cJSON_GetObjectItem(r, "deployed")));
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
        assert_int_equal(cJSON_IsTrue(cJSON_GetObjectItem(a, "relay")),
                         cJSON_IsTrue(cJSON_GetObjectItem(b, "relay")));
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
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_sil_pil_agree)};
    return SCEN_RUN_IN_TMP(g_tmp, "scen_sil_pil", tests);
}
