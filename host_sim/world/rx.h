/*
 * rx.h - what an agent does with the inter-agent messages that reach it in
 * one tick, before its step: decode the wire bytes, drop what
 * adse_agent_check_msg would reject, keep the newest per sender. The
 * in-process bus (world.c) and the agent process (node.c) both call this, so
 * the two transports hand the step exactly the same messages.
 */
#ifndef HS_RX_H
#define HS_RX_H

#include <stdint.h>
#include "adse/agent.h"
#include "adse_frame.h"
#include "adse_msg_lcm.h"
#include "clock.h"

/* Most messages due to one agent in one tick: every neighbour, duplicated. */
#define HS_RX_MAX (2 * ADSE_MAX_NEIGHBORS)

typedef struct {
    unsigned long long n_delivered;   /* handed to the step */
    unsigned long long n_rejected;    /* undecodable, rejected by adse_agent_check_msg, or a duplicate */
    long long age_min_us, age_max_us; /* of the delivered ones (receive - send, world time); valid if n_delivered > 0 */
} hs_rx_stats_t;

/*
 * Fill in->msg / in->n_msgs from the n wire messages bytes[0..n) of len[0..n)
 * bytes due at t_us - a whole message (ADSE_MSG_WIRE_SIZE, LCM) or a radio
 * frame (adse_frame.h, shorter: its time unwrapped against the sender's held one)
 * (the agent's own clock; in delivery order), judged against the agent's
 * current state. Adds to *st; clk maps the clocks back to world time for the
 * ages (agent `self` received at world time world_us, the sender sent). n <= HS_RX_MAX.
 */
void hs_rx_filter(const adse_agent_t *agent, const adse_params_t *prm, int64_t t_us,
                  const uint8_t (*bytes)[ADSE_MSG_WIRE_SIZE], const uint16_t *len, int n, adse_agent_input_t *in,
                  hs_rx_stats_t *st, const hs_clocks_t *clk, int self, int64_t world_us);

/* acc += st (counts add, ages take min/max). */
void hs_rx_stats_add(hs_rx_stats_t *acc, const hs_rx_stats_t *st);

#endif /* HS_RX_H */
