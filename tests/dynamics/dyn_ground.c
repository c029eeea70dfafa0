/* The vehicle handled on the ground (scenario.flight_state = ground, handling.h) and the
 * board polled after touchdown (scenario.ground_time_s), against analytic solutions:
 * - drop from h = 1.8 m (lowest point): free fall t = sqrt(2 h / g) and contact speed
 *   sqrt(2 g h) within 2 %; the accelerometer truth is 0 in the fall (< 0.01 g); the
 *   critically damped contact's peak specific force is its initial c v / m = 2 omega v
 *   (omega = sqrt(k / m)) within 2 %; no rebound above 5 mm; at rest again 1 g +- 1 %;
 * - jolt: the accelerometer model (ADXL335-class, 50 Hz first-order, no noise or bias)
 *   reads |f| = 2 g +- 5 % from 20 ms (6 filter time constants) into the shove to its end,
 *   above 1.5 g for 100 ms +- 10 ms, 1 g +- 2 % before it; the slide that follows reads
 *   sqrt(1 + mu^2) g +- 3 % and stops after a (t^2) / 2 + v^2 / (2 mu g) (v = a t,
 *   a = sqrt(3) g, t = 0.1 s) within 2 %;
 * - unplug: the board's main-pack truth is the pack's voltage before, 0 V after;
 * - at rest with no event: 1 g exactly on body z, CG at rest on the contact;
 * - after touchdown the board is polled for scenario.ground_time_s with 1 g in the landed
 *   attitude's body axes; with the default 0 it is not polled after touchdown. */
#include "dyn_util.h"
#include "handling.h"
#include "sensors.h"
#include "uav.h"

static void ground_model(cs_model *m, int failure, double t_fail)
{
    char err[512];
    assert_int_equal(cs_model_load(m, "models/slybird.ini", err, sizeof err), 0);
    m->scenario_flight_state = CS_FS_GROUND;
    m->scenario_failure = failure;
    m->scenario_failure_time_s = t_fail;
}

/* the handling failures only on the ground, and the ground only with them (or none) */
static void test_input_errors(void **st)
{
    (void)st;
    cs_model m;
    char err[512];
    ground_model(&m, CS_FAIL_MOTOR, 1.0);
    cs_sim_options o;
    cs_sim_options_default(&o);
    assert_null(cs_sim_create(&m, &o, err, sizeof err));
    assert_non_null(strstr(err, "failure = motor with flight_state = ground (allowed: "
                                "flight_state ground takes the failures none, jolt, drop, unplug"));
    m.scenario_flight_state = CS_FS_LOITER;
    m.scenario_failure = CS_FAIL_DROP;
    assert_null(cs_sim_create(&m, &o, err, sizeof err));
    assert_non_null(strstr(err, "failure = drop with flight_state = loiter"));
    m.scenario_flight_state = CS_FS_GROUND;
    m.scenario_failure = CS_FAIL_NONE;
    cs_sim *s = cs_sim_create(&m, &o, err, sizeof err);
    assert_non_null(s);
    cs_sim_destroy(s);
}

