/*
 * run_out.h - the output files of one `host_sim run` (and adse_replay), all
 * checked and created before the run starts (outfile.h: exclusive temporary
 * files, the folder's lock; cleanup.h: what a signal removes):
 *   DIR            --out, or out/NAME (the scenario's name: a safe name, scenario.c);
 *                  made when missing, a writable folder, locked for this run
 *   DIR/timeseries.csv, DIR/trajectories.csv, DIR/summary.json, and with
 *   --record-agent I DIR/replay_agent_I.adri
 *   --lcm-log FILE not a folder, in a folder that exists and is writable; a warning
 *                  on stderr when its projected size is over --lcm-log-warn MiB
 * Any failure here is exit 2, before anything runs, naming the path and why.
 */
#ifndef HS_RUN_OUT_H
#define HS_RUN_OUT_H

#include <stdbool.h>
#include <stdint.h>

#include "cmd_run.h"
#include "outfile.h"

typedef struct {
    char dir[HS_PATH_MAX];
    hs_dirlock_t lock;
    hs_outfile_t csv, traj, sum, rec, log;
    bool have_rec, have_log;
    char rec_fd[32]; /* the recording as the replay writer opens it (hs_outfile_fdpath) */
} hs_run_out_t;

/*
 * Everything above for a run of a (scenario name, n_agents agents, n_ticks ticks over duration_s).
 * 0, or HS_EXIT_USAGE with the message printed (nothing left behind but parents of DIR it made).
 */
int hs_run_out_open(hs_run_out_t *o, const hs_run_args_t *a, const char *name, int n_agents, int64_t n_ticks,
                    double duration_s);

/* The LCM log: into place (keep) or removed. 0, or -1 with the reason. */
int hs_run_out_log(hs_run_out_t *o, bool keep, char *err, size_t errlen);
/* A failed run's LCM log, kept for inspection without replacing anything: at its path when
 * nothing is there, else beside it as PATH.failed-PID (another run's log there stays whole).
 * where: the path it went to. 0, or -1 with the reason (then removed). */
int hs_run_out_log_failed(hs_run_out_t *o, char *where, size_t wn, char *err, size_t errlen);
/* The run's files: into place (ok; the summary written already) or removed; then the lock let go.
 * 0, or -1 with the reason (then none is left but those placed before the failure). */
int hs_run_out_close(hs_run_out_t *o, bool ok, char *err, size_t errlen);

#endif /* HS_RUN_OUT_H */
