/*
 * supervise.h - the agent processes of an LCM run (host_sim run --transport
 * lcm --spawn-agents): started as children of host_sim (adse_agent --parent,
 * so none outlives it), watched while the run goes, reaped or killed at its end.
 */
#ifndef HS_SUPERVISE_H
#define HS_SUPERVISE_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "adse/agent.h"

typedef struct {
    int n; /* agents 0..n-1 */
    char agent_bin[PATH_MAX];
    const char *const *agent_args; /* how the children select the scenario, NULL-terminated */
    pid_t pid[ADSE_MAX_AGENTS];    /* children (0: none / reaped) */
    int child_status[ADSE_MAX_AGENTS];
} hs_procs_t;

/* agent_bin NULL: adse_agent next to the running program. -1 with a message when it cannot be located. */
int hs_procs_init(hs_procs_t *p, const char *agent_bin, const char *const *agent_args, char *err, size_t errlen);

/* Start agent i of run run_id on url. */
int hs_procs_spawn(hs_procs_t *p, int i, const char *url, int64_t run_id, char *err, size_t errlen);

/* Children that exited: reaped, and an error for the first one (all running: 0). */
int hs_procs_check(hs_procs_t *p, char *err, size_t errlen);

/* 1 when child i has exited (reaped; its wait status in *status), else 0. */
int hs_procs_exited(hs_procs_t *p, int i, int *status);

/* No child left. */
bool hs_procs_gone(const hs_procs_t *p);

/* SIGTERM, then SIGKILL after grace_s, to the children left; all reaped on return. */
void hs_procs_kill(hs_procs_t *p, double grace_s);

#endif /* HS_SUPERVISE_H */
