/* The vehicle on the ground, handled by people (scenario.flight_state = ground, and after a
 * landing with scenario.ground_time_s): the aircraft at rest on its belly, motor off, the
 * recovery board powered. Events (docs/FAILURES.md "Ground handling and after landing"):
 *   jolt    a shove along the body x axis for scenario.jolt_duration_s: the prescribed
 *           external force (sqrt(J^2 - 1) + mu) m g makes the specific force |f| = J g
 *           (J = scenario.jolt_g) while the aircraft slides on the ground contact (Coulomb
 *           friction mu = scenario.ground_friction);
 *           friction then stops it (|f| = sqrt(1 + mu^2) g).
 *   drop    lifted by hand (a half-cosine lift of CS_LIFT_S until the airframe's lowest
 *           point is scenario.drop_height_m above the ground), held CS_HOLD_S, released:
 *           free fall onto the ground contact.
 *   unplug  the main pack is unplugged: its voltage (the board's A0) is 0 from then on.
 *   flip    turned over by hand about the body x axis at a constant rate (180 deg in
 *           CS_FLIP_S), in place: on its back the accelerometer's z reads -1 g.
 *   carry   carried away from home (horizontally, at the height it rests at) at
 *           scenario.carry_speed_mps (half-cosine start and stop of CS_CARRY_RAMP_S) for
 *           scenario.carry_distance_m, with the walker's step bounce (CS_WALK_G at CS_WALK_HZ,
 *           vertical) on the accelerometer; then put down.
 *   drive   (ground rows) in a car: from rest it drives east at scenario.drive_accel_mps2 up to
 *           scenario.drive_speed_mps on a road of scenario.drive_grade (the attitude pitched
 *           with it), the seat's vertical vibration (scenario.road_vibration_g rms: three tones)
 *           and a bump (scenario.road_bump_g, a CS_BUMP_S half-sine) every 2.6-7.9 s.
 *   idle    (after a landing) the motor idles while the autopilot stays armed: a vertical
 *           scenario.idle_vibration_g sine at scenario.idle_vibration_hz.
 * Ground rows: level (body axes = ground axes, x east) until flipped or driven; after a
 * landing the attitude of the touchdown, the contact holding the CG where it touched down
 * (z = 0: the flight model's touchdown). Ground contact: the lowest point of the airframe's
 * contact boxes (deploy.h; the fuselage box bottom, uav.payload_side_m / 2 below the CG) on
 * the plane z = 0, a penalty spring-damper CS_GROUND_K, critically damped (CS_GROUND_ZETA;
 * pushes only), and Coulomb friction. No aerodynamics (at 6 m/s the drag of the 1.8 m drop
 * is ~1 % of the weight). Deterministic: no random numbers. */
#ifndef CS_HANDLING_H
#define CS_HANDLING_H

#include "model.h"

#define CS_LIFT_S 2.0         /* drop: lift time [s] */
#define CS_HOLD_S 1.0         /* drop: held at the top [s] */
#define CS_GROUND_K 5.0e3     /* ground contact stiffness [N/m] (6.9 mm under 3.5 kg; a 5.9 m/s
                                 impact is stopped in ~6 cm at <= 2 omega v = 46 g: a foam belly on grass) */
#define CS_GROUND_ZETA 1.0    /* its damping ratio: critical (no rebound: the drop does not bounce) */
#define CS_FLIP_S 0.7         /* flip: time to turn it over, at a constant rate (257 deg/s) [s] */
#define CS_CARRY_RAMP_S 1.0   /* carry: start and stop [s] */
#define CS_WALK_G 0.2         /* carry: the step bounce's vertical amplitude [g] */
#define CS_WALK_HZ 2.0        /* carry: step frequency [Hz] */
#define CS_BUMP_S 0.12        /* drive: a bump's half-sine [s] */

enum { CS_HAND_REST = 0, CS_HAND_LIFT, CS_HAND_HOLD, CS_HAND_FREE, CS_HAND_CARRY, CS_HAND_DRIVE };

typedef struct {
    double m_kg, g;
    double bottom_m;        /* CG height above the airframe's lowest point */
    double k, c;            /* contact stiffness [N/m] and damping [N s/m] */
    double jolt_t, drop_t, unplug_t; /* event times (NaN: none) */
    double drop_h;          /* lowest point above ground when released [m] */
    double jolt_g, jolt_s;  /* the jolt's specific force [g] and duration [s] */
    double mu;              /* Coulomb friction coefficient */
    double x, vx, z, vz;    /* CG east position and speed, CG height and vertical speed */
    double f[3];            /* specific force (ground = body axes) [m/s^2] */
    double N;               /* ground contact normal force [N] */
    int mode;               /* CS_HAND_* of the drop */
    double z_lift0;         /* CG height where the lift started */
    double release_t;       /* drop: release time (NaN before) */
    double contact_t, contact_v; /* drop: first ground contact after the release, its speed */
    double y, vy;           /* CG north position and speed (carry) */
    double q0[4], q[4];     /* attitude body -> ground (w, x, y, z): at rest, and now */
    double fb[3];           /* specific force in body axes (what the accelerometer reads) [m/s^2] */
    double flip_t, carry_t, drive_t; /* event times (NaN: none) */
    double carry_dir[2], carry_len, carry_v; /* carry: unit direction, distance, speed */
    double drive_v, drive_a, drive_th, road_g, bump_g; /* drive: speed, accel, grade angle */
    double vib_g, vib_hz, vib_t0, vib_t1; /* idle vibration on [vib_t0, vib_t1) */
} cs_handling;

/* The aircraft at rest on the contact (mass cs_model_total_mass), level, with the events of
 * m from power-on: scenario.failure jolt / drop / unplug / drive at scenario.failure_time_s,
 * scenario.drop_s, unplug_s, flip_s, carry_s (0 = none; carried away from the origin). */
void cs_handling_init(cs_handling *h, const cs_model *m);
/* After a landing at time t0: at rest at pos (CG on z = 0) in attitude quat (body -> ground),
 * with m's scenario.unplug_s, flip_s, carry_s counted from t0 (carried away from home), the
 * motor idling (scenario.idle_vibration_g) until idle_end_s. */
void cs_handling_landed(cs_handling *h, const cs_model *m, double t0, const double pos[3],
                        const double quat[4], const double home[3], double idle_end_s);
/* One step from t to t + dt (semi-implicit Euler; dt <= 2 ms keeps the contact's 12 Hz
 * resolved). */
void cs_handling_step(cs_handling *h, double t, double dt);
/* 1 once the main pack is unplugged at time t. */
int cs_handling_unplugged(const cs_handling *h, double t);
#endif
