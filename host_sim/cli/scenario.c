/*
 * scenario.c - scenario documents (JSON, jansson) -> hs_scenario_t.
 *
 * Strict: unknown keys, wrong types and out-of-range values are errors that
 * name the source, the field, the value and what was expected. The readers
 * are in scenario_json.c, the agent parameters in scenario_params.c, the
 * built-in scenarios in builtins.c.
 */
#include "scenario.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario_gen.h"
#include "scenario_json.h"
#include "sparse_rigidity.h"

/* Element k of array `what` ("agents", "formation"): an object with only these keys. */
static int item_object(hs_json_ctx_t *c, json_t *a, const char *what, size_t k, const char *const *keys)
{
    char f[64];
    snprintf(f, sizeof f, "%s[%zu]", what, k);
    if (!json_is_object(a)) return hs_json_fail(c, f, "is %s, expected an object", hs_json_type_name(a));
    return hs_json_check_keys(c, a, f, keys);
}

/* Its position `key` [m]. */
static int item_vec3(hs_json_ctx_t *c, json_t *a, const char *what, size_t k, const char *key, double out[3])
{
    char f[64];
    snprintf(f, sizeof f, "%s[%zu].%s", what, k, key);
    return hs_json_get_vec3(c, a, key, f, out);
}

/* Its angle `key` [deg] into *rad. */
static int item_deg(hs_json_ctx_t *c, json_t *a, const char *what, size_t k, const char *key, double *rad)
{
    char f[64];
    double d = 0.0;
    snprintf(f, sizeof f, "%s[%zu].%s", what, k, key);
    if (hs_json_get_num(c, a, key, f, -360.0, 360.0, &d, true)) return -1;
    *rad = d * HS_DEG;
    return 0;
}

static int parse_agents(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = {"p", "psi_deg", "p_hat0", "psi_hat0_deg", NULL};
    json_t *arr = json_object_get(root, "agents");
    size_t k;
    if (arr == NULL || !json_is_array(arr)) {
        return hs_json_fail(c, "agents", "%s, expected an array of 2 to %d agent objects (or \"generate\")",
                            arr ? hs_json_type_name(arr) : "missing", ADSE_MAX_AGENTS);
    }
    if (json_array_size(arr) < 2 || json_array_size(arr) > ADSE_MAX_AGENTS) {
        return hs_json_fail(c, "agents", "has %zu agents, expected 2 to %d (ADSE_MAX_AGENTS of this build)",
                            json_array_size(arr), ADSE_MAX_AGENTS);
    }
    sc->n_agents = (int)json_array_size(arr);
    if (json_object_get(root, "n_agents") != NULL) {
        long long n = 0;
        if (hs_json_get_int(c, root, "n_agents", "n_agents", 2, ADSE_MAX_AGENTS, &n, true)) return -1;
        if (n != sc->n_agents)
            return hs_json_fail(c, "n_agents", "is %lld but \"agents\" has %d entries (omit it, or make them agree)", n,
                                sc->n_agents);
    }
    for (k = 0; k < json_array_size(arr); ++k) {
        json_t *a = json_array_get(arr, k);
        hs_agent_init_t *ai = &sc->agent[k];
        if (item_object(c, a, "agents", k, keys) || item_vec3(c, a, "agents", k, "p", ai->p_w) ||
            item_vec3(c, a, "agents", k, "p_hat0", ai->p_hat0) ||
            item_deg(c, a, "agents", k, "psi_deg", &ai->psi_rad) ||
            item_deg(c, a, "agents", k, "psi_hat0_deg", &ai->psi_hat0_rad))
            return -1;
    }
    return 0;
}

/* Some edge (i, j) whose reverse (j, i) is also an edge. */
static bool has_reciprocal(const hs_scenario_t *sc)
{
    int a, b;
    for (a = 0; a < sc->n_edges; ++a)
        for (b = 0; b < sc->n_edges; ++b)
            if (sc->edge[a].i == sc->edge[b].j && sc->edge[a].j == sc->edge[b].i) return true;
    return false;
}

