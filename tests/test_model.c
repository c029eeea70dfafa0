/* Parameter table, INI loader and --set: good files load, bad input gives file:line:key
 * messages and exit code 2. Table-driven. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "model.h"

static char g_path[256];

static void write_file(const char *text)
{
    snprintf(g_path, sizeof g_path, "/tmp/cs_test_model_%ld.ini", (long)getpid());
    FILE *f = fopen(g_path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_slybird_loads(void **st)
{
    (void)st;
    cs_model m;
    char err[1024] = "";
    int r = cs_model_load(&m, "models/slybird.ini", err, sizeof err);
    if (r) fprintf(stderr, "%s\n", err);
    assert_int_equal(r, 0);
    assert_float_equal(m.uav_mass_kg, 4.0, 1e-12);
    assert_float_equal(cs_model_total_mass(&m), 4.5, 1e-12);
    assert_int_equal(m.parachute_line_count, 16);
    assert_float_equal(m.parachute_diameter_m, 2.68, 1e-12);
    assert_string_equal(m.name, "slybird");
}

static void test_defaults_valid(void **st)
{
    (void)st;
    cs_model m;
    char err[512];
    cs_model_default(&m);
    assert_int_equal(cs_model_validate(&m, err, sizeof err), 0);
    size_t n;
    const cs_param_info *p = cs_params(&n);
    assert_true(n > 50);
    for (size_t i = 0; i < n; i++) {
        assert_non_null(p[i].doc);
        assert_true(strlen(p[i].doc) > 5);
        if (p[i].type == CS_PT_REAL || p[i].type == CS_PT_INT)
            assert_true(p[i].def >= p[i].lo && p[i].def <= p[i].hi);
    }
}

static void test_set_ok(void **st)
{
    (void)st;
    cs_model m;
    char err[512];
    cs_model_default(&m);
    assert_int_equal(cs_model_set(&m, "wind.speed_mps=5", err, sizeof err), 0);
    assert_float_equal(m.wind_speed_mps, 5, 0);
    assert_int_equal(cs_model_set(&m, "wind.turbulence=moderate", err, sizeof err), 0);
    assert_int_equal(m.wind_turbulence, CS_TURB_MODERATE);
    assert_int_equal(cs_model_set(&m, "parachute.line_count=8", err, sizeof err), 0);
    assert_int_equal(m.parachute_line_count, 8);
}

/* Bad model files: text, expected line, and a fragment the message must contain. */
static const struct {
    const char *name, *text;
    int line;
    const char *frag;
} k_bad[] = {
    {"unknown key", "[uav]\nmas_kg = 4\n", 2, "did you mean [uav] mass_kg"},
    {"unknown key 2", "[parachute]\n\ncd = 0.8\n", 3, "unknown key"},
    {"unknown section", "[uavs]\nmass_kg = 4\n", 2, "unknown section"},
    {"duplicate key", "[uav]\nmass_kg = 4\nmass_kg = 5\n", 3, "duplicate key (first set on line 2)"},
    {"non-numeric", "[uav]\nmass_kg = four\n", 2, "not a number"},
    {"trailing junk", "[uav]\nmass_kg = 4kg\n", 2, "not a number"},
    {"empty value", "[uav]\nmass_kg =\n", 2, "not a number"},
    {"nan", "[uav]\nmass_kg = nan\n", 2, "not a finite number"},
    {"infinity", "[uav]\nmass_kg = inf\n", 2, "not a finite number"},
    {"out of range low", "[uav]\nmass_kg = -1\n", 2, "out of range (allowed: 0.05 .. 500 kg)"},
    {"out of range high", "[parachute]\ncd0 = 7\n", 2, "out of range"},
    {"not integer", "[parachute]\nline_count = 16.5\n", 2, "not an integer"},
    {"int out of range", "[parachute]\nline_count = 2\n", 2, "out of range"},
    {"unknown enum", "[env]\natmosphere = martian\n", 2, "unknown word (allowed: isa|constant)"},
    {"unknown enum 2", "[scenario]\nfailure = engine\n", 2, "allowed: none|battery|motor"},
    {"malformed line", "[uav]\nmass_kg 4\n", 2, "malformed line"},
    {"malformed section", "[uav\nmass_kg = 4\n", 1, "malformed line"},
    {"bad table entry", "[parachute]\ncd_table = 1,x,3\n", 2, "entry 2 'x' is not a number"},
    {"table out of range", "[parachute]\ncm_table = 0,5,0,0,0,0,0,0,0,0,0\n", 2, "out of range"},
    {"key before section", "mass_kg = 4\n", 1, "unknown section"},
};

