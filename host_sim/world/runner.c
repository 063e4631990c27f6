/*
 * runner.c - the hooks that do nothing, for runners and truth sources without
 * work at that point of the tick (see runner.h).
 */
#include "runner.h"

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