static void test_drop(void **st)
{
    (void)st;
    cs_model m;
    ground_model(&m, CS_FAIL_DROP, 1.0);
    cs_handling h;
    cs_handling_init(&h, &m);
    double dt = m.sim_step_s, top = 0, fmax_free = 0, bounce = 0, t_top = NAN, fpk = 0;
    for (long k = 0; k < 10000; k++) {
        double t = k * dt;
        cs_handling_step(&h, t, dt);
        double lo = h.z - h.bottom_m; /* height of the lowest point */
        if (lo > top) top = lo;
        if (!isnan(h.release_t) && isnan(h.contact_t) && t > h.release_t + 0.01)
            fmax_free = fmax(fmax_free, fabs(h.f[2]));
        if (!isnan(h.contact_t) && t > h.contact_t + 0.05 && lo > bounce) bounce = lo, t_top = t;
        if (!isnan(h.contact_t)) fpk = fmax(fpk, h.f[2]);
    }
    double g = m.env_gravity_mps2, H = m.scenario_drop_height_m;
    double tff = h.contact_t - h.release_t, tff_a = sqrt(2 * H / g), v_a = sqrt(2 * g * H);
    printf("drop %.2f m: released at %.3f s (top %.4f m), free fall %.4f s (analytic %.4f, %.2f %%), "
           "contact %.3f m/s (analytic %.3f, %.2f %%), bounce %.4f m at %.3f s, f in the fall "
           "%.2g m/s^2\n", H, h.release_t, top, tff, tff_a, 100 * rel(tff, tff_a), h.contact_v, v_a,
           100 * rel(h.contact_v, v_a), bounce, t_top, fmax_free);
    assert_true(fabs(h.release_t - (1.0 + CS_LIFT_S + CS_HOLD_S)) < 1e-9);
    assert_true(rel(top, H) < 1e-6);
    assert_true(rel(tff, tff_a) < 0.02);
    assert_true(rel(h.contact_v, v_a) < 0.02);
    assert_true(fmax_free < 0.01 * g);
    double w = sqrt(CS_GROUND_K / cs_model_total_mass(&m)), fpk_a = 2 * w * h.contact_v;
    printf("contact: peak %.1f g (analytic 2 omega v = %.1f g, %.2f %%)\n", fpk / g, fpk_a / g,
           100 * rel(fpk, fpk_a));
    assert_true(rel(fpk, fpk_a) < 0.02);
    assert_true(bounce < 0.005);
    /* at rest again on the contact */
    assert_true(fabs(h.f[2] - g) < 0.01 * g && fabs(h.vz) < 1e-3);
}

/* The board: a trigger that feeds the truth to a noise-free accelerometer model and records
 * what it reads, the main-pack voltage, and the times it was polled. */
typedef struct {
    cs_sensors sens;
    double zero_mv, mv_per_g, g;
    int n;
    double t[70000], f_g[70000], batt_v[70000], fz_truth[70000], fb_norm[70000];
} board_rec;

static int rec_poll(void *ctx, const cs_sim_truth *tr, double t_s, cs_actuators *out)
{
    board_rec *b = ctx;
    cs_sensor_truth st;
    memset(&st, 0, sizeof st);
    st.t_s = t_s;
    memcpy(st.f_body_mps2, tr->spec_force_body, sizeof st.f_body_mps2);
    st.batt_terminal_v = 12;
    cs_sensor_pins pins;
    size_t n = 0;
    cs_sensors_step(&b->sens, &st, &pins, NULL, 0, &n);
    double s2 = 0;
    for (int i = 0; i < 3; i++) {
        double a = (pins.adc_mv[1 + i] - b->zero_mv) / b->mv_per_g;
        s2 += a * a;
    }
    if (b->n < (int)(sizeof b->t / sizeof b->t[0])) {
        b->t[b->n] = t_s;
        b->f_g[b->n] = sqrt(s2);
        b->batt_v[b->n] = tr->battery_v;
        b->fz_truth[b->n] = tr->spec_force_body[2];
        b->fb_norm[b->n] = sqrt(tr->spec_force_body[0] * tr->spec_force_body[0] +
                                tr->spec_force_body[1] * tr->spec_force_body[1] +
                                tr->spec_force_body[2] * tr->spec_force_body[2]);
        b->n++;
    }
    (void)out;
    return 0;
}

static board_rec *board_new(const cs_model *m)
{
    board_rec *b = calloc(1, sizeof *b);
    assert_non_null(b);
    cs_sensor_params p;
    cs_sensor_params_from_model(m, &p);
    p.acc_noise_mg = p.acc_bias_sigma_mg = 0;
    p.acc_bias_mg[0] = p.acc_bias_mg[1] = p.acc_bias_mg[2] = 0;
    assert_true(p.acc_bandwidth_hz == 50);
    char err[256];
    assert_int_equal(cs_sensors_init(&b->sens, &p, err, sizeof err), 0);
    b->zero_mv = cs_sensor_acc_mv(&p, 0);
    b->mv_per_g = cs_sensor_acc_mv(&p, CS_SENSOR_G0) - b->zero_mv;
    b->g = m->env_gravity_mps2;
    return b;
}

