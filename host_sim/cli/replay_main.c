/*
 * replay_main.c - adse_replay: the agents offline over a recorded LCM log.
 *
 *   adse_replay --log FILE (--scenario NAME | --scenario-file FILE) [--seed N] [--out DIR]
 *
 * FILE is the --lcm-log of a `host_sim run --transport lcm` run. Every agent
 * steps again over its logged inputs (the same code as adse_agent, hostile
 * packets in the log rejected the same way), the true states come from the
 * log's ADSE_WORLD, and DIR gets the same timeseries.csv and summary.json as
 * the live run (byte-identical timeseries; wall_s and rtf are the replay's).
 * It is host_sim run over the log (cmd_run.c), with run's options that make
 * sense for a replay. Exit codes as host_sim run: 0 ok, 1 the replay failed,
 * 2 bad usage or input.
 */
#include <stdio.h>
#include <string.h>

#include "cmd_run.h"
#include "opts.h"

int main(int argc, char **argv)
{
    static const char *const run_rows[] = {"--scenario", "--scenario-file", "--seed", "--out", "--key-file", NULL};
    hs_run_args_t a;
    hs_opt_t o[9] = {
        {"--log", HS_OPT_STRING, &a.replay_log, NULL, "FILE",
         "the LCM log of a run (host_sim run --transport lcm --lcm-log FILE)", NULL, 0, 0, NULL},
    };
    const hs_opt_t help[2] = {
        {"--help", HS_OPT_HELP, NULL, NULL, NULL, "this text", NULL, 0, 0, NULL},
        {"-h", HS_OPT_HELP, NULL, NULL, NULL, NULL, NULL, 0, 0, NULL},
    };
    hs_opts_t t;
    int rc;
    hs_run_args_default(&a, "adse_replay", "adse_replay");
    memset(&t, 0, sizeof t);
    t.prog = t.who = "adse_replay";
    t.unknown = "option '%s' is not for a replay (see --help)";
    t.incomplete = "unknown or incomplete option '%s' (see --help)";
    t.usage = "usage: adse_replay --log FILE (--scenario NAME | --scenario-file FILE) [--seed N] [--out DIR]\n"
              "                   [--key-file PATH]\n"
              "Runs the agents offline over the sensor inputs recorded in FILE (host_sim run --transport lcm\n"
              "--lcm-log FILE) and writes DIR/timeseries.csv and DIR/summary.json, as the live run did.\n";
    t.footer = "exit codes: 0 ok, 1 replay failed, 2 bad usage or input.\n";
    t.opt = o;
    t.n_opt = 1 + hs_run_rows(&a, run_rows, o + 1, 6);
    o[t.n_opt++] = help[0];
    o[t.n_opt++] = help[1];
    rc = hs_opts_parse(&t, argc - 1, argv + 1, NULL);
    if (rc != HS_OPTS_OK) return rc == HS_OPTS_HELP ? 0 : HS_EXIT_USAGE;
    if (a.replay_log == NULL) {
        fprintf(stderr, "adse_replay: needs --log FILE (see --help)\n");
        return HS_EXIT_USAGE;
    }
    return hs_cmd_run(&a);
}
