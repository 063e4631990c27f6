/*
 * scenario_params.c - the "params" object of a scenario: overrides of the
 * agent parameters, one key per row of lib's parameter table (adse/params.h).
 * Keys, types, ranges and units all come from the table: a new parameter
 * needs no edit here.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "scenario_json.h"

/* Rows a scenario sets through its own fields (agents, motion, tick_us), not in "params". */
bool hs_param_is_scenario_level(adse_param_id_t id)
{
    return id == ADSE_PARAM_top_n_agents || id == ADSE_PARAM_top_motion || id == ADSE_PARAM_top_tick_us;
}

static int unknown_key(hs_json_ctx_t *c, const char *key)
{
    char keys[2048], field[160];
    size_t len = 0;
    int i;
    keys[0] = '\0';
    for (i = 0; i < ADSE_PARAM_COUNT; ++i) {
        const adse_param_id_t id = (adse_param_id_t)i;
        int n;
        if (hs_param_is_scenario_level(id)) continue;
        n = snprintf(keys + len, sizeof keys - len, "%s%s", len ? ", " : "", adse_param_desc(id)->key);
        if (n < 0 || (size_t)n >= sizeof keys - len) break;
        len += (size_t)n;
    }
    snprintf(field, sizeof field, "params.%s", key);
    return hs_json_fail(c, field, "is not a parameter; expected one of: %s (`host_sim params` lists them with units)",
                        keys);
}

/* x as the row stores it: a REAL row holds adse_real_t, whose rounding of a documented end (0.1,
 * 1e-7 in float) may lie on either side of the double x; the range check compares what the
 * agent will see, so both ends printed by `host_sim params` are accepted (before: the min of 9
 * rows, e.g. bearing_norm_tol 1e-07, was refused as outside [1e-07, 0.25]). */
static double stored(const adse_param_info_t *r, double x)
{
    if (r->type != ADSE_PT_REAL || !(fabs(x) <= (double)FLT_MAX)) return x;
    return (double)(adse_real_t)x;
}

/* One value v of row id into *p, checked against the row's type and range. */
static int set_row(hs_json_ctx_t *c, adse_params_t *p, adse_param_id_t id, json_t *v)
{
    const adse_param_info_t *r = adse_param_info(id);
    const adse_param_desc_t *d = adse_param_desc(id);
    char field[160];
    double x;
    snprintf(field, sizeof field, "params.%s", d->key);
    if (r->type == ADSE_PT_BOOL) {
        if (!json_is_boolean(v)) return hs_json_fail(c, field, "is %s, expected true or false", hs_json_type_name(v));
        adse_param_set(p, id, json_is_true(v) ? 1.0 : 0.0);
        return 0;
    }
    if (!json_is_number(v)) return hs_json_fail(c, field, "is %s, expected a number", hs_json_type_name(v));
    x = json_number_value(v);
    if (!isfinite(x) || stored(r, x) < (double)r->min || stored(r, x) > (double)r->max) {
        return hs_json_fail(c, field, "value %g is outside [%g, %g] %s (%s)", x, (double)r->min, (double)r->max,
                            d->unit, d->doc);
    }
    if (r->type != ADSE_PT_REAL && x != floor(x)) {
        return hs_json_fail(c, field, "value %g is not an integer (%s)", x, d->doc);
    }
    adse_param_set(p, id, x);
    return 0;
}

int hs_scenario_parse_params(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    json_t *o = json_object_get(root, "params");
    const char *key;
    json_t *v;
    /* The agents are told the camera's noise unless params says otherwise
     * (sensors were parsed before): adse/sfm.h, "Under noise". */
    sc->params.sfm.sigma_b = (adse_real_t)sc->bearing_noise_rad;
    /* and its field of view (adse/agent.h, 'Field of view') */
    sc->params.camera_fov_rad = (adse_real_t)sc->fov_half_angle_rad;
    if (o == NULL) return 0;
    if (!json_is_object(o)) return hs_json_fail(c, "params", "is %s, expected an object", hs_json_type_name(o));
    json_object_foreach(o, key, v)
    {
        const adse_param_id_t id = adse_param_find(key);
        if (id == ADSE_PARAM_COUNT) return unknown_key(c, key);
        if (hs_param_is_scenario_level(id)) {
            char field[160];
            snprintf(field, sizeof field, "params.%s", key);
            return hs_json_fail(c, field,
                                "is set by the scenario itself (its agents, motion and tick_us), not in params");
        }
        if (set_row(c, &sc->params, id, v)) return -1;
    }
    return 0;
}

int hs_scenario_check_params(hs_json_ctx_t *c, const hs_scenario_t *sc)
{
    adse_param_id_t bad;
    char field[160];
    if (adse_params_check_field(&sc->params, &bad) == ADSE_OK) return 0;
    snprintf(field, sizeof field, "params.%s", adse_param_desc(bad)->key);
    return hs_json_fail(c, field, "value %g is rejected: %s (tick_us = %lld)", adse_param_get(&sc->params, bad),
                        adse_params_relation(bad), (long long)sc->tick_us);
}
