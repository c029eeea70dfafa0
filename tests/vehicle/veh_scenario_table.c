/* The scenario matrix file: parse models/slybird.scenarios, resolve masses from the model,
 * reject bad rows with FILE:LINE and the allowed words, and the pass rule. */
#include <sys/stat.h>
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
    int n_deploy = 0, n_outside = 0, n_motor = 0, n_loc = 0, n_gps = 0, n_in = 0;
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
        assert_true(rm.wind_speed_mps == r->wind_mps);
        assert_true(r->wind == CS_SCEN_CALM ? r->wind_mps == 0 : r->wind_mps > 0);
        /* every row inside the recovery envelope keeps to the declared wind limit */
        if (r->expect == CS_SCEN_EXPECT_DEPLOY && r->wind != CS_SCEN_TURB &&
            r->wind_mps <= t.wind_limit_mps)
            n_in++;
    }
    /* issue 15: the ground handling rows (jolt, drop, unplug) and the after-landing row */
    int n_ground = 0, n_land = 0;
    for (size_t i = 0; i < t.n; i++) {
        n_ground += t.rows[i].flight_state == CS_FS_GROUND &&
                    t.rows[i].expect == CS_SCEN_EXPECT_NO_DEPLOY;
        n_land += t.rows[i].failure == CS_FAIL_LAND && !isnan(t.rows[i].operator_after_s);
    }
    assert_true(n_ground >= 4 && n_land >= 1);
    assert_true(n_motor >= 3 && n_loc >= 3 && n_gps >= 1 && n_outside >= 1 && n_deploy >= 10);
    assert_true(n_in >= 15);
    assert_true(t.wind_limit_mps == 2.5 && t.wind_mps == 2.5 && t.turb_limit == 0);
    /* the climb row fails on reaching waypoint 1 */
    int found = 0;
    for (size_t i = 0; i < t.n; i++)
        if (!strcmp(t.rows[i].name, "climb_motor_wind_max")) {
            cs_model rm;
            assert_int_equal(cs_scen_table_row_model(&t, &t.rows[i], &m, &rm, err, sizeof err), 0);
            assert_int_equal(rm.guidance_failure_waypoint, 1);
            assert_int_equal(rm.wind_turbulence, CS_TURB_NONE);
            assert_true(rm.wind_speed_mps == 2.5);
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
    expect_error("[rows]\nx loiter none min gale 100 t=5 no_deploy\n", "column WIND = 'gale' (allowed: calm, wind, turb, wind=V, turb=V)");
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
    expect_error("[matrix]\nwind_limit_mps = -3\n[rows]\nx loiter motor min calm 100 t=5 deploy\n",
                 ":2: [matrix] wind_limit_mps = -3 (allowed");
    /* the impact limit is the model's [safety] impact_energy_max_J, never a second one */
    expect_error("[matrix]\nimpact_limit_J = 33.9\n[rows]\nx loiter motor min calm 100 t=5 deploy\n",
                 ":2: [matrix] impact_limit_J: not a matrix key: the impact limit is the model's "
                 "[safety] impact_energy_max_J");
    expect_error("[matrix]\nturbulence_limit = light\n[rows]\nx loiter motor min calm 100 t=5 deploy\n",
                 "turbulence_limit = light (allowed: none, moderate)");
    /* every failure but a GPS loss calls for a deployment */
    expect_error("[rows]\nx loiter motor min calm 100 t=5 no_deploy\n", "calls for a deployment");
    expect_error("[rows]\nx loiter battery min calm 100 t=5 no_deploy\n", "calls for a deployment");
    expect_error("[rows]\nx loiter none min calm 100 t=5 deploy\n", "EXPECT deploy with failure none");
    expect_error("[rows]\nx loiter motor min wind=fast 100 t=5 deploy\n", "column WIND = 'wind=fast'");
    expect_error("[rows]\nx loiter motor min calm=3 100 t=5 deploy\n", "column WIND = 'calm=3'");
    expect_error("[rows]\nx loiter motor min calm 100 t=5 deploy pilot=1\n", "option pilot=1: unknown");
    expect_error("[rows]\nx mission motor min calm 100 wp=1 deploy operator_after_s=3\n",
                 "needs AT t=SECONDS");
    /* the ground rows: altitude 0, the handling failures only there, never a deployment */
    expect_error("[rows]\nx ground jolt min calm 5 t=5 no_deploy\n",
                 "column ALTITUDE_M = '5' (allowed: 0 for STATE ground");
    expect_error("[rows]\nx loiter drop min calm 100 t=5 no_deploy\n",
                 "STATE loiter with FAILURE drop (allowed: STATE ground takes none, jolt, drop, unplug");
    expect_error("[rows]\nx ground motor min calm 0 t=5 deploy\n", "STATE ground with FAILURE motor");
    expect_error("[rows]\nx ground unplug min calm 0 t=5 deploy\n",
                 "EXPECT deploy for unplug: handling on the ground and a landing call for no deployment");
    expect_error("[rows]\nx loiter land min calm 20 t=5 deploy\n", "EXPECT deploy for land");
    expect_error("x loiter motor min calm 100 t=5 deploy\n", ":1: row outside [rows]");
    expect_error("[rows]\nx loiter motor min calm\n", ":2: 5 columns");
}

