/* Steady wind: under canopy the horizontal velocity converges to the wind within 1 %. */
#include "dyn_util.h"


static void test_wind(void **st)
{
    (void)st;
    double dirs[] = {270, 45, 180};
    for (size_t k = 0; k < sizeof dirs / sizeof dirs[0]; k++) {
        cs_model m;
        cs_model_default(&m);
        m.wind_speed_mps = 5;
        m.wind_direction_deg = dirs[k];
        cs_sim_options o;
        dyn_canopy_opts(&o, 400, 0, 0, -4);
        o.t_max_s = 40;
        cs_sim *s = dyn_make(&m, &o);
        assert_int_equal(cs_sim_run(s), 0);
        const cs_dyn_sample *d = cs_sim_state(s);
        double dr = dirs[k] * M_PI / 180, wx = -5 * sin(dr), wy = -5 * cos(dr);
        double ex = d->vel[0] - wx, ey = d->vel[1] - wy;
        double e = sqrt(ex * ex + ey * ey) / 5;
        printf("wind from %3.0f deg: v_h = (%.4f, %.4f) m/s, wind (%.4f, %.4f), error %.3f %%\n",
               dirs[k], d->vel[0], d->vel[1], wx, wy, 100 * e);
        assert_true(e < 0.01);
        cs_sim_destroy(s);
    }
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_wind)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
