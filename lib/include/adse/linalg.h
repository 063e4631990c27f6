/*
 * adse/linalg.h - the small linear algebra of the paper.
 *
 * 3-vectors and 3x3 matrices by value (static inline, no aliasing concerns),
 * Rz(psi), the skew matrix S of e3, projectors P = I - b b^T, normalisation
 * with status, angle wrapping. Frames are the caller's: these functions are
 * frame-agnostic. Cost: a few flops each; reentrant; no state.
 *
 * Symmetric eigen-decomposition of an n x n matrix (cyclic Jacobi) works on
 * caller-provided workspace (adse_linalg.c).
 */
#ifndef ADSE_LINALG_H
#define ADSE_LINALG_H

#include <math.h>
#include "adse/config.h"

typedef struct {
    adse_real_t x, y, z;
} adse_vec3_t;
/* Row-major: m[r][c]. */
typedef struct {
    adse_real_t m[3][3];
} adse_mat3_t;

static inline adse_vec3_t adse_v3(adse_real_t x, adse_real_t y, adse_real_t z)
{
    adse_vec3_t v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline adse_vec3_t adse_v3_zero(void) { return adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(0.0)); }
static inline adse_vec3_t adse_v3_add(adse_vec3_t a, adse_vec3_t b) { return adse_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline adse_vec3_t adse_v3_sub(adse_vec3_t a, adse_vec3_t b) { return adse_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline adse_vec3_t adse_v3_scale(adse_vec3_t a, adse_real_t s) { return adse_v3(a.x * s, a.y * s, a.z * s); }
/* a + s b */
static inline adse_vec3_t adse_v3_axpy(adse_vec3_t a, adse_real_t s, adse_vec3_t b)
{
    return adse_v3(a.x + s * b.x, a.y + s * b.y, a.z + s * b.z);
}
static inline adse_vec3_t adse_v3_neg(adse_vec3_t a) { return adse_v3(-a.x, -a.y, -a.z); }
static inline adse_real_t adse_v3_dot(adse_vec3_t a, adse_vec3_t b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline adse_vec3_t adse_v3_cross(adse_vec3_t a, adse_vec3_t b)
{
    return adse_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline adse_real_t adse_v3_norm2(adse_vec3_t a) { return adse_v3_dot(a, a); }
static inline adse_real_t adse_v3_norm(adse_vec3_t a) { return ADSE_SQRT(adse_v3_dot(a, a)); }
static inline bool adse_v3_isfinite(adse_vec3_t a) { return isfinite(a.x) && isfinite(a.y) && isfinite(a.z); }

/*
 * Normalise: *out = a/|a| and true when |a| > min_norm and a is finite;
 * otherwise *out is left untouched and false is returned.
 */
static inline bool adse_v3_normalize(adse_vec3_t *out, adse_vec3_t a, adse_real_t min_norm)
{
    adse_real_t n;
    if (!adse_v3_isfinite(a)) return false;
    n = adse_v3_norm(a);
    if (!(n > min_norm)) return false;
    *out = adse_v3_scale(a, ADSE_R(1.0) / n);
    return true;
}

/* S a, with S the skew matrix of e3 = (0,0,1): S a = e3 x a = (-a.y, a.x, 0). */
static inline adse_vec3_t adse_v3_skew_e3(adse_vec3_t a) { return adse_v3(-a.y, a.x, ADSE_R(0.0)); }

/* P_b a = (I - b b^T) a, b unit. */
static inline adse_vec3_t adse_v3_project(adse_vec3_t b, adse_vec3_t a)
{
    return adse_v3_axpy(a, -adse_v3_dot(b, a), b);
}

/*
 * sin and cos in binary32, for the angles adse works with (wrapped yaw, roll,
 * pitch, yaw differences). The float build's ADSE_SIN / ADSE_COS (config.h)
 * are these, so the firmware never links libm's sinf/cosf and their
 * Payne-Hanek reduction for huge arguments (a 400 B stack frame that no
 * bounded angle reaches), and host and target compute the same bits.
 *
 * Method: x = k pi/2 + r with k the nearest integer and pi/2 in three float
 * parts (Cody-Waite; the first two have 12 significant bits, so k times
 * them is exact for |k| < 2^12), then Cephes' minimax polynomials for sin
 * and cos on |r| <= pi/4 and the quadrant of k.
 * Accuracy against the correctly rounded result, every float measured
 * (tests/unit/test_linalg.c, ADSE_TEST_EXHAUSTIVE=1): at most 1.7 ulp for
 * |x| <= 2 pi (1.0 ulp for |x| <= pi/4), at most 2.5 ulp for
 * |x| <= ADSE_TRIG_ACCURATE_RAD; libm's sinf/cosf are within 1 ulp. Odd/even
 * symmetry is exact, sin(-0) = -0. Beyond ADSE_TRIG_ACCURATE_RAD the
 * argument is first reduced exactly modulo the float nearest 2 pi (fmodf):
 * the result is finite, in [-1, 1] and deterministic, but its phase is off
 * by about |x| 2.8e-8 rad (there a float angle has no meaningful phase
 * anyway). NaN or +-Inf gives NaN.
 * Cost: about 50 instructions on a Cortex-M4F for both values (measured
 * mean over the firmware tick), no division; 16 B of stack (40 B more on
 * the fmodf path). Reentrant; no state.
 */
#define ADSE_TRIG_ACCURATE_RAD 4096.0f
void adse_sincosf(float x_rad, float *sin_out, float *cos_out);
static inline float adse_sinf(float x_rad)
{
    float s, c;
    adse_sincosf(x_rad, &s, &c);
    return s;
}
static inline float adse_cosf(float x_rad)
{
    float s, c;
    adse_sincosf(x_rad, &s, &c);
    return c;
}

/* Both sin and cos of x in adse_real_t (one argument reduction in the float build). */
static inline void adse_sincos(adse_real_t x_rad, adse_real_t *s, adse_real_t *c)
{
#if ADSE_REAL_DOUBLE
    *s = sin(x_rad);
    *c = cos(x_rad);
#else
    adse_sincosf(x_rad, s, c);
#endif
}

/* Rz(psi) a (rotation of a about z by psi). */
static inline adse_vec3_t adse_v3_rotz(adse_real_t psi_rad, adse_vec3_t a)
{
    adse_real_t c, s;
    adse_sincos(psi_rad, &s, &c);
    return adse_v3(c * a.x - s * a.y, s * a.x + c * a.y, a.z);
}
/* Rz(psi) a with precomputed cos/sin. */
static inline adse_vec3_t adse_v3_rotz_cs(adse_real_t c, adse_real_t s, adse_vec3_t a)
{
    return adse_v3(c * a.x - s * a.y, s * a.x + c * a.y, a.z);
}

static inline adse_mat3_t adse_m3_zero(void)
{
    adse_mat3_t r;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) r.m[i][j] = ADSE_R(0.0);
    return r;
}
static inline adse_mat3_t adse_m3_identity(void)
{
    adse_mat3_t r = adse_m3_zero();
    r.m[0][0] = r.m[1][1] = r.m[2][2] = ADSE_R(1.0);
    return r;
}
static inline adse_mat3_t adse_m3_rotz(adse_real_t psi_rad)
{
    adse_mat3_t r = adse_m3_identity();
    adse_real_t c, s;
    adse_sincos(psi_rad, &s, &c);
    r.m[0][0] = c;
    r.m[0][1] = -s;
    r.m[1][0] = s;
    r.m[1][1] = c;
    return r;
}
/* The skew matrix S of e3. */
static inline adse_mat3_t adse_m3_skew_e3(void)
{
    adse_mat3_t r = adse_m3_zero();
    r.m[0][1] = ADSE_R(-1.0);
    r.m[1][0] = ADSE_R(1.0);
    return r;
}
/* P = I - b b^T */
static inline adse_mat3_t adse_m3_projector(adse_vec3_t b)
{
    adse_mat3_t r;
    const adse_real_t v[3] = {b.x, b.y, b.z};
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) r.m[i][j] = (i == j ? ADSE_R(1.0) : ADSE_R(0.0)) - v[i] * v[j];
    return r;
}
static inline adse_mat3_t adse_m3_mul(adse_mat3_t a, adse_mat3_t b)
{
    adse_mat3_t r;
    int i, j, k;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) {
            adse_real_t s = ADSE_R(0.0);
            for (k = 0; k < 3; ++k) s += a.m[i][k] * b.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}
static inline adse_mat3_t adse_m3_transpose(adse_mat3_t a)
{
    adse_mat3_t r;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
    return r;
}
static inline adse_mat3_t adse_m3_scale(adse_mat3_t a, adse_real_t s)
{
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) a.m[i][j] *= s;
    return a;
}
static inline adse_vec3_t adse_m3_mulv(adse_mat3_t a, adse_vec3_t v)
{
    return adse_v3(a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
                   a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
                   a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z);
}
/* a^T v */
static inline adse_vec3_t adse_m3_tmulv(adse_mat3_t a, adse_vec3_t v)
{
    return adse_v3(a.m[0][0] * v.x + a.m[1][0] * v.y + a.m[2][0] * v.z,
                   a.m[0][1] * v.x + a.m[1][1] * v.y + a.m[2][1] * v.z,
                   a.m[0][2] * v.x + a.m[1][2] * v.y + a.m[2][2] * v.z);
}

#define ADSE_PI ADSE_R(3.14159265358979323846)

/* Wrap an angle to [-pi, pi). Finite input required (NaN stays NaN). */
static inline adse_real_t adse_wrap_pi(adse_real_t a)
{
    const adse_real_t two_pi = ADSE_R(2.0) * ADSE_PI;
    if (a >= -ADSE_PI && a < ADSE_PI) return a;
    a = a - two_pi * ADSE_FLOOR((a + ADSE_PI) / two_pi);
    if (a >= ADSE_PI) a -= two_pi; /* rounding guard */
    if (a < -ADSE_PI) a += two_pi;
    return a;
}

/*
 * Symmetric eigenvalues of the n x n matrix a (row-major, n*n entries),
 * by cyclic Jacobi rotations. a is destroyed (overwritten by the rotated
 * matrix). eig (n entries) receives the eigenvalues in ascending order.
 * Returns the number of sweeps used, or -1 if it did not converge within
 * max_sweeps (eig then holds the current diagonal, sorted). Cost O(n^3) per
 * sweep. Reentrant; no allocation (a is the workspace).
 */
int adse_linalg_sym_eig(adse_real_t *a, adse_real_t *eig, int n, int max_sweeps);

#endif /* ADSE_LINALG_H */