/* wind=V / turb=V columns, the [matrix] wind resolved after the whole file, row options */
static void test_wind_and_options(void **st)
{
    (void)st;
    cs_model m;
    veh_slybird(&m);
    const char *p = tmpfile_with("[rows]\na loiter motor min wind 100 t=5 deploy\n"
                                 "b loiter motor min turb=1.5 100 t=5 deploy operator_after_s=2.5\n"
                                 "c loiter motor max calm 100 t=5 deploy\n"
                                 "[matrix]\nwind_mps = 3\nwind_limit_mps = 2.5\nturbulence_limit = none\n");
    cs_scen_table t;
    char err[1024];
    assert_int_equal(cs_scen_table_load(p, &m, &t, err, sizeof err), 0);
    assert_true(t.rows[0].wind_mps == 3 && t.rows[0].wind == CS_SCEN_WIND);
    assert_true(t.rows[1].wind_mps == 1.5 && t.rows[1].wind == CS_SCEN_TURB);
    assert_true(t.rows[1].operator_after_s == 2.5 && isnan(t.rows[0].operator_after_s));
    assert_true(t.rows[2].wind_mps == 0);
    assert_true(t.wind_limit_mps == 2.5 && t.turb_limit == 0);
    assert_int_equal(t.rows[1].n_set, 0);
    cs_scen_table_free(&t);
    remove(p);
}

static void test_pass_rule(void **st)
{
    (void)st;
    cs_scen_table t;
    memset(&t, 0, sizeof t);
    t.descent_max_mps = 6;
    t.wind_limit_mps = 60;
    t.turb_limit = 1;
    cs_scen_row r;
    memset(&r, 0, sizeof r);
    char why[256];
    /* ran_ok, deployed, inflated, landed, impact_J, descent_mps, impact_limit_J, trigger */
    cs_scen_outcome good = {1, 1, 1, 1, 30, 4.0, 33.9, "sink", 0}, missed = {1, 0, 0, 1, 389, 14, 33.9, NULL, 0},
                    hard = {1, 1, 1, 1, 38.8, 4.1, 33.9, "sink", 0}, late = {1, 1, 0, 1, 200, 10, 33.9, "sink", 0},
                    soft = {1, 0, 0, 1, 2, 1, 33.9, NULL, 0};
    r.expect = CS_SCEN_EXPECT_DEPLOY;
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_PASS);
    assert_int_equal(cs_scen_table_judge(&t, &r, &missed, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "missed"));
    assert_int_equal(cs_scen_table_judge(&t, &r, &hard, why, sizeof why), CS_SCEN_FAIL);
    assert_int_equal(cs_scen_table_judge(&t, &r, &late, why, sizeof why), CS_SCEN_FAIL);
    /* a deploy row cannot pass without a deployment, however soft the landing */
    assert_int_equal(cs_scen_table_judge(&t, &r, &soft, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "missed"));
    /* the model's 73 J turns the 38.8 J landing into a pass */
    hard.impact_limit_J = 73;
    assert_int_equal(cs_scen_table_judge(&t, &r, &hard, why, sizeof why), CS_SCEN_PASS);
    /* above the wind limit: outside (deploy rows only) */
    t.wind_limit_mps = 2;
    r.wind = CS_SCEN_WIND;
    r.wind_mps = 2.5;
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_OUTSIDE);
    assert_non_null(strstr(why, "outside the envelope: wind 2.5 m/s above"));
    r.wind_mps = 2;
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_PASS);
    r.expect = CS_SCEN_EXPECT_NO_DEPLOY;
    cs_scen_outcome quiet = {1, 0, 0, 0, NAN, NAN, 33.9, NULL, 0};
    assert_int_equal(cs_scen_table_judge(&t, &r, &quiet, why, sizeof why), CS_SCEN_PASS);
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "false deployment"));
    /* strict on the relay too: a motor cut without the servo is a false release */
    cs_scen_outcome cut = {1, 0, 0, 0, NAN, NAN, 33.9, "operator", 1};
    assert_int_equal(cs_scen_table_judge(&t, &r, &cut, why, sizeof why), CS_SCEN_FAIL);
    assert_non_null(strstr(why, "false release: the relay cut the motor or the servo was commanded open by operator"));
    r.expect = CS_SCEN_EXPECT_OUTSIDE; /* never a pass, even when it happened to land softly */
    assert_int_equal(cs_scen_table_judge(&t, &r, &good, why, sizeof why), CS_SCEN_OUTSIDE);
    assert_string_equal(cs_scen_verdict_name(CS_SCEN_OUTSIDE), "outside");
}


