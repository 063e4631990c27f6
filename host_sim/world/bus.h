/*
 * bus.h - the in-world message bus and its link model (scenario "link"):
 * a message agent i sends at t reaches every agent it communicates with at
 * t + latency_ticks * tick, unless lost; some arrive twice. Each directed
 * link (i, j) draws from its own seeded stream, so adding an agent does not
 * change another link's losses. Both agent runners' messages go through it:
 * what it hands agent i is the list of wire messages due at t.
 */
#ifndef HS_BUS_H
#define HS_BUS_H

#include <stddef.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse_msg_lcm.h"
#include "rng.h"
#include "runner.h"
#include "scenario.h"

/* In-flight messages per receiver: at most ADSE_MAX_AGENTS - 1 senders, each sending one message
 * per tick that may arrive twice (duplication), each held for latency_ticks ticks. (Before: 64
 * slots, which a receiver with 4 senders overflowed from a latency of 17 ticks.) */
#define HS_BUS_SLOTS ((ADSE_MAX_AGENTS - 1) * 2 * HS_LINK_LATENCY_MAX)

typedef struct {
    int64_t deliver_us;
    uint8_t from;
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
} hs_bus_msg_t;

typedef struct {
    const hs_scenario_t *sc;
    int n;
    uint32_t comm[ADSE_MAX_AGENTS]; /* bit j: i and j communicate */
    rng_t link_rng[ADSE_MAX_AGENTS][ADSE_MAX_AGENTS];
    struct {
        hs_bus_msg_t slot[HS_BUS_SLOTS];
        int n;
    } inbox[ADSE_MAX_AGENTS];
} hs_bus_t;

/* The links of scenario sc: i and j communicate when either one is the other's neighbour. */
void hs_bus_init(hs_bus_t *bus, const hs_scenario_t *sc);

/* The messages due to agent i at t_us into rx[0..*n_rx), in delivery order. -1 with a message on overflow. */
int hs_bus_due(hs_bus_t *bus, int i, int64_t t_us, uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], int *n_rx, char *err,
               size_t errlen);

/* Agent i's message of t_us to every agent it communicates with; counts what the links did. */
int hs_bus_send(hs_bus_t *bus, int i, int64_t t_us, const adse_msg_t *msg, hs_link_counts_t *cnt, char *err,
                size_t errlen);

#endif /* HS_BUS_H */