static int parse_edges(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    json_t *arr = json_object_get(root, "edges");
    size_t k;
    int deg[ADSE_MAX_AGENTS];
    uint32_t nbrs[ADSE_MAX_AGENTS];
    memset(deg, 0, sizeof deg);
    memset(nbrs, 0, sizeof nbrs);
    if (arr == NULL || !json_is_array(arr) || json_array_size(arr) == 0 || json_array_size(arr) > HS_MAX_EDGES) {
        return hs_json_fail(c, "edges", "expected an array of 1 to %d [i, j] pairs", HS_MAX_EDGES);
    }
    sc->n_edges = (int)json_array_size(arr);
    for (k = 0; k < json_array_size(arr); ++k) {
        json_t *e = json_array_get(arr, k);
        char f[64];
        long long i, j;
        size_t m;
        snprintf(f, sizeof f, "edges[%zu]", k);
        if (!json_is_array(e) || json_array_size(e) != 2 || !json_is_integer(json_array_get(e, 0)) ||
            !json_is_integer(json_array_get(e, 1))) {
            return hs_json_fail(c, f, "expected a pair [i, j] of agent indices");
        }
        i = json_integer_value(json_array_get(e, 0));
        j = json_integer_value(json_array_get(e, 1));
        if (i < 0 || j < 0 || i >= sc->n_agents || j >= sc->n_agents || i == j) {
            return hs_json_fail(c, f, "[%lld, %lld]: expected two different agent indices in [0, %d]", i, j,
                                sc->n_agents - 1);
        }
        for (m = 0; m < k; ++m) {
            if (sc->edge[m].i == (adse_id_t)i && sc->edge[m].j == (adse_id_t)j) {
                return hs_json_fail(c, f, "[%lld, %lld] repeats edges[%zu]", i, j, m);
            }
        }
        sc->edge[k].i = (adse_id_t)i;
        sc->edge[k].j = (adse_id_t)j;
        nbrs[i] |= 1u << j;
        nbrs[j] |= 1u << i;
    }
    for (k = 0; k < (size_t)sc->n_agents; ++k) {
        uint32_t b = nbrs[k];
        while (b) {
            deg[k] += (int)(b & 1u);
            b >>= 1;
        }
        if (deg[k] > ADSE_MAX_NEIGHBORS) {
            char f[32];
            snprintf(f, sizeof f, "edges");
            return hs_json_fail(c, f,
                                "agent %zu has %d neighbours; this build supports at most %d (ADSE_MAX_NEIGHBORS, "
                                "lib/include/adse/config.h): expected fewer, or a build with more (make NBR=%d)",
                                k, deg[k], ADSE_MAX_NEIGHBORS, deg[k]);
        }
        if (deg[k] == 0) return hs_json_fail(c, "edges", "agent %zu has no neighbour", k);
    }
    return has_reciprocal(sc) ? 0
                              : hs_json_fail(c, "edges",
                                             "no reciprocal pair (i, j) and (j, i): the scale is estimated on "
                                             "reciprocal edges only, the team needs at least one");
}

/* The desired formation: one {"p": [x, y, z], "psi_deg": a} per agent. */
static int parse_formation(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = {"p", "psi_deg", NULL};
    json_t *arr = json_object_get(root, "formation");
    const bool needed = sc->params.motion == ADSE_MOTION_FORMATION || sc->params.motion == ADSE_MOTION_FORMATION_ACTIVE;
    size_t k;
    if (arr == NULL) {
        if (needed)
            return hs_json_fail(c, "formation",
                                "missing: motion \"formation\" and \"formation-active\" need the "
                                "desired formation, an array of %d {\"p\", \"psi_deg\"} objects",
                                sc->n_agents);
        return 0;
    }
    if (!needed) {
        return hs_json_fail(c, "formation",
                            "is given but unused: only motion \"formation\" and \"formation-active\" "
                            "use a desired formation");
    }
    if (!json_is_array(arr) || json_array_size(arr) != (size_t)sc->n_agents) {
        return hs_json_fail(c, "formation",
                            "is %s%s, expected an array of %d {\"p\", \"psi_deg\"} objects (one per agent)",
                            hs_json_type_name(arr), json_is_array(arr) ? " of the wrong length" : "", sc->n_agents);
    }
    for (k = 0; k < json_array_size(arr); ++k) {
        json_t *a = json_array_get(arr, k);
        hs_agent_init_t *ai = &sc->agent[k];
        if (item_object(c, a, "formation", k, keys) || item_vec3(c, a, "formation", k, "p", ai->p_des) ||
            item_deg(c, a, "formation", k, "psi_deg", &ai->psi_des_rad))
            return -1;
    }
    sc->has_formation = true;
    return 0;
}

