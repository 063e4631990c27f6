/*
 * runner_inproc.c - the team stepped in-process (see runner_inproc.h).
 */
#include "runner_inproc.h"

#include <stdio.h>
#include <string.h>

#include "agents.h"
#include "link.h"

static int inproc_start(void *self, hs_team_t *team, int64_t n_ticks, char *err, size_t errlen)
{
    hs_inproc_t *r = self;
    (void)n_ticks;
    (void)err;
    (void)errlen;
    r->team = team;
    hs_clocks_init(&r->clocks, team->sc);
    return 0;
}

/* A reboot's end (link.reboots): agent i starts again from its configuration, as at t = 0. */
static int reboot(hs_team_t *team, int i, int64_t t_us, char *err, size_t errlen)
{
    adse_agent_config_t cfg;
    adse_status_t st;
    hs_agent_config(team->sc, i, &cfg);
    st = adse_agent_init(&team->agent[i], &team->sc->params, &cfg);
    if (st != ADSE_OK) {
        snprintf(err, errlen, "t = %.3f s: agent %d's reboot: adse_agent_init: %s", (double)t_us * 1e-6, i,
                 adse_status_str(st));
        return -1;
    }
    return 0;
}

static int inproc_step(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    hs_inproc_t *r = self;
    const hs_scenario_t *sc = r->team->sc;
    const adse_params_t *prm = &sc->params;
    const int n = io->n; /* io's own fields are written below, not its count */
    bool down[ADSE_MAX_AGENTS];
    int i;
    for (i = 0; i < n; ++i) {
        memset(&io->rx_st[i], 0, sizeof io->rx_st[i]);
        down[i] = hs_link_down(&sc->link, i, io->t_us);
        if (down[i]) continue;
        if (hs_link_reboot_due(&sc->link, i, io->t_us, sc->tick_us) && reboot(r->team, i, io->t_us, err, errlen) != 0)
            return -1;
        hs_rx_filter(&r->team->agent[i], prm, io->in[i].t_us, (const uint8_t(*)[ADSE_MSG_WIRE_SIZE])io->rx[i],
                     io->rx_len[i], io->n_rx[i], &io->in[i], &io->rx_st[i], &r->clocks, i, io->t_us);
    }
    for (i = 0; i < n; ++i) {
        if (!down[i]) {
            io->status[i] = adse_agent_step(&r->team->agent[i], prm, &io->in[i], &io->out[i]);
            continue;
        }
        hs_runner_hold_down(&io->out[i], &io->rx_st[i], &io->status[i]);
    }
    return 0;
}

hs_runner_t hs_inproc_runner(hs_inproc_t *r)
{
    memset(r, 0, sizeof *r);
    return (hs_runner_t){r, inproc_start, inproc_step, hs_runner_nop_end_tick, hs_runner_nop_close};
}
