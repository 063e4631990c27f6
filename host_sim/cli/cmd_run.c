/*
 * cmd_run.c - `host_sim run` (see cmd_run.h): checks, the outputs, the agent
 * runner and truth source the options select (cmd_run_opts.c), and one cleanup
 * path (interrupts and progress: run_watch.h).
 */
#include "cmd_run.h"
#include "commands.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "live.h"
#include "replay.h"
#include "run_watch.h"
#include "runner_inproc.h"
#include "scenario.h"
#include "summary.h"
#include "transport.h"
#include "world.h"

#define HS_PATH_MAX 4096
#define HS_FILE_MAX (HS_PATH_MAX + 64) /* a file in the output folder */
#define HS_ERR_MAX (3 * HS_FILE_MAX)

/* ------------------------------------------------------------------ the command */

/* What one run opens; run_close closes all of it, whatever was reached. */
typedef struct {
    const hs_run_args_t *a;
    hs_scenario_t sc;
    const char *out;
    char outbuf[HS_PATH_MAX], csv_tmp[HS_FILE_MAX], csv_path[HS_FILE_MAX], sum_tmp[HS_FILE_MAX], sum_path[HS_FILE_MAX];
    char rec_tmp[HS_FILE_MAX], rec_path[HS_FILE_MAX], log_tmp[HS_FILE_MAX], seed_str[32];
    char traj_tmp[HS_FILE_MAX], traj_path[HS_FILE_MAX];
    const char *agent_args[8];
    FILE *csv, *traj;
    hs_progress_t prog;
    hs_runner_t runner;
    hs_truth_src_t truth;
    bool have_runner, have_truth, lcm;
    hs_inproc_t inproc;
    hs_result_t res;
    char err[HS_ERR_MAX];
} run_t;

static int usage_error(const run_t *r, const char *msg)
{
    fprintf(stderr, "%s: %s\n", r->a->who, msg);
    return HS_EXIT_USAGE;
}

/* The scenario and the combination of options. */
static int check_args(run_t *r)
{
    const hs_run_args_t *a = r->a;
    int rc;
    if ((a->name == NULL) == (a->file == NULL))
        return usage_error(r, "give exactly one of --scenario NAME or --scenario-file FILE");
    rc = a->name ? hs_scenario_load_builtin(&r->sc, a->name, r->err, sizeof r->err)
                 : hs_scenario_load_file(&r->sc, a->file, r->err, sizeof r->err);
    if (rc != 0) {
        fprintf(stderr, "%s: %s\n", a->prog, r->err);
        return HS_EXIT_USAGE;
    }
    if (a->have_seed) r->sc.seed = a->seed;
    if (a->have_global_every) {
        if (a->global_every < 1) return usage_error(r, "--global-every 0: expected an integer in [1, 1000000]");
        r->sc.global_every = (int)a->global_every;
    }
    r->lcm = strcmp(a->transport, "lcm") == 0;
    if (!r->lcm && (a->lcm_url || a->lcm_log || a->agent_bin || a->spawn_flag || a->wait_flag))
        return usage_error(r,
                           "--lcm-url, --lcm-log, --agent-bin, --spawn-agents and --wait-agents need --transport lcm");
    if (a->spawn_flag && a->wait_flag) return usage_error(r, "give at most one of --spawn-agents and --wait-agents");
    if (a->replay_log != NULL && (r->lcm || a->have_rec || a->duration > 0.0))
        return usage_error(
            r, "a replay takes its transport and duration from the log (no --transport, --duration, --record-agent)");
    if (a->have_rec && (int)a->rec >= r->sc.n_agents) {
        fprintf(stderr, "%s: --record-agent %llu: the scenario has agents 0 to %d\n", a->prog, a->rec,
                r->sc.n_agents - 1);
        return HS_EXIT_USAGE;
    }
    return 0;
}

static int mkdir_p(const char *path)
{
    char buf[HS_PATH_MAX];
    size_t k, n = strlen(path);
    if (n == 0 || n >= sizeof buf) return -1;
    memcpy(buf, path, n + 1);
    for (k = 1; k <= n; ++k) {
        if (buf[k] == '/' || buf[k] == '\0') {
            const char c = buf[k];
            buf[k] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            buf[k] = c;
        }
    }
    return 0;
}

