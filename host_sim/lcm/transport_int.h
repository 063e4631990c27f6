/*
 * transport_int.h - internal to host_sim/lcm: the world's side of the LCM
 * transport, shared by transport.c and transport_end.c (transport.h is its
 * interface).
 */
#ifndef HS_TRANSPORT_INT_H
#define HS_TRANSPORT_INT_H

#include <lcm/lcm.h>
#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

#include "eventlog.h"
#include "lcm_auth.h"
#include "node.h"
#include "supervise.h"
#include "transport.h"
#include "adse_agent_status.h"
#include "adse_tick_input.h"
#include "adse_tick_output.h"
#include "adse_world_state.h"

#define RESEND_MS 50 /* ask again for a reply missing after this long */
#define HELLO_MS 100 /* HELLO / STOP repetition */
#define CLOSE_S 5.0  /* how long STOP waits for the agents to report and exit */

typedef char check_lcm_agents[(sizeof(((adse_world_state *)0)->psi) / sizeof(double) == ADSE_MAX_AGENTS) ? 1 : -1];
typedef char
    check_lcm_reject[(sizeof(((adse_agent_status *)0)->rejected) / sizeof(int64_t) == HS_NODE_N_REJECT) ? 1 : -1];

struct hs_lcm_world {
    lcm_t *lcm;
    hs_evlog_t log;
    char url[256];
    hs_procs_t procs; /* the children, when it spawns them */
    bool wait_agents;
    double timeout_s;
    const volatile sig_atomic_t *stop; /* hs_lcm_opts_t.stop */
    int64_t run_id;
    int n;
    double norm_tol;
    uint64_t digest[ADSE_MAX_AGENTS];
    /* handshake / end */
    bool ready[ADSE_MAX_AGENTS], done[ADSE_MAX_AGENTS], mismatch[ADSE_MAX_AGENTS];
    uint64_t their_digest[ADSE_MAX_AGENTS];
    uint64_t agent_rej[ADSE_MAX_AGENTS][HS_NODE_N_REJECT];
    /* the tick in flight */
    int64_t tick, t_us;
    int64_t t_in[ADSE_MAX_AGENTS]; /* each agent's own clock at this tick (its input's t_us) */
    bool have[ADSE_MAX_AGENTS];
    adse_agent_output_t *out;
    hs_rx_stats_t *st;
    adse_status_t *status;
    int refused[ADSE_MAX_AGENTS];         /* last negative status for this tick, 0: none */
    const char *invalid[ADSE_MAX_AGENTS]; /* why the last reply of this tick on its channel was rejected, NULL: none */
    /* counts */
    uint64_t rej[HS_NODE_N_REJECT];
    unsigned long long n_dup_replies, n_resent;
    int64_t last_tick;
    int64_t tick_us, n_ticks;
    const hs_link_t *link; /* the scenario's link model: who is down for a reboot (not stepped) */
    /* packet scratch (too big for the stack of an LCM callback) */
    adse_tick_input in_pkt;
    adse_tick_output out_pkt;
    adse_world_state state_pkt;
    uint8_t buf[4096];
    hs_auth_t auth;                            /* signs what it publishes, verifies what it receives */
    uint8_t sealed[4096 + ADSE_AUTH_OVERHEAD]; /* a signed packet */
};

static inline double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Publish len bytes of buf on ch (and log them); -1 on failure. */
int hs_lcm_publish(hs_lcm_world_t *t, const char *ch, const void *buf, int len);
/* One ADSE_CTRL command (HELLO, STOP) with the run's parameters. */
int hs_lcm_publish_ctrl(hs_lcm_world_t *t, int8_t cmd);
/*
 * The world's handlers of its agents' replies (the bodies of its LCM callbacks on
 * ADSE_STATUS_<i> and ADSE_OUT_<i>): one packet of size bytes received on channel,
 * verified (signed runs), judged, counted in t->rej[] when rejected. A channel that
 * is not PREFIX<i> with i < t->n is not this run's and is left alone.
 */
void hs_lcm_on_status_packet(hs_lcm_world_t *t, const char *channel, const void *data, size_t size);
void hs_lcm_on_output_packet(hs_lcm_world_t *t, const char *channel, const void *data, size_t size);
/* "0, 3" : the agents i < t->n with !have[i], into s[0..n). */
void hs_lcm_list_missing(const hs_lcm_world_t *t, const bool *have, char *s, size_t n);

#endif /* HS_TRANSPORT_INT_H */