/*
 * Infinitesimal bearing rigidity of the scenario's graph at the initial or
 * desired poses: the sparse, scale-invariant test (sparse_rigidity.h).
 */
static int check_ibr(hs_json_ctx_t *c, const hs_scenario_t *sc, bool desired, const char *field, const char *what)
{
    double p[ADSE_MAX_AGENTS][3], psi[ADSE_MAX_AGENTS];
    hs_pair_t e[HS_MAX_EDGES];
    hs_rig_result_t r;
    int k;
    for (k = 0; k < sc->n_agents; ++k) {
        memcpy(p[k], desired ? sc->agent[k].p_des : sc->agent[k].p_w, sizeof p[k]);
        psi[k] = desired ? sc->agent[k].psi_des_rad : sc->agent[k].psi_rad;
    }
    for (k = 0; k < sc->n_edges; ++k) {
        e[k].i = sc->edge[k].i;
        e[k].j = sc->edge[k].j;
    }
    if (hs_rigidity_check(&r, (const double(*)[3])p, psi, sc->n_agents, e, sc->n_edges, HS_RIG_TOL_DEFAULT) == 0)
        return 0;
    return hs_json_fail(c, field, "%s with these edges: %s", what, r.msg);
}

/* A name is the default output folder out/NAME: letters, digits, '.', '_' and '-', first a letter or digit
 * (no '/', no "..", no hidden or option-like name, nothing a shell or a CSV would need to quote). */
static bool safe_name(const char *s)
{
    size_t k;
    for (k = 0; s[k] != '\0'; ++k) {
        const char ch = s[k];
        const bool alnum = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9');
        if (!alnum && (k == 0 || (ch != '.' && ch != '_' && ch != '-'))) return false;
    }
    return k > 0;
}

/* name, description, motion */
static int parse_header(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    json_t *v = json_object_get(root, "name");
    const char *name = json_is_string(v) ? json_string_value(v) : "";
    if (!json_is_string(v))
        return hs_json_fail(c, "name", "is %s, expected a string", v != NULL ? hs_json_type_name(v) : "missing");
    if (json_string_length(v) >= sizeof sc->name || strlen(name) != json_string_length(v) || !safe_name(name)) {
        return hs_json_fail(c, "name",
                            "'%.80s': expected 1 to %zu of A-Z a-z 0-9 . _ -, the first a letter or digit (it names "
                            "the default output folder out/NAME)",
                            name, sizeof sc->name - 1);
    }
    snprintf(sc->name, sizeof sc->name, "%s", json_string_value(v));
    v = json_object_get(root, "description");
    if (v != NULL) {
        if (!json_is_string(v)) return hs_json_fail(c, "description", "is %s, expected a string", hs_json_type_name(v));
        snprintf(sc->description, sizeof sc->description, "%s", json_string_value(v));
    }
    v = json_object_get(root, "motion");
#define MOTIONS "\"active\", \"random\", \"formation\", \"formation-active\", \"hold\""
    if (v == NULL || !json_is_string(v)) return hs_json_fail(c, "motion", "expected one of " MOTIONS);
    if (strcmp(json_string_value(v), "active") == 0)
        sc->params.motion = ADSE_MOTION_ACTIVE;
    else if (strcmp(json_string_value(v), "random") == 0)
        sc->params.motion = ADSE_MOTION_RANDOM;
    else if (strcmp(json_string_value(v), "formation") == 0)
        sc->params.motion = ADSE_MOTION_FORMATION;
    else if (strcmp(json_string_value(v), "formation-active") == 0)
        sc->params.motion = ADSE_MOTION_FORMATION_ACTIVE;
    else if (strcmp(json_string_value(v), "hold") == 0)
        sc->params.motion = ADSE_MOTION_HOLD;
    else
        return hs_json_fail(c, "motion", "value \"%s\" is unknown, expected one of " MOTIONS, json_string_value(v));
#undef MOTIONS
    return 0;
}

