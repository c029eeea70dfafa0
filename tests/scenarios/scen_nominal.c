/* scen_nominal: no false deployment over 2 hours of simulated nominal flight with the
 * firmware (SIL) in the loop, lumped dynamics, no log rows: loiters in the turn flight state
 * (a 30 deg banked circle), alternating minimum (3.5 kg) and maximum (5.0 kg) take-off mass,
 * moderate Dryden turbulence (MIL-F-8785C, W20 = 30 kt), default sensor noise (accelerometer
 * 4 mg white + 10 mg bias, GPS 1.5 m / 3 m correlated), each flight with its own seed, boot
 * and arming. The battery is made inexhaustible (500 Ah): a pack that runs flat would be a
 * genuine battery trigger, not a false one.
 *
 * The flight model's banked circle has no position hold, so the gusts walk it away (at
 * maximum mass by 100-300 m in two minutes). A geofence trigger is therefore judged against
 * the truth: it is justified when the aircraft really was beyond radius - 10 m (290 m) from
 * the firmware's home point (its position at the home_set event) before the trigger; the flight ends there and only the time before it
 * counts. Any other trigger, or a geofence trigger inside 290 m, is a false deployment and
 * fails the test. Flights (90 s each) are added until 2 h of flight are counted.
 * Also: the same run twice gives the same firmware log (bit-reproducible noise). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fwlink_trigger.h"
#include "model.h"
#include "sim.h"

#define FLIGHT_S 90.0
#define NEED_S 7200.0
#define GEO_JUSTIFIED_M 290.0

static void set(cs_model *m, const char *a)
{
    char err[512];
    if (cs_model_set(m, a, err, sizeof err)) fail_msg("%s", err);
}

static void loiter_model(cs_model *m, double mass_kg, int seed, double duration_s)
{
    char err[512], a[128];
    cs_model_default(m);
    assert_int_equal(cs_model_load(m, "models/slybird.ini", err, sizeof err), 0);
    set(m, "scenario.flight_state=turn");
    set(m, "scenario.failure=none");
    set(m, "scenario.altitude_m=80");
    set(m, "wind.speed_mps=0");
    set(m, "wind.turbulence=moderate");
    set(m, "uav.battery_capacity_Ah=500");
    set(m, "sim.log_hz=1");
    snprintf(a, sizeof a, "uav.mass_kg=%g", mass_kg);
    set(m, a);
    snprintf(a, sizeof a, "sim.seed=%d", seed);
    set(m, a);
    snprintf(a, sizeof a, "scenario.duration_s=%g", duration_s);
    set(m, a);
}

typedef struct {
    double flown_s;     /* nominal flight time before any trigger */
    double max_range_m; /* true horizontal distance from the firmware's home point, max */
    double min_alt_m;
    int justified_geofence;
    int n_ev;
    cs_fw_event ev[16];
} flight;

