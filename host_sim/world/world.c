/*
 * world.c - the host_sim scheduler (see world.h): the tick loop over the two
 * seams of runner.h, with no knowledge of which runner or truth source it has.
 */
#include "world.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "adse/agent.h"
#include "agents.h"
#include "lcm_conv.h"
#include "metrics.h"
#include "traj.h"

typedef struct {
    hs_team_t team;
    hs_tick_t io;
    hs_metrics_t metrics;
} world_t;

/* Every agent's configuration, digest and initial state. */
static int build_team(hs_team_t *t, const hs_scenario_t *sc, char *err, size_t errlen)
{
    int i;
    t->sc = sc;
    t->n = sc->n_agents;
    for (i = 0; i < t->n; ++i) {
        adse_agent_config_t cfg;
        adse_status_t st;
        hs_agent_config(sc, i, &cfg);
        t->digest[i] = hs_agent_digest(&sc->params, &cfg);
        st = adse_agent_init(&t->agent[i], &sc->params, &cfg);
        if (st != ADSE_OK) {
            snprintf(err, errlen, "scenario %s: agent %d: adse_agent_init: %s", sc->name, i, adse_status_str(st));
            return -1;
        }
    }
    return 0;
}

/* res's message counters += st (every runner's message intake counts alike) */
static void add_rx_stats(hs_result_t *res, const hs_rx_stats_t *st)
{
    hs_rx_stats_t acc;
    acc.n_delivered = res->n_msgs_delivered;
    acc.n_rejected = res->n_msgs_rejected;
    acc.age_min_us = res->msg_age_min_us;
    acc.age_max_us = res->msg_age_max_us;
    hs_rx_stats_add(&acc, st);
    res->n_msgs_delivered = acc.n_delivered;
    res->n_msgs_rejected = acc.n_rejected;
    res->msg_age_min_us = acc.age_min_us;
    res->msg_age_max_us = acc.age_max_us;
}

/* The steps' outcome: a rejected input or a non-finite output stops the run, in every runner at the same tick. */
static int check_steps(const hs_tick_t *io, hs_result_t *res, char *err, size_t errlen)
{
    int i;
    for (i = 0; i < io->n; ++i) add_rx_stats(res, &io->rx_st[i]);
    for (i = 0; i < io->n; ++i) {
        const char *why = NULL;
        if (io->status[i] < 0) {
            snprintf(err, errlen, "t = %.3f s: agent %d rejected its input: %s", (double)io->t_us * 1e-6, i,
                     adse_status_str(io->status[i]));
            return -1;
        }
        if (hs_output_finite(&io->out[i], &why) != 0) {
            snprintf(err, errlen, "t = %.3f s: agent %d's output: %s (adse_agent_step promises finite state)",
                     (double)io->t_us * 1e-6, i, why);
            return -1;
        }
        if (io->status[i] > 0) res->n_warn_ticks++;
        if (io->status[i] == ADSE_W_STALE) res->n_stale_ticks++;
    }
    return 0;
}

/* One tick k, steps 1-7 of world.h. */
static int run_tick(world_t *w, const hs_run_opts_t *opt, int64_t k, hs_result_t *res, char *err, size_t errlen)
{
    hs_tick_t *io = &w->io;
    const hs_runner_t *rn = opt->runner;
    const hs_truth_src_t *tr = opt->truth;
    io->k = k;
    io->t_us = k * w->team.sc->tick_us;
    io->frame = io->t_us % w->team.sc->frame_us == 0;
    if (tr->sense(tr->self, io, err, errlen) != 0) return -1;
    if (io->frame) res->n_frames++;
    res->n_outliers_injected += (unsigned long long)io->n_outliers;
    if (rn->step(rn->self, io, err, errlen) != 0 || check_steps(io, res, err, errlen) != 0) return -1;
    if (tr->act(tr->self, io, err, errlen) != 0 || rn->end_tick(rn->self, io, err, errlen) != 0) return -1;
    hs_metrics_tick(&w->metrics, io, tr->n_ticks, opt->csv, res);
    if (opt->traj != NULL && (k % w->team.sc->log_every == 0 || k == tr->n_ticks)) hs_traj_row(opt->traj, io);
    return 0;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run_loop(world_t *w, const hs_run_opts_t *opt, hs_result_t *res, char *err, size_t errlen)
{
    const int64_t n_ticks = opt->truth->n_ticks;
    const double t0 = wall_now();
    int64_t k;
    for (k = 0; k <= n_ticks; ++k) {
        if (opt->stop != NULL && *opt->stop) {
            snprintf(err, errlen, "interrupted at t = %.3f s", (double)k * (double)w->team.sc->tick_us * 1e-6);
            return -1;
        }
        if (opt->progress != NULL && k % HS_PROGRESS_TICKS == 0) opt->progress(opt->progress_ctx, k, n_ticks);
        if (run_tick(w, opt, k, res, err, errlen) != 0) return -1;
        if (k == n_ticks) break;
        if (opt->truth->advance(opt->truth->self, &w->io, err, errlen) != 0) return -1;
    }
    res->wall_s = wall_now() - t0;
    res->sim_s = (double)n_ticks * (double)w->team.sc->tick_us * 1e-6;
    res->rtf = res->wall_s > 0.0 ? res->sim_s / res->wall_s : 0.0;
    res->n_msgs_sent = w->io.link.sent;
    res->n_msgs_lost = w->io.link.lost;
    res->n_msgs_duplicated = w->io.link.duplicated;
    res->link = w->io.link;
    hs_metrics_finish(&w->metrics, &w->io, n_ticks, res);
    res->rhs_evals = 0;
    return 0;
}

int hs_world_run(const hs_scenario_t *sc, const hs_run_opts_t *opt, hs_result_t *res, char *err, size_t errlen)
{
    world_t *w = calloc(1, sizeof *w);
    int rc = -1;
    memset(res, 0, sizeof *res);
    if (w == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    w->io.n = sc->n_agents;
    if (build_team(&w->team, sc, err, errlen) == 0 &&
        opt->runner->start(opt->runner->self, &w->team, opt->truth->n_ticks, err, errlen) == 0 &&
        hs_metrics_init(&w->metrics, sc, opt->csv, res, err, errlen) == 0) {
        if (opt->traj != NULL) hs_traj_header(opt->traj, sc->n_agents);
        rc = run_loop(w, opt, res, err, errlen);
    }
    hs_metrics_free(&w->metrics);
    free(w);
    return rc;
}
