/*
 * runner_inproc.c - the team stepped in-process (see runner_inproc.h).
 */
#include "runner_inproc.h"

#include <string.h>

static int inproc_start(void *self, hs_team_t *team, int64_t n_ticks, char *err, size_t errlen)
{
    hs_inproc_t *r = self;
    (void)n_ticks;
    (void)err;
    (void)errlen;
    r->team = team;
    hs_clocks_init(&r->clocks, team->sc->clock_offset_s, team->sc->clock_drift_ppm, team->sc->seed, team->sc->n_agents);
    return 0;
}

static int inproc_step(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    hs_inproc_t *r = self;
    const adse_params_t *prm = &r->team->sc->params;
    int i;
    (void)err;
    (void)errlen;
    for (i = 0; i < io->n; ++i) {
        memset(&io->rx_st[i], 0, sizeof io->rx_st[i]);
        hs_rx_filter(&r->team->agent[i], prm, io->in[i].t_us, (const uint8_t(*)[ADSE_MSG_WIRE_SIZE])io->rx[i],
                     io->n_rx[i], &io->in[i], &io->rx_st[i], &r->clocks, i);
    }
    for (i = 0; i < io->n; ++i) io->status[i] = adse_agent_step(&r->team->agent[i], prm, &io->in[i], &io->out[i]);
    return 0;
}

hs_runner_t hs_inproc_runner(hs_inproc_t *r)
{
    memset(r, 0, sizeof *r);
    return (hs_runner_t){r, inproc_start, inproc_step, hs_runner_nop_end_tick, hs_runner_nop_close};
}
