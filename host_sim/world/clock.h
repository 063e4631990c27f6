/*
 * clock.h - each simulated agent's own clock (scenario "clocks"): what the
 * agent reads as its time, t_i = base + offset_i + t (1 + drift_i), from the
 * world's time t. offset_i and drift_i are drawn per agent from the run's seed
 * (stream 4), uniform in [-offset_s, offset_s] and [-drift_ppm, drift_ppm];
 * base = offset_s keeps every clock non-negative. A reboot (link.reboots) at
 * world time `at` restarts the agent's clock: from then t_i = HS_CLOCK_BOOT_US
 * + (t - at) (1 + drift_i), as a board's clock restarts at power-on. Without
 * "clocks" (or with both spreads 0) t_i = t: one shared clock, as before, and
 * a reboot keeps it. The library never compares two agents' clocks
 * (adse/agent.h, 'Clocks'); the world uses the inverse only for its own
 * statistics (message ages in world time).
 */
#ifndef HS_CLOCK_H
#define HS_CLOCK_H

#include <stdbool.h>
#include <stdint.h>

#include "adse/config.h"
#include "scenario.h"

/* What a rebooted agent's clock reads at the reboot instant [us]. */
#define HS_CLOCK_BOOT_US INT64_C(1000)

typedef struct {
    bool on;
    int64_t base_us[ADSE_MAX_AGENTS]; /* base + offset_i [us] */
    double drift[ADSE_MAX_AGENTS];    /* relative rate error, drift_ppm_i * 1e-6 */
    const hs_link_t *link;            /* its reboots restart the clocks */
} hs_clocks_t;

/* From the scenario's "clocks", its reboots and its (the run's) seed; keeps a pointer to sc->link. */
void hs_clocks_init(hs_clocks_t *c, const hs_scenario_t *sc);
/* Agent i's clock at world time t_us. */
int64_t hs_clock_agent(const hs_clocks_t *c, int i, int64_t t_us);
/* The world time at which agent i's clock read t_i_us, in its last boot before world time near_us. */
int64_t hs_clock_world(const hs_clocks_t *c, int i, int64_t t_i_us, int64_t near_us);

#endif /* HS_CLOCK_H */
