/*
 * cmd_params.c - `host_sim params [--markdown]`: lib's parameter table
 * (adse/params.h) with the defaults, ranges and units, as text or as the
 * Markdown table the READMEs carry (tests/scenario/test_cli.sh checks that
 * host_sim/README.md holds exactly this output).
 */
#include <stdio.h>
#include <string.h>

#include "cmd_run.h"
#include "commands.h"
#include "scenario_json.h"

static void print_row(const adse_params_t *def, adse_param_id_t id, bool markdown)
{
    const adse_param_info_t *r = adse_param_info(id);
    const adse_param_desc_t *d = adse_param_desc(id);
    const double v = adse_param_get(def, id);
    char dflt[32];
    if (r->type == ADSE_PT_BOOL)
        snprintf(dflt, sizeof dflt, "%s", v != 0.0 ? "true" : "false");
    else if (r->type == ADSE_PT_MOTION)
        snprintf(dflt, sizeof dflt, "%s", adse_motion_name((adse_motion_t)(int)v));
    else
        snprintf(dflt, sizeof dflt, "%.7g", v);
    if (markdown) {
        printf("| `%s` | `%s` | %s | [%.7g, %.7g] | %s | %s%s |\n", d->key, d->path, dflt, (double)r->min,
               (double)r->max, d->unit, d->doc,
               hs_param_is_scenario_level(id) ? " (set by the scenario, not in params)" : "");
    } else {
        printf("%-22s %-24s %-10s [%g, %g] %s\n", d->key, d->path, dflt, (double)r->min, (double)r->max, d->unit);
    }
}

int hs_cmd_params(int argc, char **argv)
{
    adse_params_t def;
    bool markdown = false;
    int i;
    if (argc == 1 && strcmp(argv[0], "--markdown") == 0) {
        markdown = true;
    } else if (argc != 0) {
        fprintf(stderr, "host_sim params: expected no argument or --markdown\n");
        return HS_EXIT_USAGE;
    }
    adse_params_default(&def);
    if (markdown) {
        printf("| key | member of adse_params_t | default | range | unit | meaning |\n");
        printf("|---|---|---|---|---|---|\n");
    }
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) print_row(&def, (adse_param_id_t)i, markdown);
    return 0;
}
