/*
 * adse/config.h - build-time configuration shared by every adse module.
 *
 * adse_real_t is float by default (firmware); define ADSE_REAL_DOUBLE=1 for a
 * double build (host analysis). Literals go through ADSE_R() so that the float
 * build stays -Wdouble-promotion clean.
 *
 * Compile-time maxima size every caller-owned struct; runtime counts live
 * inside them.
 */
#ifndef ADSE_CONFIG_H
#define ADSE_CONFIG_H

#include <stdint.h>
#include <stdbool.h>
#include <stddef.h>

#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error "adse must not be built with -ffast-math / -ffinite-math-only: it removes the NaN checks"
#endif

#ifndef ADSE_REAL_DOUBLE
#define ADSE_REAL_DOUBLE 0
#endif

#if ADSE_REAL_DOUBLE
typedef double adse_real_t;
#define ADSE_R(x) (x)
#define ADSE_SQRT sqrt
#define ADSE_FABS fabs
#define ADSE_SIN sin
#define ADSE_COS cos
#define ADSE_ATAN2 atan2
#define ADSE_POW pow
#define ADSE_EXP exp
#define ADSE_LOG log
#define ADSE_FLOOR floor
#define ADSE_REAL_EPS 2.220446049250313e-16
#else
typedef float adse_real_t;
#define ADSE_R(x) (x##f)
#define ADSE_SQRT sqrtf
#define ADSE_FABS fabsf
/* adse's own float sin/cos (adse/linalg.h: accuracy, range, why not libm's) */
#define ADSE_SIN adse_sinf
#define ADSE_COS adse_cosf
#define ADSE_ATAN2 atan2f
#define ADSE_POW powf
#define ADSE_EXP expf
#define ADSE_LOG logf
#define ADSE_FLOOR floorf
#define ADSE_REAL_EPS 1.1920929e-07f
#endif

/* Largest team one agent state can describe (ids are 0 .. ADSE_MAX_AGENTS-1). */
#ifndef ADSE_MAX_AGENTS
#define ADSE_MAX_AGENTS 8
#endif
/* Largest number of neighbours (agents it senses, is sensed by, or talks to). */
#ifndef ADSE_MAX_NEIGHBORS
#define ADSE_MAX_NEIGHBORS 6
#endif
/* Number of dynamic-average-consensus channels carried in every message. */
#define ADSE_CONS_CHANNELS 6

#if ADSE_MAX_AGENTS < 2 || ADSE_MAX_AGENTS > 32
#error "ADSE_MAX_AGENTS must be in [2, 32]"
#endif
#if ADSE_MAX_NEIGHBORS < 1 || ADSE_MAX_NEIGHBORS >= ADSE_MAX_AGENTS
#error "ADSE_MAX_NEIGHBORS must be in [1, ADSE_MAX_AGENTS-1]"
#endif
#if ADSE_MAX_NEIGHBORS != 6
/* The LCM message type (codec/lcm/adse_agent_msg.lcm) fixes its arrays at 6. */
#error "ADSE_MAX_NEIGHBORS must match the array size of the LCM message (6)"
#endif

/*
 * Programmer errors (NULL self, impossible index) are assertions. The default
 * compiles to nothing that needs libc; a test build maps it to cmocka's
 * mock_assert, a firmware build may map it to a fault handler.
 */
#if defined(ADSE_TEST_ASSERT) && ADSE_TEST_ASSERT && !defined(ADSE_ASSERT)
void mock_assert(const int result, const char *const expression, const char *const file, const int line);
#define ADSE_ASSERT(cond) mock_assert((int)(cond), #cond, __FILE__, __LINE__)
#endif
#ifndef ADSE_ASSERT
#define ADSE_ASSERT(cond) ((void)0)
#endif

#endif /* ADSE_CONFIG_H */
