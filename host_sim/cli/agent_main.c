/*
 * agent_main.c - adse_agent: one agent as its own process on LCM (lcm/agent_proc.h).
 *
 *   adse_agent --id I --lcm-url URL (--scenario NAME | --scenario-file FILE) [--seed N]
 *              [--run-id R] [--wait S] [--idle-timeout S] [--key-file PATH] [--parent]
 *
 * Exit codes: 0 the run ended, 1 the run failed (world aborted or went
 * silent, LCM error), 2 bad usage or input (flags, scenario, a world with
 * another configuration).
 */
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <unistd.h>

#include "agent_proc.h"
#include "lcm_auth.h"
#include "opts.h"
#include "scenario.h"

typedef struct {
    unsigned long long id, seed, run_id;
    bool have_id, have_seed, have_run_id, parent;
    const char *url, *name, *file, *key_file;
    double wait_s, idle_s;
} agent_args_t;

static const char USAGE[] =
    "usage: adse_agent --id I --lcm-url URL (--scenario NAME | --scenario-file FILE) [--seed N]\n"
    "                  [--run-id R] [--wait S] [--idle-timeout S] [--key-file PATH] [--parent]\n"
    "\n"
    "One adse agent as its own process, driven over LCM by 'host_sim run --transport lcm'.\n";

/* The options into *a: HS_OPTS_OK, HS_OPTS_HELP or HS_OPTS_USAGE. */
static int parse(agent_args_t *a, int argc, char **argv)
{
    char id_expect[64];
    const hs_opt_t o[] = {
        {"--id", HS_OPT_UINT, &a->id, &a->have_id, "I", "this agent's id in the scenario", id_expect,
         ADSE_MAX_AGENTS - 1, 0, NULL},
        {"--lcm-url", HS_OPT_STRING, &a->url, NULL, "URL", "e.g. udpm://239.255.76.67:7667?ttl=1 (the world's URL)",
         NULL, 0, 0, NULL},
        {"--scenario", HS_OPT_STRING, &a->name, NULL, "NAME",
         "the world's scenario (or --scenario-file FILE) and seed:", NULL, 0, 0, NULL},
        {"--scenario-file", HS_OPT_STRING, &a->file, NULL, "FILE",
         "the world refuses an agent whose configuration differs", NULL, 0, 0, NULL},
        {"--seed", HS_OPT_UINT, &a->seed, &a->have_seed, "N", "the world's seed", "an integer in [0, 4294967295]",
         4294967295ULL, 0, NULL},
        {"--run-id", HS_OPT_UINT, &a->run_id, &a->have_run_id, "R",
         "join only this run (default: the first HELLO seen)", "a non-negative integer", 9223372036854775807ULL, 0,
         NULL},
        {"--wait", HS_OPT_SECONDS, &a->wait_s, NULL, "S",
         "give up if no world says HELLO within S seconds (default 60)", "seconds in (0, 86400]", 0, 86400.0, NULL},
        {"--idle-timeout", HS_OPT_SECONDS, &a->idle_s, NULL, "S",
         "give up if a joined world is silent for S seconds (default 30)", "seconds in (0, 86400]", 0, 86400.0, NULL},
        {"--key-file", HS_OPT_STRING, &a->key_file, NULL, "PATH",
         "the team key (the world's --key-file): sign and verify every packet", NULL, 0, 0, NULL},
        {"--parent", HS_OPT_FLAG, &a->parent, NULL, NULL,
         "exit when the parent process exits (set by host_sim for its children)", NULL, 0, 0, NULL},
        {"--help", HS_OPT_HELP, NULL, NULL, NULL, "this text", NULL, 0, 0, NULL},
        {"-h", HS_OPT_HELP, NULL, NULL, NULL, NULL, NULL, 0, 0, NULL},
    };
    hs_opts_t t;
    snprintf(id_expect, sizeof id_expect, "an agent id in [0, %d]", ADSE_MAX_AGENTS - 1);
    memset(&t, 0, sizeof t);
    t.prog = t.who = "adse_agent";
    t.unknown = "unknown option '%s' (see --help)";
    t.unknown_last = t.incomplete = "unknown or incomplete option '%s' (see --help)";
    t.usage = USAGE;
    t.footer = "channels: host_sim/README.md, 'LCM channels'. exit: 0 ok, 1 run failed, 2 bad usage or input.\n";
    t.opt = o;
    t.n_opt = (int)(sizeof o / sizeof o[0]);
    return hs_opts_parse(&t, argc, argv, NULL);
}

int main(int argc, char **argv)
{
    agent_args_t a;
    hs_agent_proc_opts_t po;
    static hs_scenario_t sc;
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    char err[1024];
    int rc;
    memset(&a, 0, sizeof a);
    a.wait_s = 60.0;
    a.idle_s = 30.0;
    rc = parse(&a, argc - 1, argv + 1);
    if (rc != HS_OPTS_OK) return rc == HS_OPTS_HELP ? 0 : HS_EXIT_USAGE;
    if (!a.have_id || a.url == NULL || (a.name == NULL) == (a.file == NULL)) {
        fprintf(stderr,
                "adse_agent: needs --id I, --lcm-url URL and exactly one of --scenario NAME or --scenario-file FILE\n");
        return HS_EXIT_USAGE;
    }
    if (a.parent) {
        /* a child of host_sim: go when it goes (no agent left running after a crash) */
        const pid_t pp = getppid();
        (void)prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != pp || pp == 1) return 1;
    }
    rc = a.name ? hs_scenario_load_builtin(&sc, a.name, err, sizeof err)
                : hs_scenario_load_file(&sc, a.file, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "adse_agent: %s\n", err);
        return HS_EXIT_USAGE;
    }
    if (a.have_seed) sc.seed = a.seed;
    if (a.key_file != NULL && hs_key_load(a.key_file, key, err, sizeof err) != 0) {
        fprintf(stderr, "adse_agent: %s\n", err);
        return HS_EXIT_USAGE;
    }
    po.key = a.key_file ? key : NULL;
    po.url = a.url;
    po.id = (int)a.id;
    po.run_id = a.have_run_id ? (int64_t)a.run_id : -1;
    po.wait_s = a.wait_s;
    po.idle_s = a.idle_s;
    return hs_agent_proc_run(&sc, &po);
}
