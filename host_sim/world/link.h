/*
 * link.h - the link model of the in-world bus (bus.h; scenario "link",
 * host_sim/README.md "Link model"), built on "a frame of N bytes sent at
 * time t by agent i", whatever the frame:
 *
 *   bandwidth  a token bucket per sending agent (bandwidth_Bps, depth
 *              bandwidth_burst_B): a frame that does not fit is dropped, not
 *              queued (a queue behind a budget below the offered rate grows
 *              without bound, and every frame in it is older than the next one);
 *              one broadcast costs its N bytes once, whatever the neighbours
 *   schedule   outages (agent i neither sends nor receives during [from, until))
 *              and reboots (agent i down during [at, up): no step, no radio, the
 *              vehicle holds; its state re-initialised at the first tick at or
 *              after up)
 *   per link   loss (independent, or Gilbert-Elliott bursts), duplication,
 *              delay = latency + jitter (uniform in [-jitter_s, +jitter_s])
 *
 * Everything is drawn from the run's seed; the functions here are pure or own
 * only the state they are given.
 */
#ifndef HS_LINK_H
#define HS_LINK_H

#include <stdbool.h>
#include <stdint.h>
#include "adse/config.h"
#include "scenario.h"

/* The link counters of a run so far, cumulative. The scalars, in the order
 * of the LCM world state's link_counts (host_sim/lcm/adse_transport.lcm):
 *   sent, lost, duplicated  per directed link (one frame to k neighbours: k sent)
 *   offered      frames the agents gave the bus (one per agent per tick)
 *   bytes_sent   bytes of the frames put on the air (once per frame, whatever its neighbours)
 *   dropped_bw   frames the sender's bandwidth budget refused (none of its links got them)
 *   silenced     frames of an agent in an outage or down for a reboot (not sent)
 *   lost_outage  link copies due to a receiver in an outage or down (not delivered)
 *   delivered    link copies handed to their receiver (before the library judges them)
 *   reordered    delivered copies sent before one already delivered on their link
 *   superseded   copies the bus dropped because more than HS_RX_MAX were due to one
 *                receiver in one tick and a newer one of the same sender was among them
 *   outages, reboots  outages begun, reboots completed (state re-initialised)
 *   max_age_us   largest age (delivery tick - send time) of a delivered copy
 */
/* clang-format off */
#define HS_LINK_SCALARS(X) \
    X(sent) \
    X(lost) \
    X(duplicated) \
    X(offered) \
    X(bytes_sent) \
    X(dropped_bw) \
    X(silenced) \
    X(lost_outage) \
    X(delivered) \
    X(reordered) \
    X(superseded) \
    X(outages) \
    X(reboots) \
    X(max_age_us)
/* clang-format on */
#define HS_LINK_N_SCALARS 14

typedef struct {
#define HS_LINK_MEMBER(name) unsigned long long name;
    HS_LINK_SCALARS(HS_LINK_MEMBER)
#undef HS_LINK_MEMBER
    /* per sender j: the largest age, over ticks and over j's neighbours that are up, of the newest
     * frame of j that reached the neighbour (how stale j looked to the team) */
    unsigned long long held_age_max_us[ADSE_MAX_AGENTS];
} hs_link_counts_t;

/* c's scalars into flat[0..HS_LINK_N_SCALARS) and back (the LCM world state). */
void hs_link_counts_pack(const hs_link_counts_t *c, int64_t *flat);
void hs_link_counts_unpack(hs_link_counts_t *c, const int64_t *flat);

/* Is agent i silent at t (an outage, or down for a reboot)? */
bool hs_link_silent(const hs_link_t *lk, int i, int64_t t_us);
/* Is agent i down for a reboot at t (not stepped)? */
bool hs_link_down(const hs_link_t *lk, int i, int64_t t_us);
/* Is t the first tick at or after the end of one of agent i's reboots (re-initialise it now)? */
bool hs_link_reboot_due(const hs_link_t *lk, int i, int64_t t_us, int64_t tick_us);
/* Does one of agent i's outages begin in the tick at t (in (t - tick, t])? */
bool hs_link_outage_begins(const hs_link_t *lk, int i, int64_t t_us, int64_t tick_us);

/* A sender's token bucket: tokens in micro-bytes (integer arithmetic, no drift). */
typedef struct {
    int64_t tokens_ubyte;
    int64_t t_last_us;
} hs_bucket_t;

/* Full at t = 0. */
void hs_bucket_init(hs_bucket_t *b);
/* May a frame of n_bytes go at t (then it is charged)? lk->bandwidth_Bps 0: always.
 * -1 when the bucket can never hold such a frame (bandwidth_burst_B < n_bytes). */
int hs_bucket_admit(hs_bucket_t *b, const hs_link_t *lk, int64_t t_us, int64_t n_bytes);

/* Gilbert-Elliott state of one directed link (bad: every frame lost). */
typedef struct {
    bool bad;
} hs_burst_t;

/* Is the frame lost, given the link's uniform draw u in (0, 1)? Independent losses (burst_loss 0):
 * u < loss. Bursts: a two-state chain stepped by u per frame, long-run loss rate `loss`, mean burst
 * length burst_loss frames; a lost frame is one in the bad state. */
bool hs_link_lost(hs_burst_t *s, const hs_link_t *lk, double u);

/* The delay of one copy from the link's jitter draw u in (0, 1): latency + (2u - 1) jitter [us]. */
int64_t hs_link_delay_us(const hs_link_t *lk, double u);

#endif /* HS_LINK_H */
