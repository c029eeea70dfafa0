/* veh_ground: what the recovery board is given on the ground rows of issue 23, through a
 * recording trigger (the truth of every poll), against the model's numbers:
 * - the autopilot's armed output: from t = 0 in flight (and before a delayed hand launch's
 *   throw), off guidance.disarm_delay_s after touchdown (2 s, 5 s), never on a ground row,
 *   always with scenario.ground_armed; the autopilot_arm / autopilot_disarm events at those
 *   times;
 * - guidance.launch_delay_s: held at rest at the launch point, thrown at the delay;
 *   scenario.landing_above_home_m: the throw 15 m below the landing ground;
 * - after touchdown (clock from touchdown): the pack at 0 V from unplug_s, turned over (body
 *   z from +1 g to -1 g, within 1e-9 g), carried away from home at 1.4 m/s for 400 m (to
 *   0.5 %), the RC switch at 2000 us from rc_switch_s, no GPS from gps_off_s;
 * - the car (failure drive): 20 m/s over ground, 0.4 m/s of climb on the 2 % grade
 *   (20 sin(atan 0.02) = 0.39992 m/s), the road's vertical vibration 0.1 g rms (5 %) and its
 *   0.5 g bumps;
 * - the motor idling while the autopilot stays armed: 0.25 g at 68 Hz on the airframe, through
 *   the accelerometer's 50 Hz first-order bandwidth 0.148 g (3 %), none after the disarm;
 * - determinism: two identical runs give the same truth bit for bit. */
#include "veh_util.h"

#include "sensors.h"

#define NREC 400000 /* polls recorded (1 ms each unless every > 1) */

typedef struct {
    int n, every, polls; /* records every every-th poll */
    double t[NREC], pos[NREC][3], vel[NREC][3], fb[NREC][3], batt[NREC];
    int armed[NREC], rc[NREC], gps[NREC], ground[NREC];
} rec;

static rec *g_rec;

static int rec_poll(void *ctx, const cs_sim_truth *tr, double t, cs_actuators *out)
{
    rec *r = ctx;
    (void)out;
    if (r->polls++ % r->every || r->n >= NREC) return 0;
    int i = r->n++;
    r->t[i] = t;
    memcpy(r->pos[i], tr->pos, sizeof r->pos[i]);
    memcpy(r->vel[i], tr->vel, sizeof r->vel[i]);
    memcpy(r->fb[i], tr->spec_force_body, sizeof r->fb[i]);
    r->batt[i] = tr->battery_v;
    r->armed[i] = tr->autopilot_armed;
    r->rc[i] = tr->rc_pulse_us;
    r->gps[i] = tr->gps_valid;
    r->ground[i] = tr->on_ground;
    return 0;
}

/* Runs m with the recording trigger; returns the touchdown time (NaN: none) and the events. */
static double fly(const cs_model *m, rec *r, double *arm_t, double *disarm_t)
{
    char err[512];
    cs_sim_options o;
    cs_trigger trg = {"rec", rec_poll, r};
    cs_sim_options_default(&o);
    o.keep_log = 0;
    o.trigger = &trg;
    r->n = r->polls = 0;
    if (r->every < 1) r->every = 1;
    cs_sim *s = cs_sim_create(m, &o, err, sizeof err);
    if (!s) fail_msg("%s", err);
    cs_sim_run(s);
    double td = cs_sim_get_results(s)->td_t;
    size_t ne;
    const cs_sim_event *ev = cs_sim_events(s, &ne);
    *arm_t = *disarm_t = NAN;
    for (size_t i = 0; i < ne; i++) {
        if (ev[i].ev == CS_EV_AUTOPILOT_ARM) *arm_t = ev[i].t_s;
        if (ev[i].ev == CS_EV_AUTOPILOT_DISARM) *disarm_t = ev[i].t_s;
    }
    assert_string_equal(cs_event_name(CS_EV_AUTOPILOT_ARM), "autopilot_arm");
    assert_string_equal(cs_event_name(CS_EV_AUTOPILOT_DISARM), "autopilot_disarm");
    cs_sim_destroy(s);
    return td;
}

