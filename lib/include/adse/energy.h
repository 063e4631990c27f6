/*
 * adse/energy.h - innovation energy E_ij (10): moving average of |xi|^2 over
 * a sliding window of length T.
 *
 * The window is exact at block granularity: |xi|^2 dt is integrated into
 * blocks of T/ADSE_ENERGY_BLOCKS, kept in a ring; the window sum is
 * recomputed from the ring every time a block closes, so rounding never
 * accumulates (no drift over hours). Integer microsecond bookkeeping.
 *
 * Precisely, with block_us = T/ADSE_ENERGY_BLOCKS, n_closed closed blocks in
 * the ring and an open block covering open_us (0 <= open_us < block_us):
 *
 *   E = (sum of the closed blocks + integral over the open block)
 *       / (n_closed * block_us + open_us)
 *
 * i.e. the mean of |xi|^2 over the covered duration. Once the ring is full
 * that is the last T plus the partial open block (between T and T + block_us;
 * exactly T whenever a block has just closed). Before that, it is the mean
 * over all the time pushed so far. A push may straddle block boundaries
 * (split exactly at the boundary). A non-finite |xi|^2 that slips past the
 * assertion leaves E after one window, since the sum is rebuilt from the ring.
 * Cost: O(1) per push, O(ADSE_ENERGY_BLOCKS) when a push closes a block
 * (a push longer than T writes at most ADSE_ENERGY_BLOCKS blocks).
 */
#ifndef ADSE_ENERGY_H
#define ADSE_ENERGY_H

#include "adse/config.h"
#include "adse/status.h"

#define ADSE_ENERGY_BLOCKS 50
/* Excitation an edge's observer needs before its E means anything (agent_edges.c): int sqrt(alpha lambda) dt. */
#define ADSE_ENERGY_SETTLE ADSE_R(5.0)
/* Longest window (1000 s): keeps every duration, T + one block included, below 2^31 us. */
#define ADSE_ENERGY_WINDOW_MAX_US INT64_C(1000000000)

typedef struct {
    adse_real_t block[ADSE_ENERGY_BLOCKS]; /* integral of |xi|^2 over each closed block [s] */
    adse_real_t window_sum;                /* sum of the closed blocks, recomputed from the ring */
    adse_real_t open_acc;                  /* integral over the block being filled */
    int64_t open_us;                       /* duration of the block being filled */
    int64_t block_us;                      /* block length = window_us / ADSE_ENERGY_BLOCKS */
    uint16_t head;                         /* next ring slot to overwrite */
    uint16_t n_closed;                     /* closed blocks in the ring (<= ADSE_ENERGY_BLOCKS) */
} adse_energy_t;

/* window_us must be a multiple of ADSE_ENERGY_BLOCKS in (0, ADSE_ENERGY_WINDOW_MAX_US]; else ADSE_E_PARAM. */
adse_status_t adse_energy_init(adse_energy_t *e, int64_t window_us);

/* Add |xi|^2 held over dt_us (> 0, finite xi2 >= 0; caller validates, ADSE_ASSERTed). */
void adse_energy_push(adse_energy_t *e, adse_real_t xi2, int64_t dt_us);

/* E as defined above [same unit as xi2]; 0 before any push. */
adse_real_t adse_energy_value(const adse_energy_t *e);

#endif /* ADSE_ENERGY_H */
