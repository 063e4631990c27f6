/*
 * agent_proc.h - one agent as its own process on LCM (adse_agent; its
 * command line is cli/agent_main.c).
 *
 * Waits for a world's HELLO on ADSE_CTRL (the given run, or the first one),
 * answers READY on ADSE_STATUS_<I>, then for every input on ADSE_IN_<I> runs
 * the agent's tick (node.c) and publishes its reply on ADSE_OUT_<I>; after the
 * world's STOP it reports DONE with its rejection counts and returns.
 * Protocol: host_sim/README.md, "LCM channels".
 */
#ifndef HS_AGENT_PROC_H
#define HS_AGENT_PROC_H

#include <stdint.h>
#include "scenario.h"

typedef struct {
    const char *url;    /* LCM URL */
    int id;             /* this agent's id in the scenario */
    int64_t run_id;     /* join only this run, -1: the first HELLO seen */
    double wait_s;      /* give up if no world says HELLO within this */
    double idle_s;      /* give up if a joined world is silent for this long */
    const uint8_t *key; /* the team key (lcm_auth.h), NULL: unsigned packets */
} hs_agent_proc_opts_t;

/*
 * Agent o->id of sc until the run ends. Returns the exit code: 0 the run
 * ended, 1 it failed (world aborted or went silent, LCM error), 2 bad input
 * (an agent id the scenario does not have, a world with another configuration).
 */
int hs_agent_proc_run(const hs_scenario_t *sc, const hs_agent_proc_opts_t *o);

#endif /* HS_AGENT_PROC_H */