/* issue 24: the matrix reader as strict as the model reader */
static void expect_error_bytes(const char *text, size_t n, const char *needle)
{
    cs_model m;
    veh_slybird(&m);
    static char path[64];
    snprintf(path, sizeof path, "/tmp/veh_scen_b_%d.scenarios", (int)getpid());
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, n, f), n);
    fclose(f);
    cs_scen_table t;
    char err[1024];
    int rc = cs_scen_table_load(path, &m, &t, err, sizeof err);
    if (rc != 2 || !strstr(err, needle))
        fprintf(stderr, "rc %d message: %s\nwanted: %s\n", rc, err, needle);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, needle));
    assert_int_equal(t.n, 0);
    remove(path);
}

static void test_strict_reader(void **st)
{
    (void)st;
    const char *row = "x loiter motor min calm 100 t=5 deploy";
    char buf[4096];
    /* item 1: one override more than set[] holds (CS_SCEN_SET_MAX): refused, never written
     * past the end */
    char want[96];
    size_t b = (size_t)snprintf(buf, sizeof buf, "[rows]\n%s", row);
    for (int i = 0; i <= CS_SCEN_SET_MAX; i++)
        b += (size_t)snprintf(buf + b, sizeof buf - b, " a.b=%d", i);
    snprintf(buf + b, sizeof buf - b, "\n");
    snprintf(want, sizeof want, ":2: more than %d section.key=value overrides in a row",
             CS_SCEN_SET_MAX);
    expect_error(buf, want);
    /* ... as the 32nd row too (the heap block of 32 rows) */
    char *big = malloc(200000);
    size_t k = (size_t)sprintf(big, "[rows]\n");
    for (int i = 0; i < 31; i++) k += (size_t)sprintf(big + k, "r%d loiter motor min calm 100 t=5 deploy\n", i);
    k += (size_t)sprintf(big + k, "r31 loiter motor min calm 100 t=5 deploy");
    for (int i = 0; i <= CS_SCEN_SET_MAX; i++) k += (size_t)sprintf(big + k, " wind.speed_mps=%d", i);
    sprintf(big + k, "\n");
    snprintf(want, sizeof want, ":33: more than %d section.key=value overrides", CS_SCEN_SET_MAX);
    expect_error(big, want);
    /* 8 overrides (of at most CS_SCEN_SET_MAX) and an operator option are fine */
    snprintf(buf, sizeof buf, "[rows]\n%s wind.speed_mps=1 wind.speed_mps=2 wind.speed_mps=3 "
             "wind.speed_mps=1 wind.speed_mps=2 wind.speed_mps=3 wind.speed_mps=1 "
             "wind.speed_mps=2 operator_after_s=3\n", row);
    {
        cs_model m;
        veh_slybird(&m);
        const char *p = tmpfile_with(buf);
        cs_scen_table t;
        char err[1024];
        assert_int_equal(cs_scen_table_load(p, &m, &t, err, sizeof err), 0);
        assert_int_equal(t.rows[0].n_set, 8);
        cs_scen_table_free(&t);
        remove(p);
    }
    /* item 5: a row hidden after a 2045-character comment is part of the comment; a long
     * line is one line (the error names the right line) */
    k = (size_t)sprintf(big, "[rows]\n#");
    memset(big + k, 'c', 2044);
    k += 2044;
    k += (size_t)sprintf(big + k, "y loiter motor min calm 100 t=5 deploy\nx loiter motor min calm\n");
    expect_error(big, ":3: 5 columns");
    k = (size_t)sprintf(big, "[rows]\n%s\n#", row);
    memset(big + k, 'c', 150000);
    k += 150000;
    sprintf(big + k, "\nz loiter motor min calm\n");
    expect_error(big, ":4: 5 columns");
    free(big);
    /* item 15: numbers by the model reader's rules */
    expect_error("[rows]\nx loiter motor min wind=0x2 100 t=5 deploy\n", "column WIND = 'wind=0x2'");
    expect_error("[rows]\nx loiter motor 0x4 calm 100 t=5 deploy\n", "column MASS = '0x4'");
    expect_error("[rows]\nx loiter motor min calm 1e999 t=5 deploy\n", "column ALTITUDE_M");
    expect_error("[rows]\nx loiter motor min calm nan t=5 deploy\n", "column ALTITUDE_M");
    expect_error("[rows]\nx loiter motor min calm 100 t=0x5 deploy\n", "column AT");
    expect_error("[matrix]\nwind_mps = 0x2\n[rows]\nx loiter motor min calm 100 t=5 deploy\n",
                 ":2: [matrix] wind_mps = 0x2");
    /* item 20: duplicates, repeated sections, NUL, BOM */
    expect_error("[matrix]\nwind_mps = 2\nwind_mps = 3\n[rows]\nx loiter motor min calm 100 t=5 deploy\n",
                 ":3: [matrix] wind_mps: duplicate key (first set on line 2)");
    expect_error("[rows]\nx loiter motor min calm 100 t=5 deploy\n[rows]\n",
                 ":3: section [rows] repeated (first on line 1");
    expect_error("[matrix]\n[rows]\nx loiter motor min calm 100 t=5 deploy\n[matrix]\n",
                 ":4: section [matrix] repeated");
    expect_error_bytes("[rows]\nx loiter motor min calm 100 t=5 deploy\0 y\n", 49,
                       ":2: NUL byte at column 39");
    char *nul = calloc(1, 1 << 20);
    expect_error_bytes(nul, 1 << 20, ":1: NUL byte at column 1");
    free(nul);
    expect_error_bytes("[rows]\nx loiter motor min calm 100 t=5 deploy\x01\n", 47,
                       ":2: control character 0x01");
    {
        cs_model m;
        veh_slybird(&m);
        const char *p = tmpfile_with("\xEF\xBB\xBF[rows]\r\nx loiter motor min calm 100 t=5 deploy\r\n");
        cs_scen_table t;
        char err[1024];
        int rc = cs_scen_table_load(p, &m, &t, err, sizeof err);
        if (rc) fprintf(stderr, "%s\n", err);
        assert_int_equal(rc, 0);
        assert_int_equal(t.n, 1);
        cs_scen_table_free(&t);
        remove(p);
    }
    /* item 6 and 20: only regular files (a directory, /dev/zero, a FIFO never block) */
    cs_model m;
    veh_slybird(&m);
    cs_scen_table t;
    char err[1024];
    assert_int_equal(cs_scen_table_load("/dev/zero", &m, &t, err, sizeof err), 2);
    assert_non_null(strstr(err, "/dev/zero: is a character device, not a matrix file"));
    assert_int_equal(cs_scen_table_load("/tmp", &m, &t, err, sizeof err), 2);
    assert_non_null(strstr(err, "/tmp: is a directory"));
    char fifo[64];
    snprintf(fifo, sizeof fifo, "/tmp/veh_scen_fifo_%d", (int)getpid());
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(cs_scen_table_load(fifo, &m, &t, err, sizeof err), 2);
    assert_non_null(strstr(err, "is a FIFO"));
    unlink(fifo);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_slybird_matrix),
                                   cmocka_unit_test(test_masses_from_model),
                                   cmocka_unit_test(test_errors), cmocka_unit_test(test_pass_rule),
                                   cmocka_unit_test(test_wind_and_options),
                                   cmocka_unit_test(test_strict_reader)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
