/*
 * runner.h - the scheduler's two seams (world.c): who steps the agents (an
 * agent runner) and where the true states come from (a truth source).
 *
 *   agent runners:  in-process (runner_inproc.c), one process per agent over
 *                   LCM (lcm/transport.c), offline over a recorded LCM log
 *                   (lcm/replay.c)
 *   truth sources:  the simulated fleet with its sensors and bus (live.c),
 *                   or the recorded log (lcm/replay.c)
 *
 * Per tick the scheduler calls, in this order: truth.sense, runner.step,
 * truth.act, runner.end_tick, (metrics), truth.advance. Every hook returns 0,
 * or -1 with a message in err. Both are created by the caller of
 * hs_world_run and closed by it (close: once, after the run).
 */
#ifndef HS_RUNNER_H
#define HS_RUNNER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "adse/agent.h"
#include "adse_msg_lcm.h"
#include "link.h"
#include "rx.h"
#include "scenario.h"

/* True state of every vehicle at the tick (world frame W; R_w_b row-major). */
typedef struct {
    double p_w[ADSE_MAX_AGENTS][3], v_w[ADSE_MAX_AGENTS][3], R_w_b[ADSE_MAX_AGENTS][9], psi[ADSE_MAX_AGENTS];
} hs_truth_t;

/* Everything one tick exchanges between the seams; persists from tick to tick. */
typedef struct {
    int n;
    int64_t k, t_us;
    bool frame;     /* a camera frame is due at t_us */
    int n_outliers; /* detections the simulated camera replaced by random directions this tick (live only) */
    hs_truth_t truth;
    hs_link_counts_t link; /* the link model's counters of the run so far (link.h) */
    adse_agent_input_t in[ADSE_MAX_AGENTS];
    /* the wire messages due to each agent this tick, in delivery order */
    uint8_t rx[ADSE_MAX_AGENTS][HS_RX_MAX][ADSE_MSG_WIRE_SIZE];
    uint16_t rx_len[ADSE_MAX_AGENTS][HS_RX_MAX]; /* their lengths: a whole message, or a frame */
    int n_rx[ADSE_MAX_AGENTS];
    adse_agent_output_t out[ADSE_MAX_AGENTS];
    hs_rx_stats_t rx_st[ADSE_MAX_AGENTS];
    adse_status_t status[ADSE_MAX_AGENTS];
} hs_tick_t;

/* The team as the world builds it from the scenario (every runner starts from it). */
typedef struct {
    const hs_scenario_t *sc;
    int n;
    adse_agent_t agent[ADSE_MAX_AGENTS]; /* initialised (adse_agent_init) */
    uint64_t digest[ADSE_MAX_AGENTS];    /* hs_agent_digest per agent */
} hs_team_t;

typedef struct {
    void *self;
    /* before the first tick; the team outlives the run */
    int (*start)(void *self, hs_team_t *team, int64_t n_ticks, char *err, size_t errlen);
    /* every agent's step of tick io->k from io->in and io->rx: io->out, io->status, io->rx_st
     * (a replay also replaces io->in with the logged inputs) */
    int (*step)(void *self, hs_tick_t *io, char *err, size_t errlen);
    /* after the world's side of the tick (truth and link counters final) */
    int (*end_tick)(void *self, const hs_tick_t *io, char *err, size_t errlen);
    /* ok: the run succeeded. Reports what was rejected to report (NULL: nothing). */
    int (*close)(void *self, bool ok, FILE *report, char *err, size_t errlen);
} hs_runner_t;

typedef struct {
    void *self;
    int64_t n_ticks; /* the run is ticks 0..n_ticks */
    /* before the step: io->truth, and (live) the sensor inputs and messages due at io->t_us */
    int (*sense)(void *self, hs_tick_t *io, char *err, size_t errlen);
    /* after the step: (live) the agents' messages onto the bus, their commands to the vehicles;
     * (log) the logged truth and link counters */
    int (*act)(void *self, hs_tick_t *io, char *err, size_t errlen);
    /* to t_us + tick */
    int (*advance)(void *self, const hs_tick_t *io, char *err, size_t errlen);
    int (*close)(void *self, bool ok, char *err, size_t errlen);
} hs_truth_src_t;

/* An agent down for a reboot (link.reboots) at this tick, in every runner (in-process, the LCM
 * world, adse_replay): not stepped, status ADSE_OK, no messages taken (*st zero); the autopilot
 * holds the vehicle (zero velocity and yaw-rate setpoints), the last output's estimate and
 * telemetry stay as they were. */
void hs_runner_hold_down(adse_agent_output_t *out, hs_rx_stats_t *st, adse_status_t *status);

/* Hooks that do nothing and return 0 (runner.c); advance can be hs_runner_nop_end_tick. */
int hs_runner_nop_start(void *self, hs_team_t *team, int64_t n_ticks, char *err, size_t errlen);
int hs_runner_nop_end_tick(void *self, const hs_tick_t *io, char *err, size_t errlen);
int hs_runner_nop_close(void *self, bool ok, FILE *report, char *err, size_t errlen);
int hs_truth_nop_sense(void *self, hs_tick_t *io, char *err, size_t errlen);
int hs_truth_nop_close(void *self, bool ok, char *err, size_t errlen);

#endif /* HS_RUNNER_H */
