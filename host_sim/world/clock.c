/*
 * clock.c - the agents' own clocks (clock.h).
 */
#include "clock.h"

#include <math.h>

#include "rng.h"

void hs_clocks_init(hs_clocks_t *c, double offset_s, double drift_ppm, uint64_t seed, int n)
{
    int i;
    c->on = offset_s > 0.0 || drift_ppm > 0.0;
    for (i = 0; i < ADSE_MAX_AGENTS; ++i) {
        c->base_us[i] = 0;
        c->drift[i] = 0.0;
    }
    if (!c->on) return;
    for (i = 0; i < n && i < ADSE_MAX_AGENTS; ++i) {
        rng_t g = rng_stream(seed, 4, (uint64_t)i, 0);
        const double off = offset_s * (2.0 * rng_uniform(&g) - 1.0);
        const double ppm = drift_ppm * (2.0 * rng_uniform(&g) - 1.0);
        c->base_us[i] = (int64_t)llround((offset_s + off) * 1e6);
        c->drift[i] = ppm * 1e-6;
    }
}

int64_t hs_clock_agent(const hs_clocks_t *c, int i, int64_t t_us)
{
    if (!c->on) return t_us;
    return c->base_us[i] + t_us + (int64_t)floor((double)t_us * c->drift[i]);
}

int64_t hs_clock_world(const hs_clocks_t *c, int i, int64_t t_i_us)
{
    if (!c->on) return t_i_us;
    return (int64_t)llround((double)(t_i_us - c->base_us[i]) / (1.0 + c->drift[i]));
}
