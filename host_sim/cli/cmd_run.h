/*
 * cmd_run.h - `host_sim run` (and adse_replay, which is a run over a log):
 * what the command takes, its option table, and the command itself.
 *
 * Exit codes: 0 success, 1 the run failed (integration, agent rejected input,
 * transport), 2 bad usage or input (flags, scenario, an output path, a folder
 * another run holds), 130 / 143 interrupted by SIGINT / SIGTERM. Outputs are
 * checked and created as temporary files before the run (run_out.h) and
 * renamed into place only when complete: a failed or interrupted run leaves
 * nothing behind.
 */
#ifndef HS_CMD_RUN_H
#define HS_CMD_RUN_H

#include <stdbool.h>
#include "opts.h"

typedef struct {
    const char *prog; /* in messages: "host_sim", "adse_replay" */
    const char *who;  /* in usage messages: "host_sim run", "adse_replay" */
    const char *name, *file, *out;
    unsigned long long seed, rec, global_every;
    bool have_seed, have_rec, have_global_every;
    double duration;       /* 0: the scenario's */
    const char *transport; /* "inproc" or "lcm" */
    const char *lcm_url, *lcm_log, *agent_bin, *replay_log;
    const char *key_file;            /* the team key (--key-file), NULL: unsigned LCM packets */
    unsigned long long log_warn_mib; /* warn before an --lcm-log projected over this [MiB] (0: never) */
    bool spawn_flag, wait_flag;
    double agent_timeout;
    bool quiet;        /* no progress line */
    double progress_s; /* --progress S, 0: the defaults (run_watch.h) */
} hs_run_args_t;

/* The defaults (prog and who as given). */
void hs_run_args_default(hs_run_args_t *a, const char *prog, const char *who);

/* `host_sim run ARGS...` (argv without the program and command names) into *a: HS_OPTS_OK or HS_OPTS_USAGE. */
int hs_run_parse(hs_run_args_t *a, int argc, char **argv);

/* The rows of run's table named in names (NULL-terminated), pointing into *a, into o[0..max); returns how many. */
int hs_run_rows(hs_run_args_t *a, const char *const *names, hs_opt_t *o, int max);

/* The help of host_sim (its commands and run's options, from the table). */
void hs_run_help(FILE *f);

/* Run it; returns the exit code. */
int hs_cmd_run(const hs_run_args_t *a);

#endif /* HS_CMD_RUN_H */
