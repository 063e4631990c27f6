/*
 * rng.h - internal to lib/: the agent's own random stream (splitmix64), so
 * that adding an agent changes no other agent's draws. Deterministic on every
 * target: one draw per statement (argument evaluation order is unspecified).
 */
#ifndef ADSE_RNG_H
#define ADSE_RNG_H

#include "adse/linalg.h"

/* Uniform in (0, 1). */
adse_real_t adse_rng_uniform(uint64_t *s);
/* Standard normal (Box-Muller, one of the pair). */
adse_real_t adse_rng_normal(uint64_t *s);
/* Uniform on the unit sphere. */
adse_vec3_t adse_rng_unit(uint64_t *s);

#endif /* ADSE_RNG_H */
