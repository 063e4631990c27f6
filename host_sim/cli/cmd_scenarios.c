/*
 * cmd_scenarios.c - `host_sim list` and `host_sim show NAME` (see commands.h).
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_run.h"
#include "commands.h"
#include "json_out.h"
#include "scenario.h"
#include "scenario_json.h"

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

/* A parameter that follows the camera unless params gives it (scenario_params.c) and equals it:
 * not written, so that an edited sensors section still carries it. */
static bool follows_camera(const hs_scenario_t *sc, adse_param_id_t id, double v)
{
    if (id == ADSE_PARAM_sfm_sigma_b) return v == (double)(adse_real_t)sc->bearing_noise_rad;
    if (id == ADSE_PARAM_top_camera_fov_rad) return v == (double)(adse_real_t)sc->fov_half_angle_rad;
    return false;
}

/* Every agent parameter a scenario may set (the rows not set by the scenario itself), with sc's
 * values; but those that follow the camera (bearing_sigma_rad, camera_fov_half_angle_rad) only
 * where they differ from it. */
static json_t *all_params(const hs_scenario_t *sc)
{
    json_t *o = json_object();
    int i;
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
        const adse_param_id_t id = (adse_param_id_t)i;
        const adse_param_info_t *r = adse_param_info(id);
        const double v = adse_param_get(&sc->params, id);
        char s[40];
        if (hs_param_is_scenario_level(id) || follows_camera(sc, id, v)) continue;
        if (r->type == ADSE_PT_BOOL) {
            json_object_set_new(o, adse_param_desc(id)->key, json_boolean(v != 0.0));
        } else if (r->type == ADSE_PT_REAL) {
            /* the shortest decimal of the parameter's own precision */
            hs_json_shortest(v, sizeof(adse_real_t) == sizeof(float), s, sizeof s);
            json_object_set_new(o, adse_param_desc(id)->key, json_real(strtod(s, NULL)));
        } else {
            json_object_set_new(o, adse_param_desc(id)->key, json_integer((json_int_t)v));
        }
    }
    return o;
}

/* The built-in's document with n_agents and every parameter (the defaults included). */
static json_t *full_doc(const char *name, const hs_scenario_t *sc)
{
    json_t *doc = hs_scenario_builtin_doc(name), *out = json_object(), *v;
    const char *key;
    static const char *const head[] = {"name", "description", "motion", NULL};
    int k;
    if (doc == NULL) return NULL;
    for (k = 0; head[k] != NULL; ++k)
        if ((v = json_object_get(doc, head[k])) != NULL) json_object_set(out, head[k], v);
    json_object_foreach(doc, key, v)
    {
        if (strcmp(key, "agents") == 0) json_object_set_new(out, "n_agents", json_integer(sc->n_agents));
        if (strcmp(key, "params") != 0 && json_object_get(out, key) == NULL) json_object_set(out, key, v);
    }
    json_object_set_new(out, "params", all_params(sc));
    json_decref(doc);
    return out;
}

int hs_cmd_show(int argc, char **argv)
{
    static hs_scenario_t sc;
    char err[1024];
    json_t *doc;
    int rc;
    if (argc != 1 || hs_scenario_load_builtin(&sc, argv[0], err, sizeof err) != 0) {
        fprintf(stderr, "host_sim show: expected one built-in scenario name (see 'host_sim list')\n");
        return HS_EXIT_USAGE;
    }
    doc = full_doc(argv[0], &sc);
    rc = doc != NULL ? hs_json_print(stdout, doc) : -1;
    json_decref(doc);
    if (rc != 0) fprintf(stderr, "host_sim show: out of memory\n");
    return rc != 0 ? HS_EXIT_FAIL : 0;
}
