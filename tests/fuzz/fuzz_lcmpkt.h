/*
 * fuzz_lcmpkt.h - the parts of the lcmpkt fuzz target (fuzz_lcmpkt.c: the
 * agent side and the entry point; lcmpkt_world.c: the world side;
 * lcmpkt_util.c: the fixture and the packet pipeline both share).
 */
#ifndef ADSE_FUZZ_LCMPKT_H
#define ADSE_FUZZ_LCMPKT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fuzz_src.h"
#include "lcm_auth.h"
#include "node.h"
#include "scenario.h"
#include "adse_msg_lcm.h"
#include "adse_tick_output.h"

#define RUN INT64_C(0x0123456789abcdef) /* the run id of every fuzzed run */
#define MAX_PKTS 48                     /* packets per input at the most */
#define PKT_CAP 8192                    /* an LCM payload (tick_input: 3,722 bytes) */
#define SEQ0 1000u                      /* every signer's first sequence - 1 */
#define N_SCEN 4                        /* paper-1..4 */

extern const uint8_t fz_key[ADSE_AUTH_KEY_SIZE]; /* the team key of the signed runs */

typedef struct {
    bool loaded;
    hs_scenario_t sc[N_SCEN];
    adse_tick_output reply[N_SCEN][ADSE_MAX_AGENTS];          /* agent i's reply to a plausible tick-0 input */
    uint8_t msg[N_SCEN][ADSE_MAX_AGENTS][ADSE_MSG_WIRE_SIZE]; /* its message of that tick, wire bytes */
    uint64_t digest[N_SCEN][ADSE_MAX_AGENTS];                 /* its configuration digest */
} fixture_t;

/* The built-in scenarios and their agents' genuine tick-0 replies (aborts if one does not step). */
void fixture_load(fixture_t *fx);

/* Signers of the team key, one per sender id, and the previous packet sealed (for replays). */
typedef struct {
    adse_auth_signer_t good[ADSE_AUTH_MAX_SENDERS];
    uint8_t last[PKT_CAP + ADSE_AUTH_OVERHEAD];
    size_t last_len;
} sealer_t;
void sealer_init(sealer_t *z, uint8_t key_id);

/* n bytes of the source into out (zeros once it is exhausted); returns n. */
size_t take(src_t *s, uint8_t *out, size_t n);
/* Usually nothing; else a few bytes of b[0..len) flipped, or b cut or extended (<= cap): the new length. */
size_t mutate(src_t *s, uint8_t *b, size_t len, size_t cap);
/*
 * The packet sender `self` publishes on ch for payload p[0..len), into out
 * (PKT_CAP + ADSE_AUTH_OVERHEAD): usually signed with the team key; else
 * unsigned, signed with another key (same key id), another key id, another
 * sender's signer or for another channel, or the previous packet again.
 */
size_t seal(src_t *s, sealer_t *z, int self, const char *ch, const uint8_t *p, size_t len, uint8_t *out);

/* 0: now[] == was[]; k > 0: only now[k] moved, by +1; -1 otherwise (two moved, one went down, [0] moved). */
int one_more(const uint64_t *now, const uint64_t *was, int n);

/* "stepped", "resent", "refused", "ignored (REASON)" for the trace. */
const char *node_result_name(hs_node_result_t r, const uint64_t *rej, const uint64_t *rej_before);

/* The world side of the target (lcmpkt_world.c): idle = no tick in flight. */
void world_side(const fixture_t *fx, src_t *s, int si, int sign, int idle, int trace);

#endif /* ADSE_FUZZ_LCMPKT_H */
