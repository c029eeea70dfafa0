/* The sim's bounded row copy (cs_sim_rows) and its row sink (on_row): every logged row goes
 * to the sink, the copy never holds more than CS_SIM_ROWS_CAP + 1 rows, keeps the first and
 * the last, stays in time order with a uniform stride, and a 60 s run at the default 100 Hz
 * is kept whole (its plots stay the same). No NaN row reaches the sink. */
#include <math.h>

#include "dyn_util.h"

typedef struct {
    size_t n;
    double first, last;
    int bad_order, nonfinite;
} sink;

static int on_row(void *ctx, const cs_sim *s, const cs_sim_row *r, const double *nodes,
                  size_t stride)
{
    (void)s, (void)nodes, (void)stride;
    sink *k = ctx;
    if (k->n == 0) k->first = r->t_s;
    if (k->n > 0 && !(r->t_s > k->last)) k->bad_order = 1;
    if (!isfinite(r->t_s) || !isfinite(r->d.pos[2]) || !isfinite(r->d.F_payload[0])) k->nonfinite = 1;
    k->last = r->t_s;
    k->n++;
    return 0;
}

static void run(double duration, double log_hz, sink *k, size_t *kept, const cs_sim_row **rows,
                cs_sim **out)
{
    cs_model m;
    cs_model_default(&m);
    m.scenario_failure = 0; /* cruise: the run lasts its whole duration */
    m.scenario_deploy_time_s = 36000;
    m.scenario_failure_time_s = 36000;
    m.uav_battery_capacity_Ah = 500;
    m.sim_step_s = 0.01;
    m.scenario_duration_s = duration;
    m.sim_log_hz = log_hz;
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.on_row = on_row;
    o.row_ctx = k;
    cs_sim *s = dyn_make(&m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    *rows = cs_sim_rows(s, kept);
    *out = s;
}

static void test_small_run_kept_whole(void **st)
{
    (void)st;
    sink k = {0};
    size_t n;
    const cs_sim_row *r;
    cs_sim *s;
    run(60, 100, &k, &n, &r, &s);
    assert_int_equal(k.n, 6001);
    assert_int_equal(n, 6001); /* not decimated */
    assert_int_equal(cs_sim_rows_logged(s), 6001);
    for (size_t i = 1; i < n; i++) assert_true(fabs(r[i].t_s - r[i - 1].t_s - 0.01) < 1e-9);
    cs_sim_destroy(s);
}

static void test_long_run_bounded(void **st)
{
    (void)st;
    sink k = {0};
    size_t n;
    const cs_sim_row *r;
    cs_sim *s;
    run(2000, 100, &k, &n, &r, &s); /* 200,001 rows logged */
    assert_int_equal(k.n, 200001);
    assert_false(k.bad_order);
    assert_false(k.nonfinite);
    assert_true(n <= CS_SIM_ROWS_CAP + 1);
    assert_true(n > CS_SIM_ROWS_CAP / 2);
    assert_true(fabs(r[0].t_s) < 1e-12);
    assert_true(fabs(r[n - 1].t_s - 2000) < 1e-9); /* the last row is always kept */
    /* uniform stride (a power of two times 0.01 s) up to the kept last row */
    double d = r[1].t_s - r[0].t_s;
    double p = log2(d / 0.01);
    assert_true(fabs(p - round(p)) < 1e-9);
    for (size_t i = 1; i + 1 < n; i++) assert_true(fabs(r[i].t_s - r[i - 1].t_s - d) < 1e-6);
    assert_true(r[n - 1].t_s > r[n - 2].t_s);
    cs_sim_destroy(s);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_small_run_kept_whole),
                                   cmocka_unit_test(test_long_run_bounded)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
