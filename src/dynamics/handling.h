/* The vehicle on the ground, handled by people (scenario.flight_state = ground): the aircraft
 * at rest on its belly, motor off, the recovery board powered. Events (docs/FAILURES.md
 * "Ground handling and after landing"):
 *   jolt    a shove along the body x axis for scenario.jolt_duration_s: the prescribed
 *           external force (sqrt(J^2 - 1) + mu) m g makes the specific force |f| = J g
 *           (J = scenario.jolt_g) while the aircraft slides on the ground contact (Coulomb
 *           friction mu = scenario.ground_friction);
 *           friction then stops it (|f| = sqrt(1 + mu^2) g).
 *   drop    lifted by hand (a half-cosine lift of CS_LIFT_S until the airframe's lowest
 *           point is scenario.drop_height_m above the ground), held CS_HOLD_S, released:
 *           free fall onto the ground contact.
 *   unplug  the main pack is unplugged: its voltage (the board's A0) is 0 from then on.
 * The attitude is held level (carried level; it lands on its belly): body axes = ground axes,
 * x east. Ground contact: the lowest point of the airframe's contact boxes (deploy.h; the
 * fuselage box bottom, uav.payload_side_m / 2 below the CG) on the plane z = 0, a penalty
 * spring-damper CS_GROUND_K, critically damped (CS_GROUND_ZETA; pushes only), and Coulomb
 * friction. No aerodynamics (at 6 m/s the drag of the 1.8 m drop is ~1 % of the weight). */
#ifndef CS_HANDLING_H
#define CS_HANDLING_H

#include "model.h"

#define CS_LIFT_S 2.0         /* drop: lift time [s] */
#define CS_HOLD_S 1.0         /* drop: held at the top [s] */
#define CS_GROUND_K 5.0e3     /* ground contact stiffness [N/m] (6.9 mm under 3.5 kg; a 5.9 m/s
                                 impact is stopped in ~6 cm at <= 2 omega v = 46 g: a foam belly on grass) */
#define CS_GROUND_ZETA 1.0    /* its damping ratio: critical (no rebound: the drop does not bounce) */

enum { CS_HAND_REST = 0, CS_HAND_LIFT, CS_HAND_HOLD, CS_HAND_FREE };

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
} cs_handling;

/* The aircraft at rest on the contact (mass cs_model_total_mass), with the events of m:
 * scenario.failure jolt / drop / unplug at scenario.failure_time_s, scenario.drop_s and
 * scenario.unplug_s (0 = none). */
void cs_handling_init(cs_handling *h, const cs_model *m);
/* One step from t to t + dt (semi-implicit Euler; dt <= 2 ms keeps the contact's 12 Hz
 * resolved). */
void cs_handling_step(cs_handling *h, double t, double dt);
/* 1 once the main pack is unplugged at time t. */
int cs_handling_unplugged(const cs_handling *h, double t);
#endif
