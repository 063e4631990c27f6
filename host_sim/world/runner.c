/*
 * runner.c - the hooks that do nothing, for runners and truth sources without
 * work at that point of the tick, and the down agent's rule (see runner.h).
 */
#include "runner.h"

#include <string.h>

void hs_runner_hold_down(adse_agent_output_t *out, hs_rx_stats_t *st, adse_status_t *status)
{
    memset(st, 0, sizeof *st);
    out->u_cmd_b = adse_v3_zero();
    out->w_cmd = ADSE_R(0.0);
    *status = ADSE_OK;
}

int hs_runner_nop_start(void *self, hs_team_t *team, int64_t n_ticks, char *err, size_t errlen)
{
    (void)self;
    (void)team;
    (void)n_ticks;
    (void)err;
    (void)errlen;
    return 0;
}

int hs_runner_nop_end_tick(void *self, const hs_tick_t *io, char *err, size_t errlen)
{
    (void)self;
    (void)io;
    (void)err;
    (void)errlen;
    return 0;
}

int hs_runner_nop_close(void *self, bool ok, FILE *report, char *err, size_t errlen)
{
    (void)self;
    (void)ok;
    (void)report;
    (void)err;
    (void)errlen;
    return 0;
}

int hs_truth_nop_sense(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    (void)self;
    (void)io;
    (void)err;
    (void)errlen;
    return 0;
}

int hs_truth_nop_close(void *self, bool ok, char *err, size_t errlen)
{
    (void)self;
    (void)ok;
    (void)err;
    (void)errlen;
    return 0;
}
