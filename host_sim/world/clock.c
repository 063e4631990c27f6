/*
 * clock.c - the agents' own clocks (clock.h).
 */
#include "clock.h"

#include <math.h>

#include "rng.h"

void hs_clocks_init(hs_clocks_t *c, const hs_scenario_t *sc)
{
    int i;
    c->on = sc->clock_offset_s > 0.0 || sc->clock_drift_ppm > 0.0;
    c->link = &sc->link;
    for (i = 0; i < ADSE_MAX_AGENTS; ++i) {
        c->base_us[i] = 0;
        c->drift[i] = 0.0;
    }
    if (!c->on) return;
    for (i = 0; i < sc->n_agents && i < ADSE_MAX_AGENTS; ++i) {
        rng_t g = rng_stream(sc->seed, 4, (uint64_t)i, 0);
        const double off = sc->clock_offset_s * (2.0 * rng_uniform(&g) - 1.0);
        const double ppm = sc->clock_drift_ppm * (2.0 * rng_uniform(&g) - 1.0);
        c->base_us[i] = (int64_t)llround((sc->clock_offset_s + off) * 1e6);
        c->drift[i] = ppm * 1e-6;
    }
}

/* The world time agent i last booted at, at or before t_us (0: the run's start), and the clock it read then. */
static int64_t last_boot(const hs_clocks_t *c, int i, int64_t t_us, int64_t *clock0_us)
{
    int64_t at = 0;
    int k;
    *clock0_us = c->base_us[i];
    for (k = 0; k < c->link->n_reboots; ++k) {
        if (c->link->reboot[k].agent == i && c->link->reboot[k].at_us <= t_us && c->link->reboot[k].at_us >= at) {
            at = c->link->reboot[k].at_us;
            *clock0_us = HS_CLOCK_BOOT_US;
        }
    }
    return at;
}

int64_t hs_clock_agent(const hs_clocks_t *c, int i, int64_t t_us)
{
    int64_t c0;
    int64_t at;
    if (!c->on) return t_us;
    at = last_boot(c, i, t_us, &c0);
    return c0 + (t_us - at) + (int64_t)floor((double)(t_us - at) * c->drift[i]);
}

int64_t hs_clock_world(const hs_clocks_t *c, int i, int64_t t_i_us, int64_t near_us)
{
    int64_t c0;
    int64_t at;
    if (!c->on) return t_i_us;
    at = last_boot(c, i, near_us, &c0);
    return at + (int64_t)llround((double)(t_i_us - c0) / (1.0 + c->drift[i]));
}
