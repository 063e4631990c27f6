/*
 * eventlog.h - the world's LCM event log of a run (host_sim run --lcm-log):
 * what the world publishes is written when it publishes it (so the log has
 * it even if the loopback copy is dropped, in publication order); everything
 * else that arrives is written when it arrives, hostile traffic included. The
 * loopback copies of its own packets are recognised and skipped. The file
 * (lcmlog.h) ends with an integrity record, written at close.
 */
#ifndef HS_EVENTLOG_H
#define HS_EVENTLOG_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "lcmlog.h"

#define HS_EVLOG_OWN_RING 64 /* fingerprints of its last publications (their loopback copies are not logged twice) */

typedef struct {
    hs_lcmlog_writer_t w;
    bool on;     /* false: no log */
    bool failed; /* a write failed: nothing more is written */
    uint64_t own[HS_EVLOG_OWN_RING];
    unsigned n_own;
    unsigned long long n_events;
} hs_evlog_t;

/* Log to f (a stream the caller owns and closes: outfile.h); f NULL: no log. */
void hs_evlog_open(hs_evlog_t *l, FILE *f);
/* The size of the log of a run of n_agents over n_ticks ticks [bytes]: what it logs every tick
 * (the agents' inputs and outputs, the world's state), without the few control packets and any
 * inputs sent again. */
uint64_t hs_evlog_projected_bytes(int n_agents, int64_t n_ticks);
/* A packet the world is about to publish on channel. */
void hs_evlog_own(hs_evlog_t *l, const char *channel, const void *data, uint32_t len);
/* A packet that arrived (subscribe every channel to this). */
void hs_evlog_received(hs_evlog_t *l, const lcm_recv_buf_t *rb, const char *channel);
/* Write the integrity record and flush (the stream stays open): 0, or -1 when any write failed. */
int hs_evlog_close(hs_evlog_t *l);

/* Why a write failed (strerror of its errno), for the run's error message. */
const char *hs_evlog_error(const hs_evlog_t *l);

/* Wall-clock time [us since the epoch], as LCM stamps events. */
int64_t hs_utime_now(void);

#endif /* HS_EVENTLOG_H */
