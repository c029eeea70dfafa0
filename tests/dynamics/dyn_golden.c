/* Determinism: FNV-1a 64 hash of trajectory.csv for a fixed seed (turbulence and wind on)
 * against tests/dynamics/golden.txt. To update after an intended change:
 *   CHUTESIM_UPDATE_GOLDEN=1 ctest --test-dir build -R dyn_golden
 * (rewrites tests/dynamics/golden.txt; commit it with the change that explains it). */
#include <stdint.h>
#include <unistd.h>

#include "dyn_util.h"


static uint64_t fnv_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    uint64_t h = 1469598103934665603ULL;
    int c;
    while ((c = fgetc(f)) != EOF) {
        h ^= (unsigned char)c;
        h *= 1099511628211ULL;
    }
    fclose(f);
    return h;
}

static uint64_t run_hash(const char *path)
{
    cs_model m;
    cs_model_default(&m);
    m.wind_speed_mps = 4;
    m.wind_turbulence = CS_TURB_MODERATE;
    m.sim_seed = 42;
    m.scenario_altitude_m = 40;
    cs_sim_options o;
    cs_sim_options_default(&o);
    cs_sim *s = dyn_make(&m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    assert_int_equal(cs_sim_write_trajectory(s, path), 0);
    cs_sim_destroy(s);
    return fnv_file(path);
}

static void test_golden(void **st)
{
    (void)st;
    char path[256];
    snprintf(path, sizeof path, "/tmp/dyn_golden_%d.csv", (int)getpid());
    uint64_t h1 = run_hash(path), h2 = run_hash(path);
    remove(path);
    assert_true(h1 == h2); /* same process, same seed: identical bytes */
    const char *gp = "tests/dynamics/golden.txt";
    const char *up = getenv("CHUTESIM_UPDATE_GOLDEN");
    if (up && *up == '1') {
        FILE *f = fopen(gp, "w");
        assert_non_null(f);
        fprintf(f, "%016llx\n", (unsigned long long)h1);
        fclose(f);
        printf("golden updated: %016llx\n", (unsigned long long)h1);
        return;
    }
    FILE *f = fopen(gp, "r");
    if (!f) fprintf(stderr, "%s missing: run with CHUTESIM_UPDATE_GOLDEN=1\n", gp);
    assert_non_null(f);
    unsigned long long g = 0;
    assert_int_equal(fscanf(f, "%llx", &g), 1);
    fclose(f);
    printf("hash %016llx, golden %016llx\n", (unsigned long long)h1, g);
    assert_true(g == h1);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_golden)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
