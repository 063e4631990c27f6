/*
 * replay.h - the agents offline over a recorded LCM log (adse_replay).
 *
 * The log of an LCM run (host_sim run --transport lcm --lcm-log FILE) holds
 * every agent's input of every tick (ADSE_IN_<i>) and the world's true state
 * (ADSE_WORLD). The replay feeds every logged input, in log order, to the
 * same per-agent code the agent processes run (node.c): hostile or repeated
 * packets in the log are rejected exactly as they were live, and the agents
 * step on exactly the inputs they stepped on live. The world (world.c) then
 * computes the same metrics and timeseries as the live run.
 */
#ifndef HS_REPLAY_H
#define HS_REPLAY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "adse/agent.h"
#include "runner.h"
#include "rx.h"
#include "scenario.h"

typedef struct hs_replay hs_replay_t;

/*
 * Open the log and read its run's HELLO (ADSE_CTRL): team size, ticks, and the
 * configuration digest of every agent, which must match sc's (same scenario
 * and seed). NULL with a message naming the file on error.
 */
/* key: the run's team key (16 bytes, lcm_auth.h) for a signed log, NULL for an unsigned one. */
hs_replay_t *hs_replay_open(const char *path, const hs_scenario_t *sc, const uint8_t *key, char *err, size_t errlen);
int64_t hs_replay_n_ticks(const hs_replay_t *r);

/* Read on until every agent has stepped tick k: its input, output, message stats and status. */
int hs_replay_tick(hs_replay_t *r, int64_t k, adse_agent_input_t *in, adse_agent_output_t *out, hs_rx_stats_t *st,
                   adse_status_t *status, char *err, size_t errlen);

/* Read on to the world's state of tick k (after hs_replay_tick(k)) and its link counters. */
int hs_replay_state(hs_replay_t *r, int64_t k, double (*p_w)[3], double (*v_w)[3], double (*R_w_b)[9], double *psi,
                    hs_link_counts_t *link, char *err, size_t errlen);

/* Print what was rejected (per agent) to report (NULL: nothing) and free r. */
void hs_replay_close(hs_replay_t *r, FILE *report);

/*
 * r as the world's agent runner (the logged inputs, stepped again; its close
 * is hs_replay_close) and as its truth source (the logged true states and link
 * counters; its close does nothing).
 */
hs_runner_t hs_replay_runner(hs_replay_t *r);
hs_truth_src_t hs_replay_truth(hs_replay_t *r);

#endif /* HS_REPLAY_H */