static void test_bad_files(void **st)
{
    (void)st;
    for (size_t i = 0; i < sizeof k_bad / sizeof k_bad[0]; i++) {
        write_file(k_bad[i].text);
        cs_model m;
        char err[1024] = "";
        int r = cs_model_load(&m, g_path, err, sizeof err);
        char want[300];
        snprintf(want, sizeof want, "%s:%d:", g_path, k_bad[i].line);
        if (r != 2 || !strstr(err, want) || !strstr(err, k_bad[i].frag))
            fail_msg("case '%s': r=%d err='%s' (want '%s' and '%s')", k_bad[i].name, r, err,
                     want, k_bad[i].frag);
        unlink(g_path);
    }
}

static void test_table_length_mismatch(void **st)
{
    (void)st;
    write_file("[parachute]\ncd_table = 1,0.9\n");
    cs_model m;
    char err[1024] = "";
    assert_int_equal(cs_model_load(&m, g_path, err, sizeof err), 2);
    assert_non_null(strstr(err, "same count"));
    unlink(g_path);
}

static void test_missing_file(void **st)
{
    (void)st;
    cs_model m;
    char err[1024] = "";
    assert_int_equal(cs_model_load(&m, "/nonexistent/x.ini", err, sizeof err), 2);
    assert_non_null(strstr(err, "/nonexistent/x.ini:0: cannot open model file"));
}

static const struct {
    const char *arg, *frag;
} k_bad_set[] = {
    {"wind.speed_mps", "bad syntax"},
    {"speed_mps=3", "bad syntax"},
    {"wind.speed_mps=", "bad syntax"},
    {".speed=3", "bad syntax"},
    {"wind.sped_mps=3", "did you mean [wind] speed_mps"},
    {"wind.speed_mps=fast", "not a number"},
    {"wind.speed_mps=99", "out of range (allowed: 0 .. 60 m/s)"},
    {"wind.turbulence=extreme", "allowed: none|light|moderate|severe"},
};

static void test_bad_set(void **st)
{
    (void)st;
    for (size_t i = 0; i < sizeof k_bad_set / sizeof k_bad_set[0]; i++) {
        cs_model m;
        cs_model_default(&m);
        char err[1024] = "";
        int r = cs_model_set(&m, k_bad_set[i].arg, err, sizeof err);
        char want[200];
        snprintf(want, sizeof want, "--set %s", k_bad_set[i].arg);
        if (r != 2 || !strstr(err, want) || !strstr(err, k_bad_set[i].frag))
            fail_msg("--set '%s': r=%d err='%s'", k_bad_set[i].arg, r, err);
    }
}

static void test_roundtrip_ini(void **st)
{
    (void)st;
    cs_model a, b;
    char err[1024];
    assert_int_equal(cs_model_load(&a, "models/slybird.ini", err, sizeof err), 0);
    snprintf(g_path, sizeof g_path, "/tmp/cs_test_rt_%ld.ini", (long)getpid());
    FILE *f = fopen(g_path, "w");
    cs_model_write_ini(f, &a);
    fclose(f);
    assert_int_equal(cs_model_load(&b, g_path, err, sizeof err), 0);
    size_t n;
    const cs_param_info *p = cs_params(&n);
    for (size_t i = 0; i < n; i++) {
        char va[1024], vb[1024];
        cs_param_format(&a, &p[i], va, sizeof va);
        cs_param_format(&b, &p[i], vb, sizeof vb);
        assert_string_equal(va, vb);
    }
    unlink(g_path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slybird_loads),   cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_set_ok),          cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_table_length_mismatch), cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_bad_set),         cmocka_unit_test(test_roundtrip_ini),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
