/*
 * cmd_run.c - `host_sim run` (see cmd_run.h): options, checks, the outputs,
 * the agent runner and truth source the options select, and one cleanup path.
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
#include "runner_inproc.h"
#include "scenario.h"
#include "summary.h"
#include "transport.h"
#include "world.h"

#define HS_PATH_MAX 4096
#define HS_FILE_MAX (HS_PATH_MAX + 64) /* a file in the output folder */
#define HS_ERR_MAX (3 * HS_FILE_MAX)
#define N_RUN_OPTS 14

static const char *const TRANSPORTS[] = {"inproc", "lcm", NULL};

void hs_run_args_default(hs_run_args_t *a, const char *prog, const char *who)
{
    memset(a, 0, sizeof *a);
    a->prog = prog;
    a->who = who;
    a->transport = "inproc";
    a->agent_timeout = 10.0;
}

/* The option table of run, pointing into *a (rec_expect: room for the --record-agent range). */
static void run_table(hs_run_args_t *a, hs_opt_t *o, char *rec_expect, size_t n)
{
    const hs_opt_t rows[N_RUN_OPTS] = {
        {"--scenario", HS_OPT_STRING, &a->name, NULL, "NAME", "a built-in scenario (see 'host_sim list')", NULL, 0, 0,
         NULL},
        {"--scenario-file", HS_OPT_STRING, &a->file, NULL, "FILE",
         "a scenario JSON file (format: 'host_sim show paper-1', host_sim/README.md)", NULL, 0, 0, NULL},
        {"--seed", HS_OPT_UINT, &a->seed, &a->have_seed, "N",
         "random seed, integer in [0, 4294967295] (default: the scenario's)", "an integer in [0, 4294967295]",
         4294967295ULL, 0, NULL},
        {"--duration", HS_OPT_SECONDS, &a->duration, NULL, "S",
         "simulated seconds, in (0, 3600] (default: the scenario's)", "seconds in (0, 3600]", 0, 3600.0, NULL},
        {"--out", HS_OPT_STRING, &a->out, NULL, "DIR", "output folder (default: out/NAME); created if missing", NULL, 0,
         0, NULL},
        {"--record-agent", HS_OPT_UINT, &a->rec, &a->have_rec, "I",
         "also record agent I's input stream for the firmware replay\n(DIR/replay_agent_I.adri)", rec_expect,
         ADSE_MAX_AGENTS - 1, 0, NULL},
        {"--transport", HS_OPT_CHOICE, &a->transport, NULL, "T",
         "inproc (default): agents step inside host_sim;\nlcm: one adse_agent process per agent over LCM, lockstep on "
         "simulated\ntime, same results (channels: host_sim/README.md, 'LCM channels')",
         "inproc or lcm", 0, 0, TRANSPORTS},
        {"--lcm-url", HS_OPT_STRING, &a->lcm_url, NULL, "URL",
         "LCM URL (default: udpm://239.255.76.67:PORT?ttl=0, a port of this run's own)", NULL, 0, 0, NULL},
        {"--spawn-agents", HS_OPT_FLAG, &a->spawn_flag, NULL, NULL,
         "start the agents as child processes (default with --transport lcm)", NULL, 0, 0, NULL},
        {"--wait-agents", HS_OPT_FLAG, &a->wait_flag, NULL, NULL,
         "wait for agents started elsewhere: adse_agent --id I --lcm-url URL\n--scenario NAME --seed N (on this host "
         "or "
         "another on the same network)",
         NULL, 0, 0, NULL},
        {"--agent-timeout", HS_OPT_SECONDS, &a->agent_timeout, NULL, "S",
         "how long to wait for the agents' READY and for each tick (default 10)", "seconds in (0, 3600]", 0, 3600.0,
         NULL},
        {"--agent-bin", HS_OPT_STRING, &a->agent_bin, NULL, "PATH",
         "the agent program to spawn (default: adse_agent next to host_sim)", NULL, 0, 0, NULL},
        {"--lcm-log", HS_OPT_STRING, &a->lcm_log, NULL, "FILE",
         "LCM event log of every channel (lcm-logplayer, lcm-spy, adse_lcmlog2csv,\nadse_replay)", NULL, 0, 0, NULL},
        {"--replay-log", HS_OPT_STRING, &a->replay_log, NULL, "FILE",
         "no simulation: the agents offline over FILE's inputs (what adse_replay runs)", NULL, 0, 0, NULL},
    };
    snprintf(rec_expect, n, "an agent id in [0, %d]", ADSE_MAX_AGENTS - 1);
    memcpy(o, rows, sizeof rows);
}

static const char RUN_USAGE[] =
    "usage: host_sim run (--scenario NAME | --scenario-file FILE) [--seed N] [--duration S] [--out DIR]\n"
    "       host_sim list\n"
    "       host_sim show NAME\n"
    "       host_sim --help\n"
    "\n"
    "Simulates a team of quadrotors (6-DOF, SUNDIALS CVODE) running adse, the active\n"
    "decentralized scale estimation of Spica & Robuffo Giordano (IROS 2016).\n"
    "\n"
    "run options:\n";
