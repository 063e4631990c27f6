/*
 * node.h - one agent behind the LCM transport: what adse_agent runs for every
 * packet on its input channel ADSE_IN_<id>, and what adse_replay runs over a
 * recorded log. Decodes and judges the packet (size, fingerprint, run, id,
 * tick sequence, counts), takes the delivered messages (hs_rx_filter, as the
 * in-process bus does), steps the agent and builds its reply.
 *
 * Nothing a packet carries can crash it or change the agent except the
 * genuine next tick: everything else is rejected and counted by reason.
 */
#ifndef HS_NODE_H
#define HS_NODE_H

#include <stdbool.h>
#include <stdio.h>
#include <stddef.h>
#include <stdint.h>
#include "adse/agent.h"
#include "clock.h"
#include "lcm_auth.h"
#include "scenario.h"
#include "adse_tick_output.h"

/*
 * Reasons a packet is rejected: index into rej[] (also the agent_status.rejected[]
 * layout); 0 is "accepted", never counted.
 */
enum {
    HS_REJ_SIZE = 1,        /* truncated or over-long: not one whole packet of the type */
    HS_REJ_FINGERPRINT = 2, /* another LCM type (fingerprint mismatch) */
    HS_REJ_RUN = 3,         /* another run's run_id */
    HS_REJ_ID = 4,          /* names another agent than the channel's (misrouted or impersonating) */
    HS_REJ_STALE = 5,       /* a tick already stepped (replayed) */
    HS_REJ_FUTURE = 6,      /* a tick beyond the next one (out of sequence) */
    HS_REJ_FIELD = 7,       /* a count or id out of range */
    HS_REJ_INPUT = 8,       /* adse_agent_step rejected the values (non-finite, non-unit, time); agent unchanged */
    HS_REJ_NONFINITE = 9,   /* (world) a reply with a non-finite command or telemetry */
    HS_REJ_MSG = 10,        /* (world) a reply whose message fails adse_msg_validate or is not the sender's */
    HS_REJ_CTRL = 11,       /* a control packet that does not fit the run (STOP at the wrong tick, ...) */
    /* signed runs (lcm_auth.h): */
    HS_REJ_UNSIGNED = 12,       /* no envelope */
    HS_REJ_BAD_TAG = 13,        /* forged, tampered, another channel's, or signed with another key of the same id */
    HS_REJ_REPLAYED = 14,       /* a sequence already accepted, or older than the replay window */
    HS_REJ_UNKNOWN_SENDER = 15, /* a sender id that does not talk to this process */
    HS_REJ_UNKNOWN_KEY = 16,    /* signed with another key id (another key file) */
    HS_NODE_N_REJECT = 20
};
/* Short names of the reasons, for reports ("size", "fingerprint", ...). */
const char *hs_reject_name(int reason);
/* "WHO rejected N packet(s) size=.. fingerprint=.." (the reasons that occurred), no newline; returns N. */
uint64_t hs_print_rejects(FILE *f, const char *who, const uint64_t *rej);

/* "PREFIX<i>" (e.g. "ADSE_OUT_3") -> i in [0, n), -1 for any other channel name. */
int hs_chan_index(const char *channel, const char *prefix, int n);

/* Encoded size of a fixed-size LCM type (the same for every value). */
#define HS_LCM_SIZE(type) type##_encoded_size(&(const type){0})

/* Check an LCM packet of a fixed-size type: 0, HS_REJ_SIZE or HS_REJ_FINGERPRINT. */
int hs_lcm_check(const void *data, size_t len, int64_t hash, int size);

typedef struct {
    int id, n_agents;
    adse_params_t prm;
    adse_agent_t agent;
    uint64_t digest;       /* hs_agent_digest of its params and config */
    adse_agent_input_t in; /* persists between ticks, as the world's does */
    adse_agent_output_t out;
    int64_t run_id;
    int64_t next_tick; /* the tick it expects (0 first) */
    bool have_reply;
    adse_tick_output reply; /* the last reply, for a world that asks again */
    uint64_t rej[HS_NODE_N_REJECT];
    uint64_t n_resent;       /* inputs of the last tick again: answered from the cached reply */
    hs_auth_t *auth;         /* the envelope check of its inputs (NULL or off: unsigned) */
    char in_ch[24];          /* its input channel, ADSE_IN_<id> (the tag covers it) */
    hs_clocks_t clocks;      /* the agents' own clocks (for the message-age statistics) */
    const hs_scenario_t *sc; /* kept (outlives the node): its link.reboots reset the agent */
} hs_node_t;

/* Agent id of scenario sc (caller-allocated node; ~8 KiB). -1 with a message on a bad config. */
int hs_node_init(hs_node_t *n, const hs_scenario_t *sc, int id, int64_t run_id, char *err, size_t errlen);

typedef enum {
    HS_NODE_IGNORED = 0, /* rejected, counted; nothing to send */
    HS_NODE_STEPPED = 1, /* the next tick was stepped: *reply is new */
    HS_NODE_RESENT = 2,  /* the last tick again: *reply is the cached one */
    HS_NODE_REFUSED = 3, /* the next tick's values were rejected by adse_agent_step: *reply carries the status */
    HS_NODE_DOWN = 4     /* a tick it is down for (link.reboots): its input kept, not stepped, nothing to send */
} hs_node_result_t;

/* Is the agent down at tick (link.reboots: the world sends it no input, it is not stepped)? */
bool hs_node_down(const hs_node_t *n, int64_t tick);
/* Has it stepped every tick up to last_tick that it is not down for? */
bool hs_node_caught_up(const hs_node_t *n, int64_t last_tick);

/* One packet received on ADSE_IN_<id> (verified first when n->auth is on). A tick after a run of
 * ticks it was down for is taken as the next one; the first tick after a reboot re-initialises
 * the agent from its configuration, as the in-process runner does. */
hs_node_result_t hs_node_input(hs_node_t *n, const void *data, size_t len, adse_tick_output *reply);

#endif /* HS_NODE_H */