/* Hand launch after 30 s at rest, loiter at 20 m, land at 90 s. */
static void landing_model(cs_model *m)
{
    veh_slybird(m);
    m->uav_mass_kg = 3.5;
    m->scenario_flight_state = CS_FS_LOITER;
    m->scenario_failure = CS_FAIL_LAND;
    m->scenario_failure_time_s = 90;
    m->scenario_altitude_m = 20;
    m->guidance_start = CS_GSTART_HAND_LAUNCH;
    m->guidance_launch_delay_s = 30;
    m->scenario_duration_s = 700;
}

static int first_at(const rec *r, double t)
{
    for (int i = 0; i < r->n; i++)
        if (r->t[i] >= t - 1e-9) return i;
    return r->n - 1;
}

static void test_autopilot_arming(void **st)
{
    (void)st;
    cs_model m;
    double a, d;
    landing_model(&m);
    m.scenario_ground_time_s = 20;
    double td = fly(&m, g_rec, &a, &d);
    assert_true(isfinite(td));
    printf("landing: touchdown %.3f s, autopilot_arm %.3f s, autopilot_disarm %.3f s\n", td, a, d);
    assert_true(a == 0);
    assert_true(fabs(d - (td + 2)) <= m.sim_step_s + 1e-9);
    for (int i = 0; i < g_rec->n; i++)
        assert_int_equal(g_rec->armed[i], g_rec->t[i] < td + 2 - 1e-9);
    /* the launch delay: held at rest until 30 s, then thrown */
    int k = first_at(g_rec, 29.9);
    assert_true(fabs(g_rec->vel[k][0]) + fabs(g_rec->vel[k][1]) + fabs(g_rec->vel[k][2]) == 0);
    assert_true(fabs(g_rec->pos[k][2] - m.scenario_launch_altitude_m) < 1e-12);
    k = first_at(g_rec, 30.1);
    assert_true(hypot(g_rec->vel[k][0], g_rec->vel[k][1]) > 5);
    /* the pilot disarms later */
    m.guidance_disarm_delay_s = 5;
    td = fly(&m, g_rec, &a, &d);
    assert_true(fabs(d - (td + 5)) <= m.sim_step_s + 1e-9);
    /* a ground row: never armed, or armed throughout with ground_armed */
    cs_model g;
    veh_slybird(&g);
    g.scenario_flight_state = CS_FS_GROUND;
    g.scenario_failure = CS_FAIL_NONE;
    g.scenario_duration_s = 5;
    fly(&g, g_rec, &a, &d);
    assert_true(isnan(a) && isnan(d));
    for (int i = 0; i < g_rec->n; i++) assert_int_equal(g_rec->armed[i], 0);
    g.scenario_ground_armed = 1;
    fly(&g, g_rec, &a, &d);
    assert_true(a == 0 && isnan(d));
    for (int i = 0; i < g_rec->n; i++) assert_int_equal(g_rec->armed[i], 1);
}

