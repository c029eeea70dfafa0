/* Canopy coefficient tables (GSL interpolation through the breakpoints, symmetry, clamping)
 * and the force/moment directions of eq. 7.27-7.28; the C_T/C_N option lets the canopy glide. */
#include "aero.h"
#include "dyn_util.h"


static void test_tables(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    char err[256];
    cs_aero *a = cs_aero_create(&m, err, sizeof err);
    assert_non_null(a);
    for (int i = 0; i < m.parachute_alpha_deg.n; i++) {
        double al = m.parachute_alpha_deg.v[i];
        assert_true(fabs(cs_aero_cd(a, al) - m.parachute_cd0 * m.parachute_cd_table.v[i]) < 1e-12);
        assert_true(fabs(cs_aero_cm(a, al) - m.parachute_cm_table.v[i]) < 1e-12);
        assert_true(fabs(cs_aero_cm(a, -al) + m.parachute_cm_table.v[i]) < 1e-12); /* odd */
        assert_true(fabs(cs_aero_cd(a, -al) - cs_aero_cd(a, al)) < 1e-12);         /* even */
    }
    assert_true(fabs(cs_aero_cd(a, 120) - cs_aero_cd(a, 90)) < 1e-12); /* clamped */
    cs_aero_free(a);
    m.parachute_cd_table.n = 3; /* length mismatch is an input error */
    assert_null(cs_aero_create(&m, err, sizeof err));
    assert_non_null(strstr(err, "cd_table"));
}

static void test_force_moment(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    char err[256];
    cs_aero *a = cs_aero_create(&m, err, sizeof err);
    double ax[3] = {0, 0, 1}, ex[3] = {1, 0, 0}, ey[3] = {0, -1, 0}, F[3], M[3], asp;
    /* descending straight down: drag straight up, no moment */
    double va[3] = {0, 0, -4};
    cs_aero_canopy(&m, a, va, ax, ex, ey, 1.225, 1, 1.34, cs_model_s0(&m), F, M, &asp);
    double q = 0.5 * 1.225 * 16;
    assert_true(fabs(F[2] - q * cs_model_cds0(&m)) < 1e-9);
    assert_true(fabs(F[0]) + fabs(F[1]) + fabs(M[0]) + fabs(M[1]) < 1e-12 && asp < 1e-9);
    /* flow 10 deg off the axis in x: C_m(10) > 0 turns the axis away from the flow */
    double t = 10 * M_PI / 180;
    double vb[3] = {4 * sin(t), 0, -4 * cos(t)};
    cs_aero_canopy(&m, a, vb, ax, ex, ey, 1.225, 1, 1.34, cs_model_s0(&m), F, M, &asp);
    assert_true(fabs(asp - 10) < 1e-9);
    /* flow relative to the body comes from +x,-z... the apex turning away: rotation of the
     * axis (0,0,1) towards +x is a positive moment about y */
    assert_true(M[1] > 0);
    cs_aero_free(a);
}

static void test_glide(void **st)
{
    (void)st;
    cs_model m;
    cs_model_default(&m);
    cs_sim_options o;
    dyn_canopy_opts(&o, 300, 0, 0, -4);
    o.quat[0] = cos(0.1), o.quat[2] = sin(0.1); /* tilted 11.5 deg: leave the unstable trim */
    o.t_max_s = 40;
    o.keep_log = 0;
    double vh[2];
    for (int k = 0; k < 2; k++) {
        m.parachute_aero_model = k;
        cs_sim *s = dyn_make(&m, &o);
        assert_int_equal(cs_sim_run(s), 0);
        const cs_dyn_sample *d = cs_sim_state(s);
        vh[k] = hypot(d->vel[0], d->vel[1]);
        printf("aero_model %d: horizontal %.3f m/s, vertical %.3f m/s\n", k, vh[k], d->vel[2]);
        cs_sim_destroy(s);
    }
    assert_true(vh[0] < 0.05); /* drag along the velocity: no glide in still air */
    assert_true(vh[1] > 0.3);  /* axial force at a trim angle: the canopy glides */
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_tables), cmocka_unit_test(test_force_moment),
                                   cmocka_unit_test(test_glide)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
