/* The scenario matrix file: parse models/slybird.scenarios, resolve masses from the model,
 * reject bad rows with FILE:LINE and the allowed words, and the pass rule. */
#include <unistd.h>

#include "veh_util.h"

#include "scenario_table.h"

static const char *tmpfile_with(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/veh_scen_%d.scenarios", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_slybird_matrix(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    cs_scen_table t;
    char err[1024];
    int rc = cs_scen_table_load("models/slybird.scenarios", &m, &t, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    assert_true(t.n >= 18);
    int n_deploy = 0, n_outside = 0, n_motor = 0, n_loc = 0, n_gps = 0;
    for (size_t i = 0; i < t.n; i++) {
        const cs_scen_row *r = &t.rows[i];
        assert_true(r->mass_kg == 3.5 || r->mass_kg == 5.0);
        n_deploy += r->expect == CS_SCEN_EXPECT_DEPLOY;
        n_outside += r->expect == CS_SCEN_EXPECT_OUTSIDE;
        n_motor += r->failure == CS_FAIL_MOTOR;
        n_loc += r->failure == CS_FAIL_LOSS_OF_CONTROL;
        n_gps += r->failure == CS_FAIL_GPS_LOSS;
        cs_model rm;
        assert_int_equal(cs_scen_table_row_model(&t, r, &m, &rm, err, sizeof err), 0);
        assert_int_equal(rm.scenario_failure, r->failure);
        assert_true(rm.uav_mass_kg == r->mass_kg);
        assert_true(rm.wind_speed_mps == (r->wind == CS_SCEN_CALM ? 0 : t.wind_mps));
    }
    assert_true(n_motor >= 3 && n_loc >= 3 && n_gps >= 1 && n_outside >= 1 && n_deploy >= 10);
    /* the climb row fails on reaching waypoint 1 */
    int found = 0;
    for (size_t i = 0; i < t.n; i++)
        if (!strcmp(t.rows[i].name, "climb_motor_turb_max")) {
            cs_model rm;
            assert_int_equal(cs_scen_table_row_model(&t, &t.rows[i], &m, &rm, err, sizeof err), 0);
            assert_int_equal(rm.guidance_failure_waypoint, 1);
            assert_int_equal(rm.wind_turbulence, CS_TURB_MODERATE);
            found = 1;
        }
    assert_true(found);
    cs_scen_table_free(&t);
}

/* a 10.5 kg vehicle: min/max come from its own model */
static void test_masses_from_model(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.uav_mass_kg = 10;
    m.uav_mass_min_kg = 8;
    m.uav_mass_max_kg = 10.5;
    const char *p = tmpfile_with("[rows]\na loiter motor min calm 100 t=5 deploy\n"
                                 "b loiter motor max calm 100 t=5 deploy\n");
    cs_scen_table t;
    char err[1024];
    assert_int_equal(cs_scen_table_load(p, &m, &t, err, sizeof err), 0);
    assert_true(t.rows[0].mass_kg == 8 && t.rows[1].mass_kg == 10.5);
    cs_scen_table_free(&t);
    m.uav_mass_min_kg = m.uav_mass_max_kg = 0; /* undeclared: min/max is an error */
    assert_int_equal(cs_scen_table_load(p, &m, &t, err, sizeof err), 2);
    assert_non_null(strstr(err, ":2: row a: column MASS"));
    remove(p);
}

static void expect_error(const char *text, const char *needle)
{
    cs_model m;
    veh_slybird(&m);
    const char *p = tmpfile_with(text);
    cs_scen_table t;
    char err[1024];
    assert_int_equal(cs_scen_table_load(p, &m, &t, err, sizeof err), 2);
    if (!strstr(err, needle)) fprintf(stderr, "message: %s\nwanted: %s\n", err, needle);
    assert_non_null(strstr(err, needle));
    assert_non_null(strstr(err, p)); /* names the file */
    assert_int_equal(t.n, 0);
    remove(p);
}

static void test_errors(void **st)
{
    (void)st;
    expect_error("[rows]\n# c\nx loiter crash min calm 100 t=5 deploy\n",
                 ":3: row x: column FAILURE = 'crash': unknown (allowed: none|battery|motor");
    expect_error("[rows]\nx hover none min calm 100 t=5 no_deploy\n", ":2: row x: column STATE");
    expect_error("[rows]\nx loiter none 99 calm 100 t=5 no_deploy\n", "column MASS = 99 kg outside");
    expect_error("[rows]\nx loiter none min gale 100 t=5 no_deploy\n", "column WIND = 'gale' (allowed: calm|wind|turb)");
    expect_error("[rows]\nx loiter none min calm 0.1 t=5 no_deploy\n", "column ALTITUDE_M");
    expect_error("[rows]\nx loiter motor min calm 100 wp=2 deploy\n", "a waypoint needs STATE mission");
    expect_error("[rows]\nx loiter motor min calm 100 t=-1 deploy\n", "column AT = 't=-1'");
    expect_error("[rows]\nx loiter motor min calm 100 t=5 maybe\n", "column EXPECT = 'maybe'");
    expect_error("[rows]\nx loiter loss_of_control min calm 100 t=5 no_deploy\n",
                 "calls for a deployment");
    expect_error("[rows]\nx loiter motor min calm 100 t=5 deploy uav.wingspan_m=99\n",
                 ":2: row x: override uav.wingspan_m=99");
    expect_error("[rows]\nx loiter motor min calm 100 t=5 deploy\nx loiter motor max calm 100 t=5 deploy\n",
                 ":3: row x: name already used on line 2");
    expect_error("[matrix]\nimpact_limit_J = -3\n[rows]\nx loiter motor min calm 100 t=5 deploy\n",
                 ":2: [matrix] impact_limit_J = -3 (allowed");
    expect_error("x loiter motor min calm 100 t=5 deploy\n", ":1: row outside [rows]");
    expect_error("[rows]\nx loiter motor min calm\n", ":2: 5 columns");
}

static void test_pass_rule(void **st)
{
    (void)st;
    cs_scen_table t;
    memset(&t, 0, sizeof t);
    t.impact_limit_J = 33.9;
    t.descent_max_mps = 6;
    cs_scen_row r;
    memset(&r, 0, sizeof r);
    char why[256];
    cs_scen_outcome good = {1, 1, 1, 30, 4.0}, missed = {0, 0, 1, 389, 14}, hard = {1, 1, 1, 38.8, 4.1},
                    late = {1, 0, 1, 200, 10};
    r.expect = CS_SCEN_EXPECT_DEPLOY;
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_PASS);
    assert_int_equal(cs_scen_table_judge(&t, &r, &missed, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "missed"));
    assert_int_equal(cs_scen_table_judge(&t, &r, &hard, why, sizeof why), CS_SCEN_FAIL);
    assert_int_equal(cs_scen_table_judge(&t, &r, &late, why, sizeof why), CS_SCEN_FAIL);
    r.expect = CS_SCEN_EXPECT_NO_DEPLOY;
    cs_scen_outcome quiet = {0, 0, 0, NAN, NAN};
    assert_int_equal(cs_scen_table_judge(&t, &r, &quiet, why, sizeof why), CS_SCEN_PASS);
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "false deployment"));
    r.expect = CS_SCEN_EXPECT_OUTSIDE; /* never a pass, even when it happened to land softly */
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_OUTSIDE);
    assert_string_equal(cs_scen_verdict_name(CS_SCEN_OUTSIDE), "outside");
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_slybird_matrix),
                                   cmocka_unit_test(test_masses_from_model),
                                   cmocka_unit_test(test_errors), cmocka_unit_test(test_pass_rule)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
