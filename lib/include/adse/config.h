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

/*
 * Agent ids are 16 bits (0 .. ADSE_ID_MAX): nothing in an agent's state, its
 * step or its messages is sized by the team, only by its neighbours.
 */
typedef uint16_t adse_id_t;
#define ADSE_ID_MAX 65534u
/* Largest number of neighbours (agents it senses, is sensed by, or talks to).
 * Every per-agent array is this long: memory and time per tick grow with it.
 * 6 keeps the firmware budgets (firmware/README.md); the build takes
 * ADSE_MAX_NEIGHBORS=N (make NBR=N), up to 32 (neighbour masks are 32 bits). */
#ifndef ADSE_MAX_NEIGHBORS
#define ADSE_MAX_NEIGHBORS 6
#endif
/* Largest team host_sim and the LCM transport hold (their arrays over the
 * team; not used by lib/, whose team size is the parameter n_agents). */
#ifndef ADSE_MAX_AGENTS
#define ADSE_MAX_AGENTS 8
#endif
/* Number of dynamic-average-consensus channels carried in every message. */
#define ADSE_CONS_CHANNELS 6

#if ADSE_MAX_AGENTS < 2 || ADSE_MAX_AGENTS > 32
#error "ADSE_MAX_AGENTS must be in [2, 32] (host_sim's team masks are 32 bits)"
#endif
#if ADSE_MAX_NEIGHBORS < 1 || ADSE_MAX_NEIGHBORS > 32
#error "ADSE_MAX_NEIGHBORS must be in [1, 32] (neighbour masks are 32 bits)"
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