/* duration_s, seed, tick_us, frame_us, log_every (with their defaults) */
static int parse_timing(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    long long ll;
    sc->duration_s = 20.0;
    if (hs_json_get_num(c, root, "duration_s", "duration_s", 0.002, 3600.0, &sc->duration_s, false)) return -1;
    ll = 1;
    if (hs_json_get_int(c, root, "seed", "seed", 0, 4294967295LL, &ll, false)) return -1;
    sc->seed = (uint64_t)ll;
    ll = 2000;
    if (hs_json_get_int(c, root, "tick_us", "tick_us", 100, 100000, &ll, false)) return -1;
    sc->tick_us = ll;
    ll = 20000;
    if (hs_json_get_int(c, root, "frame_us", "frame_us", 100, 1000000, &ll, false)) return -1;
    sc->frame_us = ll;
    if (sc->frame_us % sc->tick_us != 0) {
        return hs_json_fail(c, "frame_us", "value %lld is not a multiple of tick_us = %lld", (long long)sc->frame_us,
                            (long long)sc->tick_us);
    }
    ll = 5;
    if (hs_json_get_int(c, root, "log_every", "log_every", 1, 100000, &ll, false)) return -1;
    sc->log_every = (int)ll;
    return 0;
}

/* Largest team whose all-pairs scale error is checked every tick by default (2016 pairs). */
#define SCALE_EVERY_TICK_MAX_N 64

/* "metrics": global_every (default log_every), scale_every (default 1 up to 64 agents, else global_every). */
static int parse_metrics(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = {"global_every", "scale_every", NULL};
    json_t *v = json_object_get(root, "metrics");
    long long g = sc->log_every, s = -1;
    if (v != NULL) {
        if (!json_is_object(v)) return hs_json_fail(c, "metrics", "is %s, expected an object", hs_json_type_name(v));
        if (hs_json_check_keys(c, v, "metrics", keys) ||
            hs_json_get_int(c, v, "global_every", "metrics.global_every", 1, 1000000, &g, false) ||
            hs_json_get_int(c, v, "scale_every", "metrics.scale_every", 1, 1000000, &s, false))
            return -1;
    }
    sc->global_every = (int)g;
    sc->scale_every = s > 0 ? (int)s : sc->n_agents <= SCALE_EVERY_TICK_MAX_N ? 1 : sc->global_every;
    return 0;
}

/* An optional object section of root: NULL when absent (*bad 0), else checked against keys. */
static json_t *section(hs_json_ctx_t *c, json_t *root, const char *name, const char *const *keys, int *bad)
{
    json_t *v = json_object_get(root, name);
    *bad = 0;
    if (v == NULL) return NULL;
    if (!json_is_object(v))
        *bad = hs_json_fail(c, name, "is %s, expected an object", hs_json_type_name(v));
    else
        *bad = hs_json_check_keys(c, v, name, keys);
    return *bad ? NULL : v;
}