static cs_sim *run_with(const cs_model *m, board_rec *b, cs_trigger *tg)
{
    *tg = (cs_trigger){"rec", rec_poll, b};
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.dynamics = "lumped";
    o.trigger = tg;
    o.keep_log = 0;
    cs_sim *s = dyn_make(m, &o);
    assert_int_equal(cs_sim_run(s), 0);
    return s;
}

/* A jolt of J g for T s on friction mu against the closed form: |f| = J g in the shove, the
 * slide's sqrt(1 + mu^2) g after it, and the distance 1/2 a T^2 + v^2 / (2 mu g), a =
 * sqrt(J^2 - 1) g, v = a T (2 % on the distance, 5 % / 3 % on the accelerometer). */
static void jolt_case(double J, double T, double mu)
{
    cs_model m;
    ground_model(&m, CS_FAIL_JOLT, 2.0);
    m.scenario_duration_s = 6;
    m.scenario_jolt_g = J;
    m.scenario_jolt_duration_s = T;
    m.scenario_ground_friction = mu;
    board_rec *b = board_new(&m);
    cs_trigger tg;
    cs_sim *s = run_with(&m, b, &tg);
    double g = m.env_gravity_mps2, a = sqrt(J * J - 1) * g, v = a * T;
    double t_stop = v / (mu * g), slide = sqrt(1 + mu * mu);
    double t0 = 2.0, lo = INFINITY, hi = 0, pre_lo = INFINITY, pre_hi = 0, sl_lo = INFINITY,
           sl_hi = 0, above0 = NAN, above1 = NAN, thr = 0.5 * (J + slide);
    for (int i = 0; i < b->n; i++) {
        double t = b->t[i], f = b->f_g[i];
        if (t > t0 + 0.02 && t < t0 + T) lo = fmin(lo, f), hi = fmax(hi, f);
        if (t > 1.0 && t < t0) pre_lo = fmin(pre_lo, f), pre_hi = fmax(pre_hi, f);
        if (t > t0 + T + 0.03 && t < t0 + T + 0.8 * t_stop)
            sl_lo = fmin(sl_lo, f), sl_hi = fmax(sl_hi, f);
        if (f > thr && isnan(above0)) above0 = t;
        if (f > thr) above1 = t;
    }
    double d_a = 0.5 * a * T * T + v * v / (2 * mu * g);
    double d = cs_sim_state(s)->pos[0];
    printf("jolt %.1f g %.2f s mu %.2f: accelerometer %.4f..%.4f g in the shove, %.4f..%.4f g "
           "before, above %.2f g %.3f s; slide %.4f..%.4f g (analytic %.4f), stopped after "
           "%.4f m (analytic %.4f, %.2f %%)\n", J, T, mu, lo, hi, pre_lo, pre_hi, thr,
           above1 - above0, sl_lo, sl_hi, slide, d, d_a, 100 * rel(d, d_a));
    assert_true(lo > J * 0.95 && hi < J * 1.05);
    assert_true(pre_lo > 0.98 && pre_hi < 1.02);
    assert_true(fabs(above1 - above0 - T) < 0.01);
    assert_true(sl_lo > slide * 0.97 && sl_hi < slide * 1.03);
    assert_true(rel(d, d_a) < 0.02);
    assert_true(fabs(cs_sim_state(s)->vel[0]) < 1e-9); /* friction stopped it */
    assert_true(isnan(cs_sim_get_results(s)->td_t));  /* no touchdown on the ground */
    cs_sim_destroy(s);
    cs_sensors_free(&b->sens);
    free(b);
}

static void test_jolt(void **st)
{
    (void)st;
    jolt_case(2.0, 0.1, 0.5); /* the defaults: the matrix's jolt rows */
    jolt_case(2.8, 0.25, 0.3); /* scenario.jolt_g, jolt_duration_s, ground_friction (a
                                  harder shove reads less: the 3 g accelerometer's x output
                                  clips 50 mV from the rail, at 2.94 g; |f| 3.1 g at 3.5 g) */
}

