/*
 * transport.h - the world's side of the LCM transport: one process per agent
 * (adse_agent), lockstep on simulated time. Channels and protocol:
 * host_sim/README.md, "LCM channels".
 *
 *   hs_lcm_world_open    LCM instance, optional event log of every channel
 *   hs_lcm_world_start   spawn the agents (or wait for agents started elsewhere), HELLO/READY
 *   hs_lcm_world_tick    publish every agent's input of one tick, wait for every reply
 *   hs_lcm_world_state   publish the true state of the tick (ADSE_WORLD: logs, adse_replay)
 *   hs_lcm_world_close   STOP, collect the agents' counts, reap (or kill) the children
 *
 * The link model stays in the world (world.c): what the transport carries to
 * agent i is exactly the list of wire messages the in-process bus would hand
 * it, and what it brings back is the whole adse_agent_output_t, bit for bit.
 */
#ifndef HS_TRANSPORT_H
#define HS_TRANSPORT_H

#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stddef.h>
#include <stdint.h>

#include "adse/agent.h"
#include "adse_msg_lcm.h"
#include "link.h"
#include "runner.h"
#include "rx.h"

typedef struct {
    const char *url;       /* NULL: a fresh udpm URL on this host for this run (ttl=0) */
    bool wait_agents;      /* false: start the N agents as child processes; true: wait for them */
    const char *agent_bin; /* NULL: adse_agent next to the running program */
    const char *const
        *agent_args;    /* how the children select the scenario (--scenario X --seed N ...), NULL-terminated */
    double timeout_s;   /* handshake and every tick */
    FILE *log;          /* LCM event log of every channel (the caller's stream), NULL: none */
    const uint8_t *key; /* the team key (lcm_auth.h; 16 bytes), NULL: unsigned packets */
    const volatile sig_atomic_t *stop; /* set by a signal (cli/cleanup.h): waits end at once; NULL: none */
} hs_lcm_opts_t;

typedef struct hs_lcm_world hs_lcm_world_t;

hs_lcm_world_t *hs_lcm_world_open(const hs_lcm_opts_t *o, char *err, size_t errlen);
/* The URL in use (for messages: how to start agents elsewhere). */
const char *hs_lcm_world_url(const hs_lcm_world_t *t);

/* digest[i]: hs_agent_digest of agent i (an agent with another one is refused). link (kept, may
 * be NULL): the scenario's link model, whose reboots say which agents are down at a tick: those
 * get no input and are not waited for (their node skips the same ticks: node.h). */
int hs_lcm_world_start(hs_lcm_world_t *t, int n, const uint64_t *digest, double bearing_norm_tol, int64_t tick_us,
                       int64_t n_ticks, const hs_link_t *link, char *err, size_t errlen);

/*
 * One tick: agent i gets in[i] and the n_rx[i] wire messages rx[i][0..n_rx[i]) of rx_len[i][..] bytes;
 * on return out[i] is its output and st[i] what it did with the messages
 * (both only on success). status[i] the step's status (>= 0).
 */
int hs_lcm_world_tick(hs_lcm_world_t *t, int64_t tick, const adse_agent_input_t *in,
                      const uint8_t (*rx)[HS_RX_MAX][ADSE_MSG_WIRE_SIZE], const uint16_t (*rx_len)[HS_RX_MAX],
                      const int *n_rx, adse_agent_output_t *out, hs_rx_stats_t *st, adse_status_t *status, char *err,
                      size_t errlen);

/* Row-major R_w_b[i][9]; the link counters (cumulative). */
int hs_lcm_world_state(hs_lcm_world_t *t, int64_t tick, int64_t t_us, int n, const double (*p_w)[3],
                       const double (*v_w)[3], const double (*R_w_b)[9], const double *psi,
                       const hs_link_counts_t *link);

/*
 * End the run (ok: STOP after the last tick; else abort) and free t. Prints
 * the rejection counts of the world and of every agent to `report` (NULL:
 * none). Returns -1 with a message if ok and an agent did not end cleanly.
 */
int hs_lcm_world_close(hs_lcm_world_t *t, bool ok, FILE *report, char *err, size_t errlen);

/* t as the world's agent runner (world/runner.h): start, tick, state, close above. */
hs_runner_t hs_lcm_runner(hs_lcm_world_t *t);

#endif /* HS_TRANSPORT_H */
