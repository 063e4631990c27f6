/*
 * runner_inproc.h - the agent runner that steps the team inside host_sim
 * (runner.h): per agent, the messages due are judged (hs_rx_filter, as an
 * agent process does) and adse_agent_step runs, in id order.
 */
#ifndef HS_RUNNER_INPROC_H
#define HS_RUNNER_INPROC_H

#include "clock.h"

#include "runner.h"

/* r: caller-owned storage for the runner's state, valid for the run. */
typedef struct {
    hs_team_t *team;
    hs_clocks_t clocks; /* the agents' own clocks (for the message-age statistics) */
} hs_inproc_t;

hs_runner_t hs_inproc_runner(hs_inproc_t *r);

#endif /* HS_RUNNER_INPROC_H */
