/*
 * cmd_run.c - `host_sim run` (see cmd_run.h): checks, the outputs (run_out.h),
 * the agent runner and truth source the options select (cmd_run_opts.c), and
 * one cleanup path (signals: cleanup.h; progress: run_watch.h).
 */
#include "cmd_run.h"
#include "commands.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcm_auth.h"
#include "cleanup.h"
#include "live.h"
#include "replay.h"
#include "run_out.h"
#include "run_watch.h"
#include "runner_inproc.h"
#include "scenario.h"
#include "summary.h"
#include "transport.h"
#include "world.h"

#define HS_ERR_MAX (3 * HS_PATH_MAX)

/* ------------------------------------------------------------------ the command */

/* What one run opens; run_close closes all of it, whatever was reached. */
typedef struct {
    const hs_run_args_t *a;
    hs_scenario_t sc;
    hs_run_out_t out;
    bool have_out;
    char seed_str[32];
    const char *agent_args[8];
    uint8_t key[ADSE_AUTH_KEY_SIZE]; /* --key-file's */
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
    if (hs_link_age_warning(&r->sc, r->err, sizeof r->err))
        fprintf(stderr, "%s: warning: %s: %s\n", a->prog, r->sc.name, r->err);
    if (a->have_global_every) {
        if (a->global_every < 1) return usage_error(r, "--global-every 0: expected an integer in [1, 1000000]");
        r->sc.global_every = (int)a->global_every;
    }
    r->lcm = strcmp(a->transport, "lcm") == 0;
    if (!r->lcm && (a->lcm_url || a->lcm_log || a->agent_bin || a->spawn_flag || a->wait_flag ||
                    (a->key_file && a->replay_log == NULL)))
        return usage_error(
            r, "--lcm-url, --lcm-log, --agent-bin, --spawn-agents, --wait-agents and --key-file need --transport lcm");
    if (a->key_file != NULL && hs_key_load(a->key_file, r->key, r->err, sizeof r->err) != 0) {
        fprintf(stderr, "%s: %s\n", a->prog, r->err);
        return HS_EXIT_USAGE;
    }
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

/* Every output checked and created before the run (run_out.h), and what a signal says. */
static int open_outputs(run_t *r)
{
    const double dur = r->a->duration > 0.0 ? r->a->duration : r->sc.duration_s;
    char head[256], tail[HS_PATH_MAX + 96];
    const int rc = hs_run_out_open(&r->out, r->a, r->sc.name, r->sc.n_agents,
                                   (int64_t)llround(dur * 1e6 / (double)r->sc.tick_us), dur);
    if (rc != 0) return rc;
    r->have_out = true;
    snprintf(head, sizeof head, "%s: %s: interrupted by ", r->a->prog, r->sc.name);
    snprintf(tail, sizeof tail, ": no output written, its temporary files in %s removed", r->out.dir);
    hs_cleanup_message(head, tail);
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
    r->agent_args[4] = a->key_file ? "--key-file" : NULL;
    r->agent_args[5] = a->key_file;
    r->agent_args[6] = NULL;
    memset(&lo, 0, sizeof lo);
    lo.key = a->key_file ? r->key : NULL;
    if (a->key_file == NULL)
        fprintf(stderr, "%s: warning: LCM packets unsigned (no --key-file): anyone on the group can forge them\n",
                a->prog);
    lo.url = a->lcm_url;
    lo.wait_agents = a->wait_flag;
    lo.agent_bin = a->agent_bin;
    lo.agent_args = r->agent_args;
    lo.timeout_s = a->agent_timeout;
    lo.log = r->out.have_log ? r->out.log.f : NULL;
    lo.stop = hs_cleanup_stop_flag(); /* a signal ends the READY and reply waits too, not only between ticks */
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
        hs_replay_t *rp = hs_replay_open(r->a->replay_log, &r->sc, r->a->key_file ? r->key : NULL, r->err,
                                         sizeof r->err);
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
    if (hs_live_open(&r->sc, r->a->duration, r->a->have_rec ? r->out.rec_fd : NULL, (int)r->a->rec, &r->truth, r->err,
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
    opt.csv = r->out.csv.f;
    opt.traj = r->out.traj.f;
    opt.stop = hs_cleanup_stop_flag();
    hs_progress_init(&r->prog, stderr, r->sc.name, r->sc.tick_us, r->a->quiet, r->a->progress_s);
    opt.progress = hs_progress_tick;
    opt.progress_ctx = &r->prog;
    opt.runner = &r->runner;
    opt.truth = &r->truth;
    hs_cleanup_soft(true); /* the first signal stops the world before its next tick */
    rc = hs_world_run(&r->sc, &opt, &r->res, r->err, sizeof r->err);
    hs_cleanup_soft(false); /* from here a signal ends the program at once (cleanup.h) */
    hs_progress_done(&r->prog);
    return rc;
}

/* rc != 0: the run failed so far; a later failure does not replace the first message. */
static int fail_once(run_t *r, int rc, const char *msg)
{
    if (rc == 0) snprintf(r->err, sizeof r->err, "%s", msg);
    return -1;
}

/* The LCM log into place after a good run, and after a failed one (the run to look into; said on
 * stderr); removed after bad usage. */
static int place_lcm_log(run_t *r, int rc)
{
    char m[HS_ERR_MAX - 64], where[HS_PATH_MAX];
    if (!r->out.have_log) return rc;
    if (rc != 0 && rc != HS_EXIT_USAGE && r->have_runner) { /* a failed run's log never replaces a file */
        if (hs_run_out_log_failed(&r->out, where, sizeof where, m, sizeof m) != 0) return fail_once(r, rc, m);
        fprintf(stderr, "%s: the run failed; its LCM log is kept for inspection: %s\n", r->a->prog, where);
    } else if (hs_run_out_log(&r->out, r->have_runner && rc != HS_EXIT_USAGE, m, sizeof m) != 0) {
        rc = fail_once(r, rc, m);
    }
    return rc;
}

/* Outputs into place after a good run (rc 0; the summary written first), else removed. */
static int place_outputs(run_t *r, int rc)
{
    char m[HS_ERR_MAX - 64];
    if (rc == 0 && hs_write_summary(r->out.sum.f, &r->sc, r->sc.seed, &r->res) != 0) {
        snprintf(m, sizeof m, "writing %s failed", r->out.sum.tmp);
        rc = fail_once(r, rc, m);
    }
    if (hs_run_out_close(&r->out, rc == 0, m, sizeof m) != 0) rc = fail_once(r, rc, m);
    return rc;
}

/* Interrupted (sig): nothing placed, the children reaped already; 128 + sig. */
static int interrupted(run_t *r, int sig)
{
    char m[8];
    (void)hs_run_out_log(&r->out, false, m, sizeof m);
    (void)hs_run_out_close(&r->out, false, m, sizeof m);
    fprintf(stderr, "%s: %s: %s by %s: no output written, its temporary files in %s removed\n", r->a->prog, r->sc.name,
            strncmp(r->err, "interrupted", 11) == 0 ? r->err : "interrupted", hs_signal_name(sig), r->out.dir);
    return 128 + sig;
}

/*
 * The one cleanup path: close whatever was opened, in reverse order. rc: 0,
 * HS_EXIT_USAGE (its message printed already) or -1 (a run failure, message
 * in r->err). Returns the exit code. The outputs are placed with the signals
 * held: a signal before that point places nothing, one during it waits and
 * is dropped (the run ends with its outputs).
 */
static int run_close(run_t *r, int rc)
{
    char cerr[HS_ERR_MAX];
    int sig;
    if (r->have_truth && r->truth.close(r->truth.self, rc == 0, cerr, sizeof cerr) != 0) rc = fail_once(r, rc, cerr);
    if (r->have_runner && r->runner.close(r->runner.self, rc == 0, stderr, cerr, sizeof cerr) != 0)
        rc = fail_once(r, rc, cerr);
    if (!r->have_out) return rc;
    sig = hs_cleanup_hold();
    if (sig != 0) return interrupted(r, sig);
    rc = place_outputs(r, place_lcm_log(r, rc));
    if (rc != 0) {
        if (rc == HS_EXIT_USAGE) return rc;
        fprintf(stderr, "%s: %s: %s\n", r->a->prog, r->sc.name, r->err);
        return HS_EXIT_FAIL;
    }
    hs_print_result(stdout, &r->sc, &r->res, r->out.dir);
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
    hs_cleanup_install(a->prog);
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