static void test_hill_after_landing(void **st)
{
    (void)st;
    cs_model m;
    double a, d;
    landing_model(&m);
    m.scenario_landing_above_home_m = 15;
    m.scenario_unplug_s = 20;
    m.scenario_flip_s = 40;
    m.scenario_carry_s = 60;
    m.scenario_rc_switch_s = 420;
    m.scenario_gps_off_s = 430;
    m.scenario_ground_time_s = 440;
    g_rec->every = 5; /* 573 s: a record every 5 ms */
    double td = fly(&m, g_rec, &a, &d);
    g_rec->every = 1;
    assert_true(isfinite(td));
    assert_true(fabs(g_rec->pos[0][2] - (m.scenario_launch_altitude_m - 15)) < 1e-12);
    double g = m.env_gravity_mps2;
    int i0 = first_at(g_rec, td + 0.01), k;
    assert_true(g_rec->ground[i0]);
    double home_d0 = hypot(g_rec->pos[i0][0], g_rec->pos[i0][1]);
    for (int i = 0; i < g_rec->n; i++) {
        double t = g_rec->t[i];
        assert_int_equal(g_rec->batt[i] == 0, t >= td + 20 - 1e-9);
        assert_int_equal(g_rec->rc[i] == 2000, t >= td + 420 - 1e-9);
        assert_int_equal(g_rec->gps[i] == 0, t >= td + 430 - 1e-9);
    }
    /* at rest: 1 g up in body axes; turned over: -1 g on body z */
    k = first_at(g_rec, td + 39);
    double n1 = sqrt(g_rec->fb[k][0] * g_rec->fb[k][0] + g_rec->fb[k][1] * g_rec->fb[k][1] +
                     g_rec->fb[k][2] * g_rec->fb[k][2]);
    assert_true(fabs(n1 - g) < 1e-9 * g);
    double z_before = g_rec->fb[k][2];
    k = first_at(g_rec, td + 42);
    printf("turned over: body z %.4f g before, %.4f g after\n", z_before / g, g_rec->fb[k][2] / g);
    assert_true(fabs(g_rec->fb[k][2] + z_before) < 1e-9 * g);
    /* carried away from home: 1.4 m/s while walking, 400 m */
    k = first_at(g_rec, td + 200);
    assert_true(fabs(hypot(g_rec->vel[k][0], g_rec->vel[k][1]) - 1.4) < 1e-9);
    int ke = first_at(g_rec, td + 400);
    double walked = hypot(g_rec->pos[ke][0] - g_rec->pos[i0][0], g_rec->pos[ke][1] - g_rec->pos[i0][1]);
    double home_d1 = hypot(g_rec->pos[ke][0], g_rec->pos[ke][1]);
    printf("carried %.2f m (%.1f m from home, %.1f m at touchdown)\n", walked, home_d1, home_d0);
    assert_true(fabs(walked - 400) < 2);
    assert_true(fabs(home_d1 - home_d0 - 400) < 2);
    assert_true(hypot(g_rec->vel[ke][0], g_rec->vel[ke][1]) == 0);
}

static void test_car(void **st)
{
    (void)st;
    cs_model m;
    double a, d;
    veh_slybird(&m);
    m.scenario_flight_state = CS_FS_GROUND;
    m.scenario_failure = CS_FAIL_DRIVE;
    m.scenario_failure_time_s = 60;
    m.scenario_duration_s = 200;
    fly(&m, g_rec, &a, &d);
    double g = m.env_gravity_mps2, th = atan(0.02);
    int k = first_at(g_rec, 100);
    double v = hypot(g_rec->vel[k][0], g_rec->vel[k][2]);
    printf("car: %.4f m/s, climb %.5f m/s, %.1f m up at 200 s\n", v, g_rec->vel[k][2],
           g_rec->pos[g_rec->n - 1][2]);
    assert_true(fabs(v - 20) < 1e-9);
    assert_true(fabs(g_rec->vel[k][2] - 20 * sin(th)) < 1e-9);
    for (int i = 0; i < g_rec->n; i++) assert_int_equal(g_rec->armed[i], 0);
    /* parked: at rest, 1 g */
    k = first_at(g_rec, 59);
    assert_true(fabs(g_rec->fb[k][2] - g) < 1e-6 && g_rec->vel[k][0] == 0);
    /* the road: vertical rms 0.1 g without bumps, bumps of 0.5 g */
    m.scenario_road_bump_g = 0;
    fly(&m, g_rec, &a, &d);
    double s2 = 0, peak = 0;
    int n = 0;
    for (int i = first_at(g_rec, 80); i < g_rec->n; i++, n++) {
        double z = (g_rec->fb[i][2] - g * cos(th)) / g;
        s2 += z * z;
    }
    double rms = sqrt(s2 / n);
    m.scenario_road_bump_g = 0.5;
    m.scenario_road_vibration_g = 0;
    fly(&m, g_rec, &a, &d);
    for (int i = first_at(g_rec, 80); i < g_rec->n; i++)
        peak = fmax(peak, (g_rec->fb[i][2] - g * cos(th)) / g);
    printf("car: road vibration %.4f g rms, bumps %.4f g\n", rms, peak);
    assert_true(fabs(rms - 0.1) < 0.005);
    assert_true(fabs(peak - 0.5) < 0.005);
}

