/*
 * adse_test.h - shared helpers for the cmocka tests.
 *
 *  - ADSE_ASSERT_NEAR(a, b, tol): the one tolerance helper (absolute);
 *    ADSE_ASSERT_REL(a, b, rtol): relative to max(|a|,|b|, 1e-30).
 *  - A seeded, printed RNG (splitmix64 -> uniform/normal), seed from the
 *    ADSE_TEST_SEED environment variable or the test's default.
 *  - ADSE_TEST_TOL(float_tol, double_tol): pick by the real type in use.
 */
#ifndef ADSE_TEST_H
#define ADSE_TEST_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <cmocka.h>

#include "adse/config.h"
#include "adse/linalg.h"

#if ADSE_REAL_DOUBLE
#define ADSE_TEST_TOL(f, d) (d)
#else
#define ADSE_TEST_TOL(f, d) (f)
#endif

static inline void adse_assert_near_impl(double a, double b, double tol, const char *ea, const char *eb,
                                         const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        fail_msg("%s:%d: |%s - %s| = |%.9g - %.9g| = %.3g > tol %.3g", file, line, ea, eb, a, b, fabs(a - b), tol);
    }
}
static inline void adse_assert_rel_impl(double a, double b, double rtol, const char *ea, const char *eb,
                                        const char *file, int line)
{
    double scale = fmax(fmax(fabs(a), fabs(b)), 1e-30);
    if (!(fabs(a - b) <= rtol * scale)) {
        fail_msg("%s:%d: %s = %.9g vs %s = %.9g: relative error %.3g > %.3g", file, line, ea, a, eb, b,
                 fabs(a - b) / scale, rtol);
    }
}
#define ADSE_ASSERT_NEAR(a, b, tol)                                                                                    \
    adse_assert_near_impl((double)(a), (double)(b), (double)(tol), #a, #b, __FILE__, __LINE__)
#define ADSE_ASSERT_REL(a, b, rtol)                                                                                    \
    adse_assert_rel_impl((double)(a), (double)(b), (double)(rtol), #a, #b, __FILE__, __LINE__)
#define ADSE_ASSERT_V3_NEAR(a, b, tol)                                                                                 \
    do {                                                                                                               \
        ADSE_ASSERT_NEAR((a).x, (b).x, tol);                                                                           \
        ADSE_ASSERT_NEAR((a).y, (b).y, tol);                                                                           \
        ADSE_ASSERT_NEAR((a).z, (b).z, tol);                                                                           \
    } while (0)

/* ---- seeded RNG ---- */
typedef struct {
    uint64_t s;
} adse_test_rng_t;

static inline uint64_t adse_test_rng_u64(adse_test_rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
/* uniform in [0, 1) */
static inline double adse_test_rng_uniform(adse_test_rng_t *r)
{
    return (double)(adse_test_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
}
static inline double adse_test_rng_range(adse_test_rng_t *r, double lo, double hi)
{
    return lo + (hi - lo) * adse_test_rng_uniform(r);
}
static inline double adse_test_rng_normal(adse_test_rng_t *r)
{
    double u1 = adse_test_rng_uniform(r), u2 = adse_test_rng_uniform(r);
    if (u1 < 1e-300) u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
/* Random unit vector, uniform on the sphere. */
static inline adse_vec3_t adse_test_rng_unit(adse_test_rng_t *r)
{
    double x = adse_test_rng_normal(r), y = adse_test_rng_normal(r), z = adse_test_rng_normal(r);
    double n = sqrt(x * x + y * y + z * z);
    return adse_v3((adse_real_t)(x / n), (adse_real_t)(y / n), (adse_real_t)(z / n));
}
/* Seed from ADSE_TEST_SEED or the default; printed so a failure can be replayed. */
static inline adse_test_rng_t adse_test_rng_seeded(const char *who, uint64_t def)
{
    adse_test_rng_t r;
    const char *env = getenv("ADSE_TEST_SEED");
    r.s = env ? (uint64_t)strtoull(env, NULL, 0) : def;
    printf("[ seed     ] %s: ADSE_TEST_SEED=%llu\n", who, (unsigned long long)r.s);
    return r;
}

#endif /* ADSE_TEST_H */
