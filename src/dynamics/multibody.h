/* Multibody model extras beyond cs_dyn_ops (d is the model pointer from create()). */
#ifndef CS_MULTIBODY_H
#define CS_MULTIBODY_H
#include "dyn.h"

extern const cs_dyn_ops cs_dyn_multibody;

/* The pack's contact with the airframe since ejection: contact points created and the
 * deepest contact depth [m] (ODE keeps it near zero: the pack cannot pass through). */
void cs_mb_pack_contact_state(const void *d, long *contacts, double *max_depth_m);
/* Position of the pack (the canopy body; the payload before ejection) [m], ground frame. */
void cs_mb_pack_pos(const void *d, double p[3]);

int cs_mb_line_count(const void *d);
int cs_mb_segments(const void *d);
/* Node positions of one line, confluence (node 0) to skirt (node S): 3*(S+1) doubles [m].
 * Returns S+1. */
int cs_mb_line_nodes(const void *d, int line, double *xyz);
/* Tension of a line (its most loaded segment) after the last step [N]; never negative. */
double cs_mb_line_tension(const void *d, int line);
/* Peak over the run and over lines [N]; *which gets the line index. */
double cs_mb_peak_line_tension(const void *d, int *which);
/* Peak per-step (unfiltered) riser tension over the run [N]. The sample's line_tension_N
 * is the riser tension through a 100 Hz first-order low-pass. */
double cs_mb_peak_riser_raw(const void *d);
/* Index of a line that passed its breaking strength in the last step, or -1. */
int cs_mb_new_break(const void *d);
/* Current stretch of the riser and of one whole line [m] (negative: slack). */
double cs_mb_riser_stretch(const void *d);
double cs_mb_line_stretch(const void *d, int line);
/* Vertical force the riser applies to the payload [N]. */
void cs_mb_line_tension_vertical(const void *d, double *sum_vertical_N);
/* Validation: forces the elements applied to the confluence in the last substep [N]: the
 * riser's, and the sum of the lines' first segments (ground frame). */
void cs_mb_confluence_forces(const void *d, double riser[3], double lines[3]);
double cs_mb_confluence_mass(const void *d);
/* Tension of segment seg (0 at the confluence) of a line in the last substep [N]. */
double cs_mb_segment_tension(const void *d, int line, int seg);
/* Sim steps under canopy taken at full and at quiet solver effort (multibody.quiet_*). */
void cs_mb_effort_steps(const void *d, long *full, long *quiet);
/* While the line tensions are steady at full inflation (the solver effort's tension gate:
 * multibody.quiet_rate for quiet_hold_s, its hysteresis; not its swing gate) with the exact
 * solver and a free canopy, the longest step the line system takes stably [s] (its nodes'
 * transverse mode); else 0. The sim takes long steps up to it (sim.c step_ticks). */
double cs_mb_steady_step(const void *d);
/* Validation: fix the canopy body to the world (a pendulum pivot). */
void cs_mb_pin_canopy(void *d);
/* Test hook: on = 1 steps the canopy and the payload with dWorldQuickStep instead of the
 * model's own update of a jointless rigid body (the same step, without ODE's overhead). */
void cs_mb_ode_rigid_step(void *d, int on);
/* Test hook: the canopy body alone (payload, confluence and line nodes disabled, no line
 * elements); pivot 1: on a ball joint at the point H [m] up its axis from its centre. */
void cs_mb_test_canopy_alone(void *d, int pivot, double H);
/* Validation: add dv [m/s] to the payload velocity. */
void cs_mb_kick_payload(void *d, const double dv[3]);
void cs_mb_kick_canopy(void *d, const double dv[3]);
/* Validation: set the damping ratio of every element (settle with damping, then measure). */
void cs_mb_set_damping(void *d, double zeta);
/* Validation: energy by part [J]: payload kinetic, payload potential, payload rotational,
 * nodes+confluence kinetic, nodes+confluence potential, elastic. */
void cs_mb_energy_parts(const void *d, double parts[6]);
#endif