static const char RUN_FOOTER[] =
    "\n"
    "outputs in DIR: timeseries.csv (columns: host_sim/README.md), summary.json (metrics).\n"
    "exit codes: 0 ok, 1 run failed, 2 bad usage or input.\n";

static hs_opts_t run_opts(const hs_opt_t *o)
{
    hs_opts_t t;
    memset(&t, 0, sizeof t);
    t.prog = "host_sim";
    t.who = "host_sim run";
    t.unknown = t.incomplete = "unknown or incomplete option '%s' (see 'host_sim --help')";
    t.usage = RUN_USAGE;
    t.footer = RUN_FOOTER;
    t.opt = o;
    t.n_opt = N_RUN_OPTS;
    return t;
}

int hs_run_rows(hs_run_args_t *a, const char *const *names, hs_opt_t *o, int max)
{
    hs_opt_t all[N_RUN_OPTS];
    static char rec_expect[64];
    int k, j, n = 0;
    run_table(a, all, rec_expect, sizeof rec_expect);
    for (k = 0; names[k] != NULL && n < max; ++k) {
        for (j = 0; j < N_RUN_OPTS; ++j)
            if (strcmp(all[j].name, names[k]) == 0) o[n++] = all[j];
    }
    return n;
}

int hs_run_parse(hs_run_args_t *a, int argc, char **argv)
{
    hs_opt_t o[N_RUN_OPTS];
    char rec_expect[64];
    hs_opts_t t;
    run_table(a, o, rec_expect, sizeof rec_expect);
    t = run_opts(o);
    return hs_opts_parse(&t, argc, argv, NULL);
}

void hs_run_help(FILE *f)
{
    hs_run_args_t a;
    hs_opt_t o[N_RUN_OPTS];
    char rec_expect[64];
    hs_opts_t t;
    hs_run_args_default(&a, "host_sim", "host_sim run");
    run_table(&a, o, rec_expect, sizeof rec_expect);
    t = run_opts(o);
    hs_opts_help(&t, f);
}

/* ------------------------------------------------------------------ the command */

/* What one run opens; run_close closes all of it, whatever was reached. */
typedef struct {
    const hs_run_args_t *a;
    hs_scenario_t sc;
    const char *out;
    char outbuf[HS_PATH_MAX], csv_tmp[HS_FILE_MAX], csv_path[HS_FILE_MAX], sum_tmp[HS_FILE_MAX], sum_path[HS_FILE_MAX];
    char rec_tmp[HS_FILE_MAX], rec_path[HS_FILE_MAX], log_tmp[HS_FILE_MAX], seed_str[32];
    const char *agent_args[8];
    FILE *csv;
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
    r->csv = fopen(r->csv_tmp, "w");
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
    memset(&opt, 0, sizeof opt);
    opt.csv = r->csv;
    opt.runner = &r->runner;
    opt.truth = &r->truth;
    return hs_world_run(&r->sc, &opt, &r->res, r->err, sizeof r->err);
}

/* rc != 0: the run failed so far; a later failure does not replace the first message. */
static int fail_once(run_t *r, int rc, const char *msg)
{
    if (rc == 0) snprintf(r->err, sizeof r->err, "%s", msg);
    return -1;
}

/* The LCM log's temporary file: into place after a good run, else removed. */
static int place_lcm_log(run_t *r, int rc)
{
    const char *log = r->a->lcm_log;
    char m[HS_ERR_MAX - 64];
    if (!r->lcm || log == NULL || !r->have_runner) return rc;
    if (rc == 0 && rename(r->log_tmp, log) != 0) {
        snprintf(m, sizeof m, "--lcm-log '%s': cannot rename %s into place (%s)", log, r->log_tmp, strerror(errno));
        rc = fail_once(r, rc, m);
    }
    if (rc != 0) remove(r->log_tmp);
    return rc;
}

/* Outputs into place after a good run (rc 0), else removed. */
static int place_outputs(run_t *r, int rc)
{
    char m[HS_ERR_MAX - 64];
    if (fclose(r->csv) != 0 && rc == 0) {
        snprintf(m, sizeof m, "writing %s failed", r->csv_tmp);
        rc = fail_once(r, rc, m);
    }
    if (rc == 0 && hs_write_summary(r->sum_tmp, &r->sc, r->sc.seed, &r->res) != 0) {
        snprintf(m, sizeof m, "writing %s failed", r->sum_tmp);
        rc = fail_once(r, rc, m);
    }
    if (rc == 0 && (rename(r->csv_tmp, r->csv_path) != 0 || rename(r->sum_tmp, r->sum_path) != 0 ||
                    (r->a->have_rec && rename(r->rec_tmp, r->rec_path) != 0))) {
        snprintf(m, sizeof m, "renaming outputs into %s failed (%s)", r->out, strerror(errno));
        remove(r->csv_path);
        rc = fail_once(r, rc, m);
    }
    if (rc != 0) {
        remove(r->csv_tmp);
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
        remove(r->csv_tmp);
        return rc;
    }
    if (place_outputs(r, rc) != 0) {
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
    hs_run_args_default(&a, "host_sim", "host_sim run");
    if (hs_run_parse(&a, argc, argv) != HS_OPTS_OK) return HS_EXIT_USAGE;
    return hs_cmd_run(&a);
}
