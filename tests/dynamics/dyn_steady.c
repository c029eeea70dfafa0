/* Steady descent equals sqrt(2 m g/(rho C_D S0)) within 0.5 % at several altitudes (ISA),
 * payload drag off. */
#include "dyn_util.h"


static void steady_at(double h)
{
    cs_model m;
    cs_model_default(&m);
    m.sim_payload_drag = 0;
    m.env_atmosphere = CS_ATM_ISA;
    cs_sim_options o;
    dyn_canopy_opts(&o, h + 200, 0, 0, -dyn_vt(&m, h + 200));
    o.t_max_s = 15;
    o.keep_log = 0;
    cs_sim *s = dyn_make(&m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    const cs_dyn_sample *d = cs_sim_state(s);
    double vt = dyn_vt(&m, d->pos[2]);
    double e = rel(-d->vel[2], vt);
    printf("h %6.0f m: descent %.4f m/s, formula %.4f m/s, error %.4f %%\n", d->pos[2], -d->vel[2],
           vt, 100 * e);
    assert_true(e < 0.005);
    cs_sim_destroy(s);
}

static void test_steady(void **st)
{
    (void)st;
    double hs[] = {0, 500, 1500, 3000, 6000};
    for (size_t i = 0; i < sizeof hs / sizeof hs[0]; i++) steady_at(hs[i]);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_steady)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
