/*
 * cmd_run_opts.c - the options of `host_sim run` (see cmd_run.h): one table,
 * pointing into hs_run_args_t, from which the parser and --help come.
 */
#include "cmd_run.h"

#include <stdio.h>
#include <string.h>

#include "adse/config.h"
#define N_RUN_OPTS 21

static const char *const TRANSPORTS[] = {"inproc", "lcm", NULL};

void hs_run_args_default(hs_run_args_t *a, const char *prog, const char *who)
{
    memset(a, 0, sizeof *a);
    a->prog = prog;
    a->who = who;
    a->transport = "inproc";
    a->agent_timeout = 10.0;
    a->log_warn_mib = 1024;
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
        {"--global-every", HS_OPT_UINT, &a->global_every, &a->have_global_every, "N",
         "the metrics' global diagnostics (lambda_6^B) every N ticks, in [1, 1000000]\n(default: the scenario's "
         "metrics.global_every, else log_every)",
         "an integer in [1, 1000000]", 1000000ULL, 0, NULL},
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
        {"--key-file", HS_OPT_STRING, &a->key_file, NULL, "PATH",
         "sign and verify every LCM packet with the team key in PATH (16 bytes or 32 hex\ndigits, mode 0600; "
         "host_sim/README.md, 'Signed packets'); without it, unsigned",
         NULL, 0, 0, NULL},
        {"--lcm-log-warn", HS_OPT_UINT, &a->log_warn_mib, NULL, "MIB",
         "warn on stderr before the run when the --lcm-log is projected over MIB MiB\n(default 1024: 1 GiB; 0: never)",
         "an integer number of MiB in [0, 1048576]", 1048576ULL, 0, NULL},
        {"--replay-log", HS_OPT_STRING, &a->replay_log, NULL, "FILE",
         "no simulation: the agents offline over FILE's inputs (what adse_replay runs)", NULL, 0, 0, NULL},
        {"--quiet", HS_OPT_FLAG, &a->quiet, NULL, NULL, "no progress line on stderr", NULL, 0, 0, NULL},
        {"--progress", HS_OPT_SECONDS, &a->progress_s, NULL, "S",
         "a progress line on stderr every S wall seconds (default: on a terminal\nafter 2 s, every 0.5 s; "
         "otherwise every 10 s)",
         "seconds in (0, 3600]", 0, 3600.0, NULL},
        {"--help", HS_OPT_HELP, NULL, NULL, NULL, "this text", NULL, 0, 0, NULL},
        {"-h", HS_OPT_HELP, NULL, NULL, NULL, NULL, NULL, 0, 0, NULL},
    };
    snprintf(rec_expect, n, "an agent id in [0, %d]", ADSE_MAX_AGENTS - 1);
    memcpy(o, rows, sizeof rows);
}

static const char RUN_USAGE[] =
    "usage: host_sim run (--scenario NAME | --scenario-file FILE) [--seed N] [--duration S] [--out DIR]\n"
    "                    [--quiet] [--progress S] [--transport lcm ...]\n"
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
    "outputs in DIR: timeseries.csv, trajectories.csv (columns: host_sim/README.md), summary.json\n"
    "(metrics); written complete or not at all; one run at a time per DIR (DIR/.adse.lock).\n"
    "exit codes: 0 ok, 1 run failed, 2 bad usage or input, 130 / 143 interrupted (SIGINT / SIGTERM).\n";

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
