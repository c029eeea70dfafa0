/* Guidance for the aircraft (PHYSICS 4b): L1 lateral guidance after Park, Deyst & How,
 * "A new nonlinear guidance logic for trajectory tracking", AIAA GNC 2004, in the form
 * ArduPilot's AP_L1_Control uses it (straight legs and a loiter circle with PD capture), and a
 * TECS-like energy controller (Lambregts): thrust from the total-energy rate demand, flight
 * path from the energy balance, speed priority when thrust saturates (a powerless glide holds
 * airspeed and gives up height). Ground frame x east, y north, z up; lateral accelerations are
 * positive to the RIGHT of the ground track (clockwise turn seen from above). No ODE here. */
#ifndef CS_GUIDANCE_H
#define CS_GUIDANCE_H
#include "model.h"

#define CS_WP_MAX (CS_TABLE_MAX / 3)

typedef struct {
    int n_wp;                 /* mission waypoints (from mission.waypoints) */
    double wp[CS_WP_MAX][3];  /* x, y, altitude AGL */
    int next;                 /* index of the waypoint being flown to */
    int reached;              /* waypoints reached so far (counts every capture, loops) */
    double leg_from[2];       /* start of the current leg */
    int climbing_out;         /* hand launch: climbing to the target altitude */
    double h_cmd, v_cmd;      /* height and airspeed demands */
    double lat_acc;           /* last lateral acceleration demand [m/s^2], right positive */
    int mode_circle;          /* loiter: 1 once the circle law has captured */
    double wind_est[2];       /* horizontal wind estimate (GPS minus air velocity, 20 s filter) */
    int wind_init;
} cs_guidance;

/* L1 distance for ground speed vg: period * damping * vg / pi. */
double cs_l1_distance(double period_s, double damping, double vg);

/* Lateral acceleration demand (right positive) to track the straight line a -> b. */
double cs_l1_track(const double pos[2], const double vg[2], const double a[2], const double b[2],
                   double period_s, double damping);

/* Lateral acceleration demand to circle c at radius R, clockwise (dir = +1) or
 * counter-clockwise (dir = -1); *circle is set to 1 once the circle law is active. */
double cs_l1_loiter(const double pos[2], const double vg[2], const double c[2], double R, int dir,
                    double period_s, double damping, int *circle);

/* TECS-like energy controller. In: height h and demand h_cmd [m], vertical wind wz [m/s]
 * (what the autopilot estimates as GPS climb rate minus air-path climb rate), airspeed V and demand
 * V_cmd [m/s], drag D [N] at the current lift, thrust available
 * T_avail [N], mass [kg]. Out: thrust [N] in [0, T_avail] and the flight-path angle demand
 * [rad] the pitch loop follows. With thrust saturated the flight path holds the speed. */
void cs_tecs(const cs_model *m, double h, double h_cmd, double wz, double V, double V_cmd,
             double D, double T_avail, double mass, double *thrust, double *gamma_cmd);

/* Start of a loiter or mission flight from position pos. */
void cs_guidance_init(const cs_model *m, cs_guidance *g, const double pos[3]);

/* Wind estimate update (the autopilot's GPS velocity minus its air velocity, filtered over
 * 20 s) and the airspeed demand: scenario.speed_mps, raised to the estimated wind plus
 * guidance.wind_margin_mps (at most guidance.speed_max_mps) so the aircraft can hold its
 * circle upwind. */
void cs_guidance_wind(const cs_model *m, cs_guidance *g, const double wind[3], double dt);

/* One guidance update: lateral acceleration demand (right positive, m/s^2) from the position
 * and ground velocity; height and speed demands in g->h_cmd, g->v_cmd. Advances the mission
 * waypoint; returns 1 in the update in which a waypoint is reached, else 0. */
int cs_guidance_update(const cs_model *m, cs_guidance *g, const double pos[3],
                       const double vel[3], double *lat_acc);
#endif
