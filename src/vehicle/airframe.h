/* A small 6-DOF aircraft aero model for the departure after a loss of control (Slybird
 * class; coefficients in [airframe] with defaults of a typical small fixed-wing after Beard &
 * McLain, "Small Unmanned Aircraft", 2012, ch. 4, scaled). Lift and drag over the full
 * angle-of-attack range (linear lift with C_D = cd0 + k C_L^2 below the stall, a flat plate
 * C_N = cn_flat sin(alpha) above it, blended by Beard's sigmoid), side force, rolling,
 * pitching and yawing moments with rate damping, elevator and ailerons. The vehicle integrates
 * the rotation (quaternion, Euler's equations); the translation stays with the dynamics body
 * (the force goes out through the sim's uav_force). Frames: ground x east, y north, z up;
 * body x nose, y left wing, z up (the project's), the coefficients in the usual aerodynamic
 * body axes (x fwd, y right, z down). No ODE here. */
#ifndef CS_AIRFRAME_H
#define CS_AIRFRAME_H
#include "model.h"

typedef struct {
    double q[4];      /* attitude body->ground (w,x,y,z), project frames */
    double w[3];      /* body angular velocity [rad/s], project body axes */
    double de, da;    /* elevator (+ trailing edge down) and aileron (+ right wing down) [rad] */
    double alpha, beta, V; /* last angle of attack, sideslip [rad], airspeed [m/s] */
    double M_body[3]; /* last aerodynamic moment [N m], project body axes */
} cs_airframe;

/* Aerodynamic coefficients at alpha, beta [rad], nondimensional rates (p b/2V, q c/2V,
 * r b/2V; aerodynamic axes) and surfaces [rad]: out C_L, C_D, C_Y, C_l, C_m, C_n. */
void cs_airframe_coeffs(const cs_model *m, double alpha, double beta, const double rates_hat[3],
                        double de, double da, double C[6]);

/* Force (ground frame, N; aero + thrust along the nose, no gravity) on the airframe flying
 * with ground velocity vel in wind, at density rho; also the moment (stored in a->M_body).
 * Does not move the state. */
void cs_airframe_force(const cs_model *m, cs_airframe *a, const double vel[3],
                       const double wind[3], double rho, double thrust, double F[3]);

/* Integrate the rotation by dt with the moment of the last cs_airframe_force. */
void cs_airframe_rotate(const cs_model *m, cs_airframe *a, double dt);

/* Pitch, bank [rad] of the attitude (bank positive right wing down). */
void cs_airframe_euler(const double q[4], double *pitch, double *bank);
#endif
