/*
 * replay_hal.h - an adse_hal.h implementation that serves recorded ticks
 * (adse_replay.h) instead of sensors, shared by the QEMU board and the host
 * replay runner so that both run the same loop on the same inputs.
 *
 * Per tick the board: reads and decodes one input record, hands it over
 * with adse_replay_hal_feed, calls adse_loop_tick, then fills one output
 * record with adse_replay_out_fill and writes it.
 *
 * The record passed to adse_replay_hal_feed is borrowed (kept by pointer)
 * until the next feed: keep it alive across adse_loop_tick. Not reentrant.
 */
#ifndef ADSE_REPLAY_HAL_H
#define ADSE_REPLAY_HAL_H

#include "adse_hal.h"
#include "adse_replay.h"

void adse_replay_hal_feed(const adse_replay_in_t *rec);

/* Output record of the last tick (loop report, telemetry, loop counters). */
void adse_replay_out_fill(adse_replay_out_t *o, uint32_t index);

/* Frames the loop broadcast so far. */
uint32_t adse_replay_hal_n_sent(void);
/* Bytes handed to adse_hal_radio_send so far (the radio's load: make firmware-report's bytes/s). */
uint64_t adse_replay_hal_tx_bytes(void);
/* The longest frame handed to adse_hal_radio_send so far (envelope included). */
uint32_t adse_replay_hal_tx_max(void);

/*
 * Signing in a replay: a replay option, not a stream field. The stream holds
 * the frames as the recorded neighbours sent them (plain LCM bytes), so one
 * recording replays both ways and the stream format (and its version) does
 * not change. Call before adse_loop_init; spec:
 *   NULL or "unsigned"   no key (adse_hal_team_key false): today's replay
 *   "signed"             the HAL holds the test key (00 01 .. 0f) and boot
 *                        session 1; every recorded frame is signed as its
 *                        sender would sign it (one signer per sender id,
 *                        session 1; an undecodable frame as the first
 *                        neighbour); every frame the loop sends is verified
 *                        as a neighbour would and stripped before it is digested
 *   "signed:KIND:FROM:N" and, in records [FROM, FROM + N), KIND:
 *     tamper      one payload bit flipped after signing     (bad tag)
 *     forged      signed with another key, same key id      (bad tag)
 *     replay      every frame delivered twice, verbatim     (the copy: replayed)
 *     unsigned    the plain frame, no envelope              (unsigned)
 *     sender      signed as sender id 15, no neighbour      (unknown sender)
 *     reboot      at FROM every neighbour restarts in session 2 (accepted: N ignored)
 *     reboot-same at FROM every neighbour restarts in session 1 (replays from then on)
 * Returns 0, or -1 for a spec it does not know (the replay is then unsigned).
 */
int adse_replay_hal_auth(const char *spec);

typedef struct {
    bool on;            /* signed replay */
    uint32_t n_tx_ok;   /* frames the loop sent that verified (unsigned replay: every frame) */
    uint32_t n_tx_bad;  /* frames the loop sent that did not verify (signed replay) */
    uint64_t tx_digest; /* SipHash-2-4, zero key, over every verified (stripped) frame sent, in order */
} adse_replay_auth_stats_t;

/* The figures so far (checks the last frame sent first). */
const adse_replay_auth_stats_t *adse_replay_hal_auth_stats(void);

/* replay_auth.c's side of the HAL (replay_hal.c calls them). */
bool adse_replay_auth_on(void);
void adse_replay_auth_feed(const adse_replay_in_t *rec);
int adse_replay_auth_recv(uint8_t *buf, size_t cap);
void adse_replay_auth_sent(const uint8_t *buf, size_t len);

#endif /* ADSE_REPLAY_HAL_H */
