/* Design checks for any vehicle: the warnings a designer wants beside the Phase I figures
 * (lines short for the canopy, a wing that cannot fly the scenario, an impact above the
 * model's [safety] limit, a deployment too low to inflate, inputs that disagree), and the
 * paper-specific remarks only for the paper's case (design.paper_case = 1). */
#ifndef CS_DESIGN_CHECK_H
#define CS_DESIGN_CHECK_H
#include "design.h"
#include "model.h"

/* Required lift coefficient 2 m g / (rho V^2 S) for level flight at speed_mps and
 * altitude_m (rho of the model's atmosphere), with m the take-off mass; INFINITY at V = 0. */
double cs_design_required_cl(const cs_model *m, double speed_mps, double altitude_m);

/* Called at the end of cs_design_compute: drops the remarks about the paper (its figures,
 * text, appendix) unless the model is the paper's case, then appends the vehicle checks. */
void cs_design_check(const cs_model *m, cs_design *d);
#endif
