/*
 * cmd_scenarios.c - `host_sim list` and `host_sim show NAME` (see commands.h).
 */
#include <stdio.h>
#include <stdlib.h>

#include "cmd_run.h"
#include "commands.h"
#include "scenario.h"

int hs_cmd_list(int argc, char **argv)
{
    const char *const *n = hs_scenario_builtin_names();
    (void)argv;
    if (argc != 0) {
        fprintf(stderr, "host_sim list: takes no arguments\n");
        return HS_EXIT_USAGE;
    }
    for (; *n; ++n) printf("%-10s %s\n", *n, hs_scenario_builtin_description(*n));
    return 0;
}

int hs_cmd_show(int argc, char **argv)
{
    const char *j = argc == 1 ? hs_scenario_builtin_json(argv[0]) : NULL;
    if (j == NULL) {
        fprintf(stderr, "host_sim show: expected one built-in scenario name (see 'host_sim list')\n");
        return HS_EXIT_USAGE;
    }
    printf("%s\n", j);
    free((void *)j);
    return 0;
}