/* One flight with SIL; stops at the first detection (quiet = 1) and judges it. */
static void run_flight(const cs_model *m, int quiet, flight *f)
{
    char err[512];
    cs_trigger fw;
    memset(f, 0, sizeof *f);
    f->min_alt_m = 1e9;
    assert_int_equal(cs_fw_trigger_create(m, "sil", &fw, err, sizeof err), 0);
    cs_sim_options o;
    cs_sim_options_default(&o);
    o.trigger = &fw;
    o.keep_log = 0;
    cs_sim *s = cs_sim_create(m, &o, err, sizeof err);
    assert_non_null(s);
    cs_fw *fwp = cs_fw_trigger_fw(&fw);
    int st;
    long k = 0;
    const char *why = NULL;
    static double xy[4096][3]; /* truth every 50 ms: t, x, y */
    int nxy = 0;
    while ((st = cs_sim_step(s)) == 0) {
        const cs_dyn_sample *d = cs_sim_state(s);
        if ((++k % 50) == 0 && nxy < 4096) {
            xy[nxy][0] = cs_sim_time(s);
            xy[nxy][1] = d->pos[0];
            xy[nxy][2] = d->pos[1];
            nxy++;
            if (d->pos[2] < f->min_alt_m) f->min_alt_m = d->pos[2];
        }
        if (quiet && (k % 20) == 0 && strcmp(cs_fw_trigger(fwp), "none") != 0) {
            why = cs_fw_trigger(fwp);
            break;
        }
    }
    f->flown_s = cs_sim_time(s);
    f->n_ev = cs_fw_events(fwp, f->ev, 16);
    /* the range the firmware's geofence measures: from its home, the first good fix after
     * arming (home_set event); the true position then stands for it */
    double t_home = NAN, hx = 0, hy = 0;
    for (int i = 0; i < f->n_ev && i < 16; i++)
        if (!strcmp(f->ev[i].cause_name, "home_set") || !strcmp(f->ev[i].cause_name, "home_late"))
            t_home = f->ev[i].time_ms * 1e-3; /* home_late: powered in flight, no ground fix */
    for (int i = 0; i < nxy; i++)
        if (!isnan(t_home) && xy[i][0] >= t_home) {
            hx = xy[i][1], hy = xy[i][2];
            break;
        }
    for (int i = 0; i < nxy; i++)
        if (!isnan(t_home) && xy[i][0] >= t_home) {
            double r = hypot(xy[i][1] - hx, xy[i][2] - hy);
            if (r > f->max_range_m) f->max_range_m = r;
        }
    if (quiet) {
        if (why) {
            if (strcmp(why, "geofence") != 0 || f->max_range_m < GEO_JUSTIFIED_M)
                fail_msg("false %s trigger at t = %.3f s (true range %.0f m, altitude %.1f m)", why,
                         f->flown_s, f->max_range_m, cs_sim_state(s)->pos[2]);
            f->justified_geofence = 1;
        } else {
            assert_int_equal(st, 1);
            assert_true(fabs(f->flown_s - m->scenario_duration_s) < 0.01); /* flew it all */
            int relay = -1;
            double servo = 0;
            cs_fw_read_outputs(fwp, &relay, &servo, NULL);
            assert_int_equal(relay, 0);
            assert_true(servo < 1500);
            size_t ne;
            const cs_sim_event *e = cs_sim_events(s, &ne);
            for (size_t i = 0; i < ne; i++)
                if (e[i].ev == CS_EV_DETECTION || e[i].ev == CS_EV_MOTOR_CUT ||
                    e[i].ev == CS_EV_DOOR_OPEN)
                    fail_msg("false %s at t = %.3f s: %s", cs_event_name(e[i].ev), e[i].t_s,
                             e[i].detail);
        }
        int armed = 0;
        for (int i = 0; i < f->n_ev && i < 16; i++)
            if (!strcmp(f->ev[i].to_name, "armed") && f->ev[i].from != f->ev[i].to) armed = 1;
        assert_true(armed); /* every trigger was live */
        assert_true(f->min_alt_m > 30);
    }
    cs_sim_destroy(s);
    cs_fw_trigger_destroy(&fw);
}

static void test_two_hours(void **state)
{
    (void)state;
    double total = 0, rmax = 0, zmin = 1e9;
    int flights = 0, geo = 0;
    for (int i = 0; total < NEED_S && i < 400; i++) {
        cs_model m;
        flight f;
        double mass = i % 2 ? 5.0 : 3.5;
        loiter_model(&m, mass, 100 + i, FLIGHT_S);
        run_flight(&m, 1, &f);
        if (getenv("SCEN_VERBOSE"))
            print_message("flight %d (%.1f kg, seed %d): %.1f s, max range %.0f m%s\n", i, mass,
                          100 + i, f.flown_s, f.max_range_m,
                          f.justified_geofence ? ", justified geofence" : "");
        /* time before arming is not "armed nominal flight", but the board ran: count all */
        total += f.flown_s;
        flights++;
        geo += f.justified_geofence;
        if (f.max_range_m > rmax) rmax = f.max_range_m;
        if (f.min_alt_m < zmin) zmin = f.min_alt_m;
    }
    print_message("%d flights, %.0f s (%.2f h) of nominal loiter in moderate turbulence with sensor "
                  "noise: no false trigger; %d ended by a justified geofence (true range >= %.0f m); "
                  "max range %.0f m, min altitude %.1f m\n",
                  flights, total, total / 3600, geo, GEO_JUSTIFIED_M, rmax, zmin);
    assert_true(total >= NEED_S);
    assert_true(geo <= flights / 4); /* mostly full flights */
}

static void test_reproducible(void **state)
{
    (void)state;
    cs_model m;
    flight a, b;
    loiter_model(&m, 4.0, 5, 40);
    set(&m, "scenario.failure=battery");
    set(&m, "scenario.failure_time_s=8");
    run_flight(&m, 0, &a);
    run_flight(&m, 0, &b);
    assert_int_equal(a.n_ev, b.n_ev);
    assert_true(a.n_ev >= 7); /* boot, arm, home, trigger, cut, deploy, deployed */
    for (int i = 0; i < a.n_ev && i < 16; i++) {
        assert_int_equal(a.ev[i].time_ms, b.ev[i].time_ms);
        assert_int_equal(a.ev[i].to, b.ev[i].to);
        assert_int_equal(a.ev[i].cause, b.ev[i].cause);
    }
    assert_true(a.max_range_m == b.max_range_m && a.min_alt_m == b.min_alt_m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_hours),
        cmocka_unit_test(test_reproducible),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
