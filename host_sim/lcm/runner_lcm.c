/*
 * runner_lcm.c - the LCM transport as the world's agent runner (see transport.h).
 */
#include <stdio.h>

#include "transport.h"

static int runner_start(void *self, hs_team_t *team, int64_t n_ticks, char *err, size_t errlen)
{
    return hs_lcm_world_start(self, team->n, team->digest, (double)team->sc->params.bearing_norm_tol, team->sc->tick_us,
                              n_ticks, &team->sc->link, err, errlen);
}

static int runner_step(void *self, hs_tick_t *io, char *err, size_t errlen)
{
    return hs_lcm_world_tick(self, io->k, io->in, (const uint8_t(*)[HS_RX_MAX][ADSE_MSG_WIRE_SIZE])io->rx,
                             (const uint16_t(*)[HS_RX_MAX])io->rx_len, io->n_rx, io->out, io->rx_st, io->status, err,
                             errlen);
}

static int runner_end_tick(void *self, const hs_tick_t *io, char *err, size_t errlen)
{
    const hs_truth_t *tr = &io->truth;
    if (hs_lcm_world_state(self, io->k, io->t_us, io->n, (const double(*)[3])tr->p_w, (const double(*)[3])tr->v_w,
                           (const double(*)[9])tr->R_w_b, tr->psi, &io->link) != 0) {
        snprintf(err, errlen, "LCM publish of ADSE_WORLD failed");
        return -1;
    }
    return 0;
}

static int runner_close(void *self, bool ok, FILE *report, char *err, size_t errlen)
{
    return hs_lcm_world_close(self, ok, report, err, errlen);
}

hs_runner_t hs_lcm_runner(hs_lcm_world_t *t)
{
    return (hs_runner_t){t, runner_start, runner_step, runner_end_tick, runner_close};
}
