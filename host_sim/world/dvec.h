/*
 * dvec.h - small 3D helpers in double for the world side (true states,
 * sensors, metrics). Row-major 3x3 matrices.
 */
#ifndef HS_DVEC_H
#define HS_DVEC_H

#include <math.h>
#include "adse/agent.h"

static inline void v3_sub(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}
static inline double v3_dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double v3_norm(const double *a) { return sqrt(v3_dot(a, a)); }
/* o = R^T a (R row-major) */
static inline void mat_tmul(const double *R, const double *a, double *o)
{
    int i;
    for (i = 0; i < 3; ++i) o[i] = R[0 + i] * a[0] + R[3 + i] * a[1] + R[6 + i] * a[2];
}
/* o = R a */
static inline void mat_mul(const double *R, const double *a, double *o)
{
    int i;
    for (i = 0; i < 3; ++i) o[i] = R[3 * i] * a[0] + R[3 * i + 1] * a[1] + R[3 * i + 2] * a[2];
}
/* o = Rz(psi)^T a */
static inline void rotz_t(double psi, const double *a, double *o)
{
    const double c = cos(psi), s = sin(psi);
    o[0] = c * a[0] + s * a[1];
    o[1] = -s * a[0] + c * a[1];
    o[2] = a[2];
}
static inline adse_vec3_t to_v3(const double *a)
{
    return adse_v3((adse_real_t)a[0], (adse_real_t)a[1], (adse_real_t)a[2]);
}

#endif /* HS_DVEC_H */
