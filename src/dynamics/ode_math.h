/* ODE rotation-matrix helpers for the dynamics models (ODE matrices are 3x4 row-major). */
#ifndef CS_ODE_MATH_H
#define CS_ODE_MATH_H
#include <ode/ode.h>

#include "vec3.h"

/* o = R v (body -> ground) */
static inline void rot(const dReal *R, const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = R[4 * i] * v[0] + R[4 * i + 1] * v[1] + R[4 * i + 2] * v[2];
}

/* o = R^T v (ground -> body) */
static inline void rotT(const dReal *R, const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = R[i] * v[0] + R[4 + i] * v[1] + R[8 + i] * v[2];
}
#endif
