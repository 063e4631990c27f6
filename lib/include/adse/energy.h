/*
 * adse/energy.h - innovation energy E_ij (10): moving average of |xi|^2 over
 * a sliding window of length T.
 *
 * The window is exact at block granularity: |xi|^2 dt is integrated into
 * blocks of T/ADSE_ENERGY_BLOCKS, kept in a ring; the window sum is
 * recomputed from the ring every time a block closes, so rounding never
 * accumulates (no drift over hours). Integer microsecond bookkeeping.
 * Before a full window has elapsed, E averages over the elapsed time.
 * Cost: O(1) per push, O(ADSE_ENERGY_BLOCKS) when a block closes.
 */
#ifndef ADSE_ENERGY_H
#define ADSE_ENERGY_H

#include "adse/config.h"
#include "adse/status.h"

#define ADSE_ENERGY_BLOCKS 50

typedef struct {
    adse_real_t block[ADSE_ENERGY_BLOCKS]; /* integral of |xi|^2 over each closed block [s] */
    adse_real_t window_sum;                /* sum of the closed blocks, recomputed from the ring */
    adse_real_t open_acc;                  /* integral over the block being filled */
    int64_t open_us;                       /* duration of the block being filled */
    int64_t block_us;                      /* block length = window_us / ADSE_ENERGY_BLOCKS */
    uint16_t head;                         /* next ring slot to overwrite */
    uint16_t n_closed;                     /* closed blocks in the ring (<= ADSE_ENERGY_BLOCKS) */
} adse_energy_t;

/* window_us must be a positive multiple of ADSE_ENERGY_BLOCKS; else ADSE_E_PARAM. */
adse_status_t adse_energy_init(adse_energy_t *e, int64_t window_us);

/* Add |xi|^2 held over dt_us (> 0, finite xi2 >= 0; caller validates). */
void adse_energy_push(adse_energy_t *e, adse_real_t xi2, int64_t dt_us);

/* E over the window (or the elapsed time before the window is full); 0 before any push. */
adse_real_t adse_energy_value(const adse_energy_t *e);

#endif /* ADSE_ENERGY_H */
