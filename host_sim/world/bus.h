/*
 * bus.h - the in-world message bus and its link model (scenario "link",
 * link.h): the frame of N bytes agent i sends at t reaches every agent it
 * communicates with at the first tick at or after t + delay (never in the
 * tick it was sent: the agents step after the bus has handed out that tick's
 * frames), unless the sender's bandwidth budget refuses it, an outage or a
 * reboot silences the sender or the receiver, or the link loses it; some
 * arrive twice. Each directed link (i, j) draws from its own seeded streams
 * (loss and duplication; delays), and draws them for every frame the sender
 * offers, so adding an agent, an outage or a budget does not change another
 * link's or another frame's draws. Both agent runners' messages go through
 * it: what it hands agent i is the list of wire frames due at t, in order of
 * their delivery time.
 */
#ifndef HS_BUS_H
#define HS_BUS_H

#include <stddef.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse_frame.h"
#include "adse_msg_lcm.h"
#include "link.h"
#include "rng.h"
#include "runner.h"
#include "scenario.h"

typedef struct {
    int64_t deliver_us, sent_us;
    uint8_t from;
    uint16_t len;
    uint8_t bytes[ADSE_MSG_WIRE_SIZE]; /* the whole message, or a frame (link.frame_mtu <= this) */
} hs_bus_msg_t;

typedef struct {
    const hs_scenario_t *sc;
    int n;
    int cap;                                           /* in-flight frames per receiver (from the longest delay) */
    uint32_t comm[ADSE_MAX_AGENTS];                    /* bit j: i and j communicate */
    rng_t link_rng[ADSE_MAX_AGENTS][ADSE_MAX_AGENTS];  /* loss, duplication */
    rng_t delay_rng[ADSE_MAX_AGENTS][ADSE_MAX_AGENTS]; /* jitter, one draw per copy */
    hs_burst_t burst[ADSE_MAX_AGENTS][ADSE_MAX_AGENTS];
    hs_bucket_t bucket[ADSE_MAX_AGENTS];
    adse_frame_tx_t tx[ADSE_MAX_AGENTS];                 /* each sender's frame scheduler (link.frame_mtu > 0) */
    int64_t newest_us[ADSE_MAX_AGENTS][ADSE_MAX_AGENTS]; /* [i][j]: send time of j's newest frame delivered to i, -1 */
    struct {
        hs_bus_msg_t *slot; /* cap of them */
        int n;
    } inbox[ADSE_MAX_AGENTS];
    hs_bus_msg_t *due; /* scratch: one receiver's frames due in a tick */
} hs_bus_t;

/* The links of scenario sc: i and j communicate when either one is the other's neighbour. -1: out of memory. */
int hs_bus_init(hs_bus_t *bus, const hs_scenario_t *sc, char *err, size_t errlen);
void hs_bus_free(hs_bus_t *bus);

/* The frames due to agent i at t_us into rx[0..*n_rx) with their lengths rx_len, in delivery
 * order (none when i is silent); counts deliveries, outages and reboots into cnt. */
void hs_bus_due(hs_bus_t *bus, int i, int64_t t_us, uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], uint16_t *rx_len, int *n_rx,
                hs_link_counts_t *cnt);

/* Agent i's message of t_us to every agent it communicates with - whole, or its next frame
 * (adse_frame_encode) when link.frame_mtu is set; counts what the links did. */
int hs_bus_send(hs_bus_t *bus, int i, int64_t t_us, const adse_msg_t *msg, hs_link_counts_t *cnt, char *err,
                size_t errlen);

#endif /* HS_BUS_H */
