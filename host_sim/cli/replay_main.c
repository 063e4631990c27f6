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
 * Exit codes as host_sim run: 0 ok, 1 the replay failed, 2 bad usage or input.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char *hs_cli_name = "adse_replay";

int main(int argc, char **argv)
{
    char **args = calloc((size_t)argc + 1, sizeof *args);
    int k, n = 0;
    if (args == NULL) return 1;
    if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        printf("usage: adse_replay --log FILE (--scenario NAME | --scenario-file FILE) [--seed N] [--out DIR]\n"
               "Runs the agents offline over the sensor inputs recorded in FILE (host_sim run --transport lcm\n"
               "--lcm-log FILE) and writes DIR/timeseries.csv and DIR/summary.json, as the live run did.\n"
               "exit codes: 0 ok, 1 replay failed, 2 bad usage or input.\n");
        free(args);
        return 0;
    }
    for (k = 1; k < argc; ++k) {
        if (strcmp(argv[k], "--log") == 0) args[n++] = (char *)"--replay-log";
        else if (strcmp(argv[k], "--transport") == 0 || strcmp(argv[k], "--replay-log") == 0 ||
                 strcmp(argv[k], "--duration") == 0 || strcmp(argv[k], "--record-agent") == 0 ||
                 strncmp(argv[k], "--lcm", 5) == 0 || strstr(argv[k], "-agent") != NULL) {
            fprintf(stderr, "adse_replay: option '%s' is not for a replay (see --help)\n", argv[k]);
            free(args);
            return 2;
        } else args[n++] = argv[k];
    }
    {
        int have_log = 0;
        for (k = 0; k < n; ++k) have_log |= strcmp(args[k], "--replay-log") == 0;
        if (!have_log) {
            fprintf(stderr, "adse_replay: needs --log FILE (see --help)\n");
            free(args);
            return 2;
        }
    }
    k = hs_cli_run(n, args);
    free(args);
    return k;
}