/* The output folder and the timeseries' temporary file. */
static int open_outputs(run_t *r)
{
    const char *out = r->a->out;
    if (out == NULL) {
        snprintf(r->outbuf, sizeof r->outbuf, "out/%s", r->sc.name);
        out = r->outbuf;
    }
    r->out = out;
    if (mkdir_p(out) != 0 || access(out, W_OK) != 0) {
        fprintf(stderr, "%s: --out '%s': cannot create or write to this folder (%s)\n", r->a->prog, out,
                strerror(errno));
        return HS_EXIT_USAGE;
    }
    snprintf(r->csv_path, sizeof r->csv_path, "%s/timeseries.csv", out);
    snprintf(r->csv_tmp, sizeof r->csv_tmp, "%s/.timeseries.csv.tmp", out);
    snprintf(r->sum_path, sizeof r->sum_path, "%s/summary.json", out);
    snprintf(r->sum_tmp, sizeof r->sum_tmp, "%s/.summary.json.tmp", out);
    snprintf(r->rec_path, sizeof r->rec_path, "%s/replay_agent_%llu.adri", out, r->a->rec);
    snprintf(r->rec_tmp, sizeof r->rec_tmp, "%s/.replay_agent_%llu.adri.tmp", out, r->a->rec);
    snprintf(r->traj_path, sizeof r->traj_path, "%s/trajectories.csv", out);
    snprintf(r->traj_tmp, sizeof r->traj_tmp, "%s/.trajectories.csv.tmp", out);
    r->csv = fopen(r->csv_tmp, "w");
    if (r->csv != NULL && (r->traj = fopen(r->traj_tmp, "w")) == NULL) {
        fclose(r->csv);
        remove(r->csv_tmp);
        r->csv = NULL;
    }
    if (r->csv == NULL) {
        fprintf(stderr, "%s: --out '%s': cannot write %s (%s)\n", r->a->prog, out, r->csv_tmp, strerror(errno));
        return HS_EXIT_USAGE;
    }
    return 0;
}

/* The LCM transport's world side (agents spawned, or waited for, at the run's start). */
static hs_lcm_world_t *open_lcm(run_t *r)
{
    const hs_run_args_t *a = r->a;
    hs_lcm_opts_t lo;
    hs_lcm_world_t *t;
    snprintf(r->seed_str, sizeof r->seed_str, "%llu", (unsigned long long)r->sc.seed);
    r->agent_args[0] = a->name ? "--scenario" : "--scenario-file";
    r->agent_args[1] = a->name ? a->name : a->file;
    r->agent_args[2] = "--seed";
    r->agent_args[3] = r->seed_str;
    r->agent_args[4] = NULL;
    memset(&lo, 0, sizeof lo);
    lo.url = a->lcm_url;
    lo.wait_agents = a->wait_flag;
    lo.agent_bin = a->agent_bin;
    lo.agent_args = r->agent_args;
    lo.timeout_s = a->agent_timeout;
    if (a->lcm_log != NULL) {
        snprintf(r->log_tmp, sizeof r->log_tmp, "%s.tmp", a->lcm_log);
        lo.log_path = r->log_tmp;
    }
    t = hs_lcm_world_open(&lo, r->err, sizeof r->err);
    if (t != NULL && a->wait_flag)
        fprintf(stderr, "host_sim: waiting for %d agents on %s (adse_agent --id I --lcm-url '%s' %s %s --seed %s)\n",
                r->sc.n_agents, hs_lcm_world_url(t), hs_lcm_world_url(t), r->agent_args[0], r->agent_args[1],
                r->seed_str);
    return t;
}

/* The agent runner (and, for a replay, the truth source) the options select. */
static int open_runner(run_t *r)
{
    if (r->a->replay_log != NULL) {
        hs_replay_t *rp = hs_replay_open(r->a->replay_log, &r->sc, r->err, sizeof r->err);
        if (rp == NULL) {
            fprintf(stderr, "%s: %s\n", r->a->prog, r->err);
            return HS_EXIT_USAGE;
        }
        r->runner = hs_replay_runner(rp);
        r->truth = hs_replay_truth(rp);
        r->have_truth = true;
    } else if (r->lcm) {
        hs_lcm_world_t *t = open_lcm(r);
        if (t == NULL) {
            fprintf(stderr, "%s: %s\n", r->a->prog, r->err);
            return HS_EXIT_USAGE;
        }
        r->runner = hs_lcm_runner(t);
    } else {
        r->runner = hs_inproc_runner(&r->inproc);
    }
    r->have_runner = true;
    return 0;
}

/* The simulated world (unless a replay already gave the log as the truth source); -1: run failure. */
static int open_truth(run_t *r)
{
    if (r->have_truth) return 0;
    if (hs_live_open(&r->sc, r->a->duration, r->a->have_rec ? r->rec_tmp : NULL, (int)r->a->rec, &r->truth, r->err,
                     sizeof r->err) == NULL)
        return -1;
    r->have_truth = true;
    return 0;
}

static int run_world(run_t *r)
{
    hs_run_opts_t opt;
    int rc;
    memset(&opt, 0, sizeof opt);
    opt.csv = r->csv;
    opt.traj = r->traj;
    opt.stop = hs_stop_flag();
    hs_progress_init(&r->prog, stderr, r->sc.name, r->sc.tick_us, r->a->quiet, r->a->progress_s);
    opt.progress = hs_progress_tick;
    opt.progress_ctx = &r->prog;
    opt.runner = &r->runner;
    opt.truth = &r->truth;
    rc = hs_world_run(&r->sc, &opt, &r->res, r->err, sizeof r->err);
    hs_progress_done(&r->prog);
    return rc;
}

/* rc != 0: the run failed so far; a later failure does not replace the first message. */
static int fail_once(run_t *r, int rc, const char *msg)
{
    if (rc == 0) snprintf(r->err, sizeof r->err, "%s", msg);
    return -1;
}

