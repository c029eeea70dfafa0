/* ISA density and pressure against the standard table (ICAO Doc 7488), within 0.05 %. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <cmocka.h>

#include "atmosphere.h"
#include "wind.h"

static void test_isa_table(void **st)
{
    (void)st;
    /* h [m], T [K], p [Pa], rho [kg/m^3] from the ISA table */
    static const double tab[][4] = {{0, 288.15, 101325, 1.2250},
                                    {1000, 281.65, 89874.6, 1.11166},
                                    {2000, 275.15, 79495.2, 1.00649},
                                    {5000, 255.65, 54019.9, 0.736116},
                                    {10000, 223.15, 26436.3, 0.412707}};
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++) {
        cs_atm_state s;
        cs_atm_isa(tab[i][0], &s);
        assert_true(fabs(s.T_K - tab[i][1]) < 1e-9);
        assert_true(fabs(s.p_Pa / tab[i][2] - 1) < 5e-4);
        assert_true(fabs(s.rho_kgpm3 / tab[i][3] - 1) < 5e-4);
    }
}

static void test_model_density(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.env_atmosphere = CS_ATM_CONSTANT;
    m.env_density_kgpm3 = 1.1;
    assert_float_equal(cs_atm_density(&m, 500), 1.1, 0);
    m.env_atmosphere = CS_ATM_ISA;
    m.env_field_elevation_m = 1000;
    assert_true(fabs(cs_atm_density(&m, 0) / 1.11166 - 1) < 5e-4);
    /* geometric altitude: US Standard Atmosphere 1976 at z = 5000 m and 10000 m geometric
     * (H = 4996.07 m, 9984.29 m): rho 0.73643 and 0.41351 kg/m^3, within 2e-5 (the
     * geometric-as-geopotential error is 4e-4 and 2e-3) */
    m.env_field_elevation_m = 0;
    assert_true(fabs(cs_atm_density(&m, 5000) / 0.73643 - 1) < 2e-5);
    assert_true(fabs(cs_atm_density(&m, 10000) / 0.41351 - 1) < 2e-5);
}

static void test_wind_profiles(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    m.wind_speed_mps = 10;
    m.wind_direction_deg = 270; /* from the west: blows towards +x (east) */
    double w[3];
    cs_wind_mean(&m, 20, 0, w);
    assert_true(fabs(w[0] - 10) < 1e-9 && fabs(w[1]) < 1e-9);
    m.wind_profile = CS_WIND_POWER;
    assert_true(fabs(cs_wind_mean_speed(&m, m.wind_ref_height_m) - 10) < 1e-9);
    assert_true(fabs(cs_wind_mean_speed(&m, 2 * m.wind_ref_height_m) - 10 * pow(2, 1 / 7.0)) < 1e-9);
    m.wind_profile = CS_WIND_LOG;
    assert_true(fabs(cs_wind_mean_speed(&m, m.wind_ref_height_m) - 10) < 1e-9);
    assert_true(cs_wind_mean_speed(&m, 1) < cs_wind_mean_speed(&m, 3));
    /* gust: peak amplitude at mid-duration */
    m.wind_profile = CS_WIND_CONSTANT;
    m.wind_gust_mps = 4;
    m.wind_gust_start_s = 1;
    m.wind_gust_duration_s = 2;
    cs_wind_mean(&m, 5, 2.0, w);
    assert_true(fabs(w[0] - 14) < 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_isa_table),
                                       cmocka_unit_test(test_model_density),
                                       cmocka_unit_test(test_wind_profiles)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
