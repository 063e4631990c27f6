/* energy.c - innovation energy (10) over a sliding window of blocks. */
#include "adse/energy.h"

#include <string.h>

adse_status_t adse_energy_init(adse_energy_t *e, int64_t window_us)
{
    ADSE_ASSERT(e != NULL);
    if (window_us <= 0 || window_us > ADSE_ENERGY_WINDOW_MAX_US || window_us % ADSE_ENERGY_BLOCKS != 0)
        return ADSE_E_PARAM;
    memset(e, 0, sizeof *e);
    e->block_us = window_us / ADSE_ENERGY_BLOCKS;
    return ADSE_OK;
}

/* Microseconds to seconds. Every duration here is below 2^31 (init bounds the
 * window), so the conversion goes through int32: one VCVT on the M4F instead
 * of a software int64-to-float call. */
static adse_real_t us_to_s(int64_t us) { return (adse_real_t)(int32_t)us * ADSE_R(1e-6); }

/* Move the open block into the ring (overwriting the oldest when full). */
static void close_block(adse_energy_t *e)
{
    e->block[e->head] = e->open_acc;
    e->head = (uint16_t)((e->head + 1u) % ADSE_ENERGY_BLOCKS);
    if (e->n_closed < ADSE_ENERGY_BLOCKS) ++e->n_closed;
    e->open_acc = ADSE_R(0.0);
    e->open_us = 0;
}

void adse_energy_push(adse_energy_t *e, adse_real_t xi2, int64_t dt_us)
{
    int64_t full;
    int64_t take;
    bool closed = false;
    ADSE_ASSERT(e != NULL && e->block_us > 0);
    ADSE_ASSERT(dt_us > 0 && xi2 >= ADSE_R(0.0));

    /* (10): integral of |xi|^2 over time, with |xi|^2 held over dt. A push may
     * straddle block boundaries; the part up to the boundary closes the block. */
    take = e->block_us - e->open_us;
    if (dt_us < take) take = dt_us;
    e->open_acc += xi2 * us_to_s(take);
    e->open_us += take;
    dt_us -= take;
    if (e->open_us == e->block_us) {
        close_block(e);
        closed = true;
    }

    /* Whole blocks inside this push (rare: dt > block): more than a window of
     * them only overwrites the ring again, so at most ADSE_ENERGY_BLOCKS are
     * written (bounded cost whatever dt is). The 64-bit division is kept off
     * the common path. */
    if (dt_us >= e->block_us) {
        full = dt_us / e->block_us;
        dt_us -= full * e->block_us;
        if (full > ADSE_ENERGY_BLOCKS) full = ADSE_ENERGY_BLOCKS;
        while (full-- > 0) {
            e->open_acc = xi2 * us_to_s(e->block_us);
            close_block(e);
            closed = true;
        }
    }

    if (dt_us > 0) {
        e->open_acc = xi2 * us_to_s(dt_us);
        e->open_us = dt_us;
    }

    /* Recompute the window sum from the ring instead of adding the new block
     * and subtracting the evicted one: a running difference accumulates
     * rounding for ever (and keeps a NaN for ever), this sum is exact to one
     * window's rounding and forgets everything older than the window. */
    if (closed) {
        adse_real_t sum = ADSE_R(0.0);
        uint16_t k;
        for (k = 0; k < e->n_closed; ++k) sum += e->block[k];
        e->window_sum = sum;
    }
}

adse_real_t adse_energy_value(const adse_energy_t *e)
{
    int64_t covered_us;
    ADSE_ASSERT(e != NULL);
    /* (10) with the window T made of the closed blocks plus the open block:
     * the mean of |xi|^2 over the covered duration. */
    covered_us = (int64_t)e->n_closed * e->block_us + e->open_us;
    if (covered_us <= 0) return ADSE_R(0.0);
    return (e->window_sum + e->open_acc) / us_to_s(covered_us);
}