/* The LCM log's temporary file: into place after a good run, and after a failed one (the run to look into;
 * said on stderr); removed after an interrupted run or bad usage. */
static int place_lcm_log(run_t *r, int rc)
{
    const char *log = r->a->lcm_log;
    char m[HS_ERR_MAX - 64];
    if (!r->lcm || log == NULL || !r->have_runner) return rc;
    if (rc == HS_EXIT_USAGE || hs_stop_signal() != 0) {
        remove(r->log_tmp);
    } else if (rename(r->log_tmp, log) != 0) {
        snprintf(m, sizeof m, "--lcm-log '%s': cannot rename %s into place (%s)", log, r->log_tmp, strerror(errno));
        if (rc != 0) remove(r->log_tmp);
        rc = fail_once(r, rc, m);
    } else if (rc != 0) {
        fprintf(stderr, "%s: the run failed; its LCM log is kept for inspection: %s\n", r->a->prog, log);
    }
    return rc;
}

/* Outputs into place after a good run (rc 0), else removed. */
static int place_outputs(run_t *r, int rc)
{
    char m[HS_ERR_MAX - 64];
    if ((fclose(r->csv) != 0 || fclose(r->traj) != 0) && rc == 0) {
        snprintf(m, sizeof m, "writing %s or %s failed", r->csv_tmp, r->traj_tmp);
        rc = fail_once(r, rc, m);
    }
    if (rc == 0 && hs_write_summary(r->sum_tmp, &r->sc, r->sc.seed, &r->res) != 0) {
        snprintf(m, sizeof m, "writing %s failed", r->sum_tmp);
        rc = fail_once(r, rc, m);
    }
    if (rc == 0 && (rename(r->csv_tmp, r->csv_path) != 0 || rename(r->traj_tmp, r->traj_path) != 0 ||
                    rename(r->sum_tmp, r->sum_path) != 0 || (r->a->have_rec && rename(r->rec_tmp, r->rec_path) != 0))) {
        snprintf(m, sizeof m, "renaming outputs into %s failed (%s)", r->out, strerror(errno));
        remove(r->csv_path);
        remove(r->traj_path);
        rc = fail_once(r, rc, m);
    }
    if (rc != 0) {
        remove(r->csv_tmp);
        remove(r->traj_tmp);
        remove(r->sum_tmp);
        if (r->a->have_rec) remove(r->rec_tmp);
    }
    return rc;
}

/*
 * The one cleanup path: close whatever was opened, in reverse order. rc: 0,
 * HS_EXIT_USAGE (its message printed already) or -1 (a run failure, message
 * in r->err). Returns the exit code.
 */
static int run_close(run_t *r, int rc)
{
    char cerr[HS_ERR_MAX];
    if (r->have_truth && r->truth.close(r->truth.self, rc == 0, cerr, sizeof cerr) != 0) rc = fail_once(r, rc, cerr);
    if (r->have_runner && r->runner.close(r->runner.self, rc == 0, stderr, cerr, sizeof cerr) != 0)
        rc = fail_once(r, rc, cerr);
    rc = place_lcm_log(r, rc);
    if (r->csv == NULL) return rc;
    if (rc == HS_EXIT_USAGE) {
        fclose(r->csv);
        fclose(r->traj);
        remove(r->csv_tmp);
        remove(r->traj_tmp);
        return rc;
    }
    if (place_outputs(r, hs_stop_signal() != 0 ? -1 : rc) != 0) {
        const int sig = hs_stop_signal();
        if (sig != 0) {
            fprintf(stderr, "%s: %s: %s by %s: no output written, its temporary files in %s removed\n", r->a->prog,
                    r->sc.name, strncmp(r->err, "interrupted", 11) == 0 ? r->err : "interrupted", hs_signal_name(sig),
                    r->out);
            return 128 + sig;
        }
        fprintf(stderr, "%s: %s: %s\n", r->a->prog, r->sc.name, r->err);
        return HS_EXIT_FAIL;
    }
    hs_print_result(stdout, &r->sc, &r->res, r->out);
    return 0;
}

int hs_cmd_run(const hs_run_args_t *a)
{
    run_t *r = calloc(1, sizeof *r);
    int rc;
    if (r == NULL) {
        fprintf(stderr, "%s: out of memory\n", a->prog);
        return HS_EXIT_FAIL;
    }
    r->a = a;
    hs_signals_catch();
    rc = check_args(r);
    if (rc == 0) rc = open_outputs(r);
    if (rc == 0) rc = open_runner(r);
    if (rc == 0) rc = open_truth(r);
    if (rc == 0) rc = run_world(r);
    rc = run_close(r, rc);
    free(r);
    return rc;
}

int hs_cmd_run_main(int argc, char **argv)
{
    hs_run_args_t a;
    int rc;
    hs_run_args_default(&a, "host_sim", "host_sim run");
    rc = hs_run_parse(&a, argc, argv);
    if (rc != HS_OPTS_OK) return rc == HS_OPTS_HELP ? 0 : HS_EXIT_USAGE;
    return hs_cmd_run(&a);
}
