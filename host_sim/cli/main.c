/*
 * main.c - host_sim: dispatch to its commands (commands.h).
 *
 *   host_sim run (--scenario NAME | --scenario-file FILE) [options]   cmd_run.c
 *   host_sim list                                                   cmd_scenarios.c
 *   host_sim show NAME                                              cmd_scenarios.c
 *   host_sim params [--markdown]                                    cmd_params.c
 *   host_sim --help
 *
 * Exit codes: 0 success, 1 the run failed, 2 bad usage or input.
 */
#include <stdio.h>
#include <string.h>

#include "cmd_run.h"
#include "commands.h"

int main(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*fn)(int argc, char **argv);
    } cmds[] = {{"run", hs_cmd_run_main}, {"list", hs_cmd_list}, {"show", hs_cmd_show}, {"params", hs_cmd_params}};
    size_t k;
    if (argc < 2) {
        hs_run_help(stderr);
        return HS_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("host_sim %s\n", hs_version());
        return 0;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        hs_run_help(stdout);
        return 0;
    }
    for (k = 0; k < sizeof cmds / sizeof cmds[0]; ++k) {
        if (strcmp(argv[1], cmds[k].name) == 0) return cmds[k].fn(argc - 2, argv + 2);
    }
    fprintf(stderr, "host_sim: unknown command '%s' (expected run, list, show, params or --help)\n", argv[1]);
    return HS_EXIT_USAGE;
}
