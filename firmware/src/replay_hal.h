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

#endif /* ADSE_REPLAY_HAL_H */
