/*
 * rng.h - host_sim's seeded random streams (splitmix64), shared by the world
 * and the agent configuration so that every process draws the same numbers.
 */
#ifndef HS_RNG_H
#define HS_RNG_H

#include <math.h>
#include <stdint.h>

typedef struct {
    uint64_t s;
} rng_t;

static inline uint64_t rng_u64(rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static inline double rng_uniform(rng_t *r) { return ((double)(rng_u64(r) >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
static inline double rng_normal(rng_t *r)
{
    const double u1 = rng_uniform(r), u2 = rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}
/* An independent stream per (seed, purpose, a, b): adding agents changes no other stream. */
static inline rng_t rng_stream(uint64_t seed, uint64_t purpose, uint64_t a, uint64_t b)
{
    rng_t r;
    r.s = seed * 0x9E3779B97F4A7C15ull ^ (purpose << 48) ^ (a << 24) ^ b;
    (void)rng_u64(&r);
    return r;
}

#endif /* HS_RNG_H */