static void test_idle_vibration(void **st)
{
    (void)st;
    cs_model m;
    double a, d;
    landing_model(&m);
    m.guidance_disarm_delay_s = 60;
    m.scenario_idle_vibration_g = 0.25;
    m.scenario_idle_vibration_hz = 68;
    m.scenario_ground_time_s = 100;
    double td = fly(&m, g_rec, &a, &d);
    /* through the accelerometer model, noise-free */
    cs_sensor_params p;
    cs_sensor_params_from_model(&m, &p);
    p.acc_noise_mg = p.acc_bias_sigma_mg = 0;
    cs_sensors sn;
    char err[128];
    assert_int_equal(cs_sensors_init(&sn, &p, err, sizeof err), 0);
    double lo = 1e9, hi = -1e9, lo2 = 1e9, hi2 = -1e9, air_hi = -1e9;
    double sens = p.acc_supply_mv / (2 * p.acc_range_g);
    for (int i = 0; i < g_rec->n; i++) {
        cs_sensor_truth tr;
        cs_sensor_pins pins;
        memset(&tr, 0, sizeof tr);
        tr.t_s = g_rec->t[i];
        memcpy(tr.f_body_mps2, g_rec->fb[i], sizeof tr.f_body_mps2);
        tr.batt_terminal_v = 12;
        cs_sensors_step(&sn, &tr, &pins, NULL, 0, NULL);
        double t = g_rec->t[i], zm = pins.adc_mv[3] / sens, za = g_rec->fb[i][2] / CS_SENSOR_G0;
        if (t > td + 10 && t < td + 50) {
            lo = fmin(lo, zm), hi = fmax(hi, zm);
            air_hi = fmax(air_hi, fabs(za - g_rec->fb[first_at(g_rec, td + 5)][2] / CS_SENSOR_G0));
        }
        if (t > td + 61) lo2 = fmin(lo2, zm), hi2 = fmax(hi2, zm);
    }
    double amp = 0.5 * (hi - lo), want = 0.25 / sqrt(1 + (68.0 / 50) * (68.0 / 50));
    printf("idle: airframe %.4f g, accelerometer %.4f g (first order: %.4f g), after the disarm "
           "%.2g g\n", air_hi, amp, want, 0.5 * (hi2 - lo2));
    assert_true(fabs(air_hi - 0.25) < 0.01);
    assert_true(fabs(amp - want) < 0.03 * want);
    assert_true(0.5 * (hi2 - lo2) < 1e-6);
}

static void test_determinism(void **st)
{
    (void)st;
    cs_model m;
    double a, d;
    landing_model(&m);
    m.scenario_flip_s = 5;
    m.scenario_carry_s = 10;
    m.scenario_carry_distance_m = 20;
    m.scenario_ground_time_s = 30;
    m.scenario_duration_s = 200;
    fly(&m, g_rec, &a, &d);
    rec *r2 = malloc(sizeof *r2);
    assert_non_null(r2);
    fly(&m, r2, &a, &d);
    assert_int_equal(r2->n, g_rec->n);
    assert_memory_equal(r2->fb, g_rec->fb, sizeof(double) * 3 * (size_t)g_rec->n);
    assert_memory_equal(r2->pos, g_rec->pos, sizeof(double) * 3 * (size_t)g_rec->n);
    free(r2);
}

int main(void)
{
    g_rec = malloc(sizeof *g_rec);
    if (!g_rec) return 1;
    const struct CMUnitTest t[] = {
        cmocka_unit_test(test_autopilot_arming), cmocka_unit_test(test_hill_after_landing),
        cmocka_unit_test(test_car), cmocka_unit_test(test_idle_vibration),
        cmocka_unit_test(test_determinism)};
    int rc = cmocka_run_group_tests(t, NULL, NULL);
    free(g_rec);
    return rc;
}
