/* scen_ground: issue 15's ground handling and after-landing rows (tests/fixtures/
 * ground.scenarios: the rows of models/slybird.scenarios with a 20 s instead of a 10 min
 * ground wait) through `chutesim scenarios --matrix`, with the firmware as SIL and as PIL:
 * - jolt (2 g, 0.1 s) then unplugging the main pack, jolt then a 1.8 m drop, a drop, an
 *   unplug: no relay, no servo (pass, relay false, deployed false, trigger none);
 * - after a landing (hand launch, 20 m, motor cut and glide in) the landing detector has
 *   disarmed the board and the operator's switch at 2000 us 20 s after touchdown fires
 *   nothing (pass);
 * - the same switch 3 s after touchdown, the autopilot still armed (guidance.disarm_delay_s
 *   60) and the board's landing window still running, fires: the row FAILs as a false
 *   deployment by operator (the rows can fail; exit 1);
 * - issue 23, the arming input driven by the simulator's autopilot: a car drive (never armed,
 *   1 Hz GPS, one +60 m fix while parked), the bench without GPS (a 1.25 g move, the switch
 *   20 s later), thrown at power-on and unplugged 4 s after landing: no relay, no servo;
 * - SIL and PIL give the same results row by row. */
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
    snprintf(args, sizeof args,
             "scenarios models/slybird.ini --matrix tests/fixtures/ground.scenarios --firmware %s "
             "--json --force --out %s/%s", fw, g_tmp, fw);
    scen_cmd c = scen_run(g_tmp, args);
    cJSON *d = cJSON_Parse(c.out);
    if (c.status != 1 || !d) print_message("%s: exit %d\n%s\n%s\n", fw, c.status, c.out, c.err);
    assert_int_equal(c.status, 1); /* the armed row fails */
    scen_free(&c);
    assert_non_null(d);
    assert_int_equal((int)scen_num(d, "passed"), 8);
    assert_int_equal((int)scen_num(d, "failed"), 1);
    const cJSON *r;
    cJSON_ArrayForEach(r, cJSON_GetObjectItemCaseSensitive(d, "rows")) {
        const char *name = scen_str(r, "name");
        int relay = cJSON_IsTrue(cJSON_GetObjectItem(r, "relay"));
        int dep = cJSON_IsTrue(cJSON_GetObjectItem(r, "deployed"));
        print_message("%s %-28s %-5s relay %d deployed %d trigger %-8s %s\n", fw, name,
                      scen_str(r, "result"), relay, dep, scen_str(r, "trigger"), scen_str(r, "why"));
        if (!strcmp(name, "landing_op_armed_min")) {
            assert_string_equal(scen_str(r, "result"), "fail");
            assert_true(relay && dep);
            assert_string_equal(scen_str(r, "trigger"), "operator");
            assert_non_null(strstr(scen_str(r, "why"), "false deployment by operator"));
            continue;
        }
        assert_string_equal(scen_str(r, "result"), "pass");
        assert_false(relay);
        assert_false(dep);
        assert_string_equal(scen_str(r, "trigger"), "none");
        if (!strncmp(name, "ground_", 7)) {
            assert_string_equal(scen_str(r, "flight_state"), "ground");
            assert_true(scen_num(r, "sim_time_s") >= 40 - 1e-6);
        } else {
            /* landed (a touchdown), then 40 s on the ground */
            assert_true(isfinite(scen_num(r, "landing_speed_mps")));
        }
    }
    return d;
}

static void test_ground_rows(void **state)
{
    (void)state;
    cJSON *s = matrix("sil"), *p = matrix("pil");
    const cJSON *rs = cJSON_GetObjectItemCaseSensitive(s, "rows");
    const cJSON *rp = cJSON_GetObjectItemCaseSensitive(p, "rows");
    assert_int_equal(cJSON_GetArraySize(rs), cJSON_GetArraySize(rp));
    for (int i = 0; i < cJSON_GetArraySize(rs); i++) {
        const cJSON *a = cJSON_GetArrayItem(rs, i), *b = cJSON_GetArrayItem(rp, i);
        assert_string_equal(scen_str(a, "name"), scen_str(b, "name"));
        assert_string_equal(scen_str(a, "result"), scen_str(b, "result"));
        assert_int_equal(cJSON_IsTrue(cJSON_GetObjectItem(a, "relay")),
                         cJSON_IsTrue(cJSON_GetObjectItem(b, "relay")));
        double so = scen_num(a, "servo_open_time_s"), po = scen_num(b, "servo_open_time_s");
        if (isfinite(so) || isfinite(po)) assert_true(fabs(so - po) <= 0.020 + 1e-9);
    }
    cJSON_Delete(s);
    cJSON_Delete(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_ground_rows)};
    return SCEN_RUN_IN_TMP(g_tmp, "scen_ground", tests);
}