/* sensors, link, integrator (with their defaults) */
static int parse_models(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const sensor_keys[] = {
        "bearing_noise_deg", "velocity_noise_mps", "fov_half_angle_deg", "outlier_fraction",
        "detect_all",        "frame_dropout",      "occlusions",         NULL};
    static const char *const link_keys[] = {"latency_ticks", "latency_s", "jitter_s",      "loss",
                                            "burst_loss",    "duplicate", "bandwidth_Bps", "bandwidth_burst_B",
                                            "outages",       "reboots",   "frame_mtu",     NULL};
    static const char *const integ_keys[] = {"rtol", "atol", NULL};
    json_t *v;
    double d;
    int bad;
    if ((v = section(c, root, "sensors", sensor_keys, &bad)) != NULL) {
        d = 0.0;
        if (hs_json_get_num(c, v, "bearing_noise_deg", "sensors.bearing_noise_deg", 0.0, 10.0, &d, false)) return -1;
        sc->bearing_noise_rad = d * HS_DEG;
        if (hs_json_get_num(c, v, "velocity_noise_mps", "sensors.velocity_noise_mps", 0.0, 1.0, &sc->velocity_noise_mps,
                            false))
            return -1;
        d = 0.0;
        if (hs_json_get_num(c, v, "fov_half_angle_deg", "sensors.fov_half_angle_deg", 0.0, 180.0, &d, false)) return -1;
        sc->fov_half_angle_rad = d * HS_DEG;
        if (hs_scenario_parse_camera(c, sc, v)) return -1;
    }
    if (bad) return -1;
    if (hs_scenario_parse_randomize(c, sc, root) || hs_scenario_parse_clocks(c, sc, root)) return -1;
    v = section(c, root, "link", link_keys, &bad);
    if (bad || hs_scenario_parse_link(c, sc, v)) return -1;
    sc->rtol = 1e-6;
    sc->atol = 1e-8;
    if ((v = section(c, root, "integrator", integ_keys, &bad)) != NULL) {
        if (hs_json_get_num(c, v, "rtol", "integrator.rtol", 1e-12, 1e-2, &sc->rtol, false)) return -1;
        if (hs_json_get_num(c, v, "atol", "integrator.atol", 1e-14, 1e-2, &sc->atol, false)) return -1;
    }
    return bad;
}

static int parse_root(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = {"name",     "description", "motion",     "duration_s", "seed",      "tick_us",
                                       "frame_us", "log_every",   "n_agents",   "agents",     "edges",     "formation",
                                       "sensors",  "link",        "integrator", "params",     "randomize", "generate",
                                       "metrics",  "clocks",      NULL};
    if (!json_is_object(root)) return hs_json_fail(c, "(root)", "is %s, expected an object", hs_json_type_name(root));
    if (hs_json_check_keys(c, root, "", keys) || hs_gen_expand(c, root)) return -1;
    memset(sc, 0, sizeof *sc);
    adse_params_default(&sc->params);
    if (parse_header(c, sc, root) || parse_timing(c, sc, root)) return -1;
    if (parse_agents(c, sc, root) || parse_edges(c, sc, root) || parse_formation(c, sc, root)) return -1;
    if (parse_models(c, sc, root) || parse_metrics(c, sc, root) || hs_scenario_parse_params(c, sc, root)) return -1;
    sc->params.n_agents = (uint8_t)sc->n_agents;
    sc->params.tick_us = sc->tick_us;
    if (sc->params.max_dt_us < sc->tick_us) sc->params.max_dt_us = sc->tick_us;
    if (hs_scenario_check_params(c, sc)) return -1;
    /* A team that cannot be localized is a scenario error, not a result; so is
     * a desired formation that does not define a shape. */
    if (check_ibr(c, sc, false, "edges", "the initial framework")) return -1;
    if (sc->has_formation && check_ibr(c, sc, true, "formation", "the desired formation")) return -1;
    return 0;
}

int hs_scenario_parse_doc(hs_scenario_t *sc, json_t *root, const json_error_t *je, const char *source, char *err,
                          size_t errlen)
{
    hs_json_ctx_t c;
    int rc;
    if (root == NULL) {
        snprintf(err, errlen, "scenario %s: line %d, column %d: %s (expected a JSON object)", source, je->line,
                 je->column, je->text);
        return -1;
    }
    c.source = source;
    c.buf = err;
    c.len = errlen;
    c.failed = 0;
    rc = parse_root(&c, sc, root);
    json_decref(root);
    return rc;
}

int hs_scenario_load_string(hs_scenario_t *sc, const char *json, const char *source, char *err, size_t errlen)
{
    json_error_t je;
    return hs_scenario_parse_doc(sc, json_loads(json, JSON_REJECT_DUPLICATES, &je), &je, source, err, errlen);
}

int hs_scenario_load_file(hs_scenario_t *sc, const char *path, char *err, size_t errlen)
{
    json_error_t je;
    return hs_scenario_parse_doc(sc, json_load_file(path, JSON_REJECT_DUPLICATES, &je), &je, path, err, errlen);
}