static void test_unplug_and_rest(void **st)
{
    (void)st;
    cs_model m;
    ground_model(&m, CS_FAIL_UNPLUG, 3.0);
    m.scenario_duration_s = 6;
    board_rec *b = board_new(&m);
    cs_trigger tg;
    cs_sim *s = run_with(&m, b, &tg);
    double before = NAN, after_max = 0, fz_err = 0;
    for (int i = 0; i < b->n; i++) {
        if (b->t[i] < 3.0 - 1e-9) before = b->batt_v[i];
        else after_max = fmax(after_max, b->batt_v[i]);
        fz_err = fmax(fz_err, fabs(b->fz_truth[i] - m.env_gravity_mps2));
    }
    cs_battery bat;
    cs_battery_init(&m, &bat);
    double pack = bat.v_term;
    printf("unplug: %.3f V before (pack %.3f V), %.3f V after; rest: |f_z - g| <= %.2g\n",
           before, pack, after_max, fz_err);
    assert_true(fabs(before - pack) < 1e-9 && pack > 10);
    assert_true(after_max == 0);
    assert_true(fz_err < 1e-9);
    assert_true(b->n >= (int)(6 / m.sim_step_s) - 1);
    /* at rest on the contact: the CG where the contact carries the weight */
    cs_handling h;
    cs_handling_init(&h, &m);
    assert_true(fabs(cs_sim_state(s)->pos[2] - h.z) < 1e-9);
    assert_true(rel(h.bottom_m - h.z, cs_model_total_mass(&m) * m.env_gravity_mps2 / CS_GROUND_K) < 1e-9);
    cs_sim_destroy(s);
    cs_sensors_free(&b->sens);
    free(b);
}

/* A landing (cruise, motor off) with the board polled after touchdown. */
static void landed_run(double ground_time_s, double *td, double *last_poll, double *fb_err)
{
    cs_model m;
    char err[512];
    assert_int_equal(cs_model_load(&m, "models/slybird.ini", err, sizeof err), 0);
    m.scenario_flight_state = CS_FS_CRUISE;
    m.scenario_altitude_m = 3;
    m.scenario_flight_path_deg = -20;
    m.scenario_failure = CS_FAIL_LAND;
    m.scenario_failure_time_s = 0.1;
    m.scenario_ground_time_s = ground_time_s;
    m.scenario_duration_s = 60;
    board_rec *b = board_new(&m);
    cs_trigger tg;
    cs_sim *s = run_with(&m, b, &tg);
    *td = cs_sim_get_results(s)->td_t;
    assert_false(isnan(*td));
    *last_poll = b->t[b->n - 1];
    *fb_err = 0;
    for (int i = 0; i < b->n; i++)
        if (b->t[i] > *td + 1e-9) *fb_err = fmax(*fb_err, fabs(b->fb_norm[i] - m.env_gravity_mps2));
    cs_sim_destroy(s);
    cs_sensors_free(&b->sens);
    free(b);
}

static void test_ground_time(void **st)
{
    (void)st;
    double td, last, err;
    landed_run(0, &td, &last, &err);
    printf("ground_time_s 0: touchdown %.3f s, last poll %.3f s\n", td, last);
    assert_true(last <= td + 1e-9); /* default: not polled after touchdown */
    landed_run(20, &td, &last, &err);
    printf("ground_time_s 20: touchdown %.3f s, last poll %.3f s, ||f| - g| %.2g\n", td, last, err);
    assert_true(last >= td + 20 - 0.002 && last <= td + 20 + 0.002);
    assert_true(err < 1e-9);
}

int main(void)
{
    const struct CMUnitTest t[] = {cmocka_unit_test(test_input_errors), cmocka_unit_test(test_drop), cmocka_unit_test(test_jolt),
                                   cmocka_unit_test(test_unplug_and_rest),
                                   cmocka_unit_test(test_ground_time)};
    return cmocka_run_group_tests(t, NULL, NULL);
}
