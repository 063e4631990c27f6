/*
 * rng.c - the agent's random stream (rng.h).
 */
#include "rng.h"

#include <math.h>

static uint64_t next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

adse_real_t adse_rng_uniform(uint64_t *s)
{
    return ((adse_real_t)(next(s) >> 40) + ADSE_R(0.5)) * ADSE_R(5.9604644775390625e-08); /* 2^-24 */
}

adse_real_t adse_rng_normal(uint64_t *s)
{
    const adse_real_t u1 = adse_rng_uniform(s), u2 = adse_rng_uniform(s);
    return ADSE_SQRT(ADSE_R(-2.0) * ADSE_LOG(u1)) * ADSE_COS(ADSE_R(2.0) * ADSE_PI * u2);
}

adse_vec3_t adse_rng_unit(uint64_t *s)
{
    adse_vec3_t v;
    do {
        /* one draw per statement: argument evaluation order is unspecified in
         * C, and host and target compilers do differ */
        const adse_real_t x = adse_rng_normal(s);
        const adse_real_t y = adse_rng_normal(s);
        const adse_real_t z = adse_rng_normal(s);
        v = adse_v3(x, y, z);
    } while (!adse_v3_normalize(&v, v, ADSE_R(1e-3)));
    return v;
}
