/*
 * scenario.c - scenario documents (JSON, jansson) -> hs_scenario_t.
 *
 * Strict: unknown keys, wrong types and out-of-range values are errors that
 * name the source, the field, the value and what was expected.
 */
#include "scenario.h"

#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adse/rigidity.h"

#define DEG (3.14159265358979323846 / 180.0)

/*
 * The paper's Fig. 2a is not given numerically. Ours: 6 agents in a generic
 * 3D configuration (2-3 m apart), 14 directed edges of which 5 reciprocal
 * (0-1, 1-2, 2-3, 3-4, 4-5), bearing rigid (lambda_6^B > 0, checked at load).
 * Initial estimate: the true shape scaled by 1.7 about agent 0, perturbed by
 * up to 0.4 m and 15 deg, so that every |chi-tilde(0)| >= 0.1 1/m.
 */
static const char BASE_JSON[] =
    "{"
    "\"duration_s\": 20.0, \"seed\": 1, \"tick_us\": 2000, \"frame_us\": 20000, \"log_every\": 25,"
    "\"agents\": ["
    " {\"p\": [0.0, 0.0, 1.0],  \"psi_deg\": 0,    \"p_hat0\": [0.3, -0.2, 1.9],  \"psi_hat0_deg\": 10},"
    " {\"p\": [2.0, 0.4, 1.3],  \"psi_deg\": 35,   \"p_hat0\": [3.4, 1.1, 2.0],   \"psi_hat0_deg\": 25},"
    " {\"p\": [1.4, 2.2, 0.7],  \"psi_deg\": -60,  \"p_hat0\": [2.6, 3.9, 1.3],   \"psi_hat0_deg\": -45},"
    " {\"p\": [-0.9, 1.8, 1.6], \"psi_deg\": 100,  \"p_hat0\": [-1.7, 2.8, 2.9],  \"psi_hat0_deg\": 115},"
    " {\"p\": [-1.6, -0.6, 0.9],\"psi_deg\": 170,  \"p_hat0\": [-2.4, -1.3, 1.4], \"psi_hat0_deg\": 160},"
    " {\"p\": [0.6, -2.0, 1.5], \"psi_deg\": -130, \"p_hat0\": [1.3, -3.6, 2.4],  \"psi_hat0_deg\": -118}"
    "],"
    "\"edges\": [[0,1],[1,0],[1,2],[2,1],[2,3],[3,2],[3,4],[4,3],[4,5],[5,4],"
    "            [0,2],[3,0],[5,0],[1,5],[2,4],[5,3]],"
    "\"sensors\": {\"bearing_noise_deg\": 0.0, \"velocity_noise_mps\": 0.0, \"fov_half_angle_deg\": 0.0},"
    "\"link\": {\"latency_ticks\": 1, \"loss\": 0.0, \"duplicate\": 0.0},"
    "\"integrator\": {\"rtol\": 1e-6, \"atol\": 1e-8}"
    "}";

/*
 * The paper's Fig. 2b (desired bearing formation of Sect. V-B) is not given
 * numerically either. Ours, for the same 16 edges: the initial shape with
 * four agents moved by 0.3-0.42 m (0: +x +z, 1: +y -z, 3: +x, 4: -z, 5: +x +y;
 * 2 stays), yaws as at the start; bearing rigid (lambda_6^B = 0.031, checked
 * at load), e_F(0) = 0.70. A gentle primary task, as in the paper's case 3:
 * the formation motion alone does not excite the SfM observers enough.
 */
static const char FORMATION_JSON[] =
    "["
    " {\"p\": [0.3, 0.0, 1.3],   \"psi_deg\": 0},"
    " {\"p\": [2.0, 0.7, 1.0],   \"psi_deg\": 35},"
    " {\"p\": [1.4, 2.2, 0.7],   \"psi_deg\": -60},"
    " {\"p\": [-0.6, 1.8, 1.6],  \"psi_deg\": 100},"
    " {\"p\": [-1.6, -0.6, 0.6], \"psi_deg\": 170},"
    " {\"p\": [0.9, -1.7, 1.5],  \"psi_deg\": -130}"
    "]";

typedef struct {
    const char *name;
    const char *motion;
    const char *description;
    double duration_s;          /* 0: the base's */
    const char *params_json;    /* NULL: paper defaults */
} builtin_t;

/*
 * paper-4 starts (15) at w_lambda(t0) = w_max = 0.6 rad/s (see adse/formation.h
 * on why w_lambda = 0 is a poor start). The formation runs last 30 s: the
 * gradient law's final approach has rate ~ k_F lambda_6^B = 0.12 1/s.
 */
static const builtin_t BUILTINS[] = {
    { "paper-1", "active", "Sect. V-A case 1: unconstrained active scale estimation, law (12)", 0.0, NULL },
    { "paper-2", "random", "Sect. V-A case 2: random motion at the same constant speed norm", 0.0, NULL },
    { "paper-3", "formation", "Sect. V-B case 3: bearing formation control only", 30.0, NULL },
    { "paper-4", "formation-active", "Sect. V-B case 4: formation control + null-space active perception (13)-(16)",
      30.0, "{\"w_lambda0\": 0.6}" },
    { "hold", "hold", "static team: localization from the initial estimate, no motion (no scale)", 0.0, NULL },
};
#define N_BUILTINS (sizeof BUILTINS / sizeof BUILTINS[0])

static const char *const BUILTIN_NAMES[] = { "paper-1", "paper-2", "paper-3", "paper-4", "hold", NULL };

const char *const *hs_scenario_builtin_names(void) { return BUILTIN_NAMES; }

static const builtin_t *find_builtin(const char *name)
{
    size_t k;
    for (k = 0; k < N_BUILTINS; ++k) {
        if (strcmp(BUILTINS[k].name, name) == 0) return &BUILTINS[k];
    }
    return NULL;
}

const char *hs_scenario_builtin_description(const char *name)
{
    const builtin_t *b = find_builtin(name);
    return b ? b->description : NULL;
}

/* ------------------------------------------------------------------ errors */

typedef struct {
    const char *source;
    char *buf;
    size_t len;
    int failed;
} ctx_t;

static int fail(ctx_t *c, const char *field, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (c->failed) return -1;
    c->failed = 1;
    n = snprintf(c->buf, c->len, "scenario %s: field '%s': ", c->source, field);
    if (n < 0 || (size_t)n >= c->len) return -1;
    va_start(ap, fmt);
    vsnprintf(c->buf + n, c->len - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER: return "an integer";
    case JSON_REAL: return "a number";
    case JSON_TRUE: case JSON_FALSE: return "a boolean";
    case JSON_NULL: return "null";
    }
    return "?";
}

/* Keys allowed in an object; anything else is a typo worth reporting. */
static int check_keys(ctx_t *c, json_t *obj, const char *where, const char *const *allowed)
{
    const char *key;
    json_t *v;
    json_object_foreach(obj, key, v) {
        int ok = 0, k;
        for (k = 0; allowed[k] != NULL; ++k) ok |= strcmp(key, allowed[k]) == 0;
        if (!ok) {
            char f[160];
            snprintf(f, sizeof f, "%s%s%s", where, where[0] ? "." : "", key);
            return fail(c, f, "unknown key (allowed here:%s%s...)", " ", allowed[0]);
        }
    }
    return 0;
}

static int get_num(ctx_t *c, json_t *obj, const char *key, const char *field, double lo, double hi, double *out,
                   bool required)
{
    json_t *v = json_object_get(obj, key);
    double x;
    if (v == NULL) {
        if (required) return fail(c, field, "missing (expected a number in [%g, %g])", lo, hi);
        return 0;
    }
    if (!json_is_number(v)) return fail(c, field, "is %s, expected a number in [%g, %g]", type_name(v), lo, hi);
    x = json_number_value(v);
    if (!isfinite(x) || x < lo || x > hi) return fail(c, field, "value %g is out of range, expected [%g, %g]", x, lo, hi);
    *out = x;
    return 0;
}

static int get_int(ctx_t *c, json_t *obj, const char *key, const char *field, long long lo, long long hi,
                   long long *out, bool required)
{
    json_t *v = json_object_get(obj, key);
    long long x;
    if (v == NULL) {
        if (required) return fail(c, field, "missing (expected an integer in [%lld, %lld])", lo, hi);
        return 0;
    }
    if (!json_is_integer(v)) return fail(c, field, "is %s, expected an integer in [%lld, %lld]", type_name(v), lo, hi);
    x = json_integer_value(v);
    if (x < lo || x > hi) return fail(c, field, "value %lld is out of range, expected [%lld, %lld]", x, lo, hi);
    *out = x;
    return 0;
}

static int get_vec3(ctx_t *c, json_t *obj, const char *key, const char *field, double out[3])
{
    json_t *v = json_object_get(obj, key);
    size_t k;
    if (v == NULL) return fail(c, field, "missing (expected an array of 3 numbers)");
    if (!json_is_array(v) || json_array_size(v) != 3) {
        return fail(c, field, "is %s%s, expected an array of 3 numbers", type_name(v),
                    json_is_array(v) ? " of the wrong length" : "");
    }
    for (k = 0; k < 3; ++k) {
        json_t *e = json_array_get(v, k);
        if (!json_is_number(e) || !isfinite(json_number_value(e)) || fabs(json_number_value(e)) > 1e4) {
            return fail(c, field, "element %zu is not a finite number within +-1e4 m", k);
        }
        out[k] = json_number_value(e);
    }
    return 0;
}

static int get_bool(ctx_t *c, json_t *obj, const char *key, const char *field, bool *out)
{
    json_t *v = json_object_get(obj, key);
    if (v == NULL) return 0;
    if (!json_is_boolean(v)) return fail(c, field, "is %s, expected true or false", type_name(v));
    *out = json_is_true(v);
    return 0;
}

/* ------------------------------------------------------------------ sections */

static int parse_agents(ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = { "p", "psi_deg", "p_hat0", "psi_hat0_deg", NULL };
    json_t *arr = json_object_get(root, "agents");
    size_t k;
    if (arr == NULL || !json_is_array(arr)) {
        return fail(c, "agents", "%s, expected an array of 2 to %d agent objects", arr ? type_name(arr) : "missing",
                    ADSE_MAX_AGENTS);
    }
    if (json_array_size(arr) < 2 || json_array_size(arr) > ADSE_MAX_AGENTS) {
        return fail(c, "agents", "has %zu agents, expected 2 to %d", json_array_size(arr), ADSE_MAX_AGENTS);
    }
    sc->n_agents = (int)json_array_size(arr);
    for (k = 0; k < json_array_size(arr); ++k) {
        json_t *a = json_array_get(arr, k);
        hs_agent_init_t *ai = &sc->agent[k];
        char f[64];
        double d = 0.0;
        snprintf(f, sizeof f, "agents[%zu]", k);
        if (!json_is_object(a)) return fail(c, f, "is %s, expected an object", type_name(a));
        if (check_keys(c, a, f, keys)) return -1;
        snprintf(f, sizeof f, "agents[%zu].p", k);
        if (get_vec3(c, a, "p", f, ai->p_w)) return -1;
        snprintf(f, sizeof f, "agents[%zu].p_hat0", k);
        if (get_vec3(c, a, "p_hat0", f, ai->p_hat0)) return -1;
        snprintf(f, sizeof f, "agents[%zu].psi_deg", k);
        if (get_num(c, a, "psi_deg", f, -360.0, 360.0, &d, true)) return -1;
        ai->psi_rad = d * DEG;
        snprintf(f, sizeof f, "agents[%zu].psi_hat0_deg", k);
        if (get_num(c, a, "psi_hat0_deg", f, -360.0, 360.0, &d, true)) return -1;
        ai->psi_hat0_rad = d * DEG;
    }
    return 0;
}

static int parse_edges(ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    json_t *arr = json_object_get(root, "edges");
    size_t k;
    int deg[ADSE_MAX_AGENTS];
    uint32_t nbrs[ADSE_MAX_AGENTS];
    memset(deg, 0, sizeof deg);
    memset(nbrs, 0, sizeof nbrs);
    if (arr == NULL || !json_is_array(arr) || json_array_size(arr) == 0 || json_array_size(arr) > HS_MAX_EDGES) {
        return fail(c, "edges", "expected an array of 1 to %d [i, j] pairs", HS_MAX_EDGES);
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
            return fail(c, f, "expected a pair [i, j] of agent indices");
        }
        i = json_integer_value(json_array_get(e, 0));
        j = json_integer_value(json_array_get(e, 1));
        if (i < 0 || j < 0 || i >= sc->n_agents || j >= sc->n_agents || i == j) {
            return fail(c, f, "[%lld, %lld]: expected two different agent indices in [0, %d]", i, j, sc->n_agents - 1);
        }
        for (m = 0; m < k; ++m) {
            if (sc->edge[m].i == (uint8_t)i && sc->edge[m].j == (uint8_t)j) {
                return fail(c, f, "[%lld, %lld] repeats edges[%zu]", i, j, m);
            }
        }
        sc->edge[k].i = (uint8_t)i;
        sc->edge[k].j = (uint8_t)j;
        nbrs[i] |= 1u << j;
        nbrs[j] |= 1u << i;
    }
    for (k = 0; k < (size_t)sc->n_agents; ++k) {
        uint32_t b = nbrs[k];
        while (b) { deg[k] += (int)(b & 1u); b >>= 1; }
        if (deg[k] > ADSE_MAX_NEIGHBORS) {
            char f[32];
            snprintf(f, sizeof f, "edges");
            return fail(c, f, "agent %zu has %d neighbours, at most %d are supported (ADSE_MAX_NEIGHBORS)", k, deg[k],
                        ADSE_MAX_NEIGHBORS);
        }
        if (deg[k] == 0) return fail(c, "edges", "agent %zu has no neighbour", k);
    }
    return 0;
}

static int parse_params(ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = { "k_L", "k_d", "alpha", "h", "p", "k_nu", "nu_star", "k_lambda",
                                        "consensus_gamma", "consensus_gamma_outer", "consensus_k_p", "consensus_k_i",
                                        "predict_bearings",
                                        "random_turn", "lambda_floor", "chi_min", "chi_max", "k_F", "u_F_max", "k_w", "gamma",
                                        "k_lambda_w", "w_lambda_max", "w_lambda0", "E_lo", "E_hi", NULL };
    json_t *o = json_object_get(root, "params");
    adse_params_t *p = &sc->params;
    double d;
    if (o == NULL) return 0;
    if (!json_is_object(o)) return fail(c, "params", "is %s, expected an object", type_name(o));
    if (check_keys(c, o, "params", keys)) return -1;
#define NUM(key, lo, hi, dst) \
    do { d = (double)(dst); if (get_num(c, o, key, "params." key, lo, hi, &d, false)) return -1; dst = (adse_real_t)d; } while (0)
    NUM("k_L", 0.0, 1e4, p->loc.k_L);
    NUM("k_d", 0.0, 1e3, p->loc.k_d);
    NUM("alpha", 1e-6, 1e4, p->sfm.alpha);
    NUM("h", 1e-6, 1e4, p->sfm.h);
    NUM("p", -50.0, -0.1, p->p);
    NUM("k_nu", 0.0, 1e3, p->active.k_nu);
    NUM("nu_star", 1e-4, 100.0, p->active.nu_star);
    NUM("k_lambda", 0.0, 1e3, p->active.k_lambda);
    NUM("consensus_gamma", 1e-3, 1e3, p->cons.gamma);
    NUM("consensus_gamma_outer", 1e-3, 1e3, p->cons_outer.gamma);
    NUM("consensus_k_p", 0.0, 1e3, p->cons.k_p);
    NUM("consensus_k_i", 0.0, 1e3, p->cons.k_i);
    /* k_p and k_i are shared by both consensus gain sets */
    p->cons_outer.k_p = p->cons.k_p;
    p->cons_outer.k_i = p->cons.k_i;
    NUM("random_turn", 0.0, 100.0, p->random_turn);
    NUM("lambda_floor", 1e-12, 1.0, p->lambda_floor);
    NUM("chi_min", 1e-6, 100.0, p->sfm.chi_min);
    NUM("chi_max", 1e-6, 1e3, p->sfm.chi_max);
    NUM("k_F", 1e-6, 1e3, p->k_F);
    NUM("u_F_max", 1e-3, 100.0, p->u_F_max);
    NUM("k_w", 1e-6, 1e3, p->nullspace.k_w);
    NUM("gamma", 1e-9, 1e3, p->nullspace.gamma);
    NUM("k_lambda_w", 1e-9, 1e3, p->nullspace.k_lambda);
    NUM("w_lambda_max", 1e-6, 100.0, p->nullspace.w_max);
    NUM("w_lambda0", -100.0, 100.0, p->nullspace.w0);
    NUM("E_lo", 0.0, 1e3, p->E_lo);
    NUM("E_hi", 1e-12, 1e3, p->E_hi);
#undef NUM
    if (!(p->E_hi > p->E_lo)) {
        return fail(c, "params.E_hi", "value %g is not above E_lo = %g (k_E of (16) maps [E_lo, E_hi] to [0, 1])",
                    (double)p->E_hi, (double)p->E_lo);
    }
    if (get_bool(c, o, "predict_bearings", "params.predict_bearings", &p->predict_bearings)) return -1;
    return 0;
}

/* The desired formation: one {"p": [x, y, z], "psi_deg": a} per agent. */
static int parse_formation(ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = { "p", "psi_deg", NULL };
    json_t *arr = json_object_get(root, "formation");
    const bool needed = sc->params.motion == ADSE_MOTION_FORMATION || sc->params.motion == ADSE_MOTION_FORMATION_ACTIVE;
    size_t k;
    if (arr == NULL) {
        if (needed) return fail(c, "formation", "missing: motion \"formation\" and \"formation-active\" need the "
                                "desired formation, an array of %d {\"p\", \"psi_deg\"} objects", sc->n_agents);
        return 0;
    }
    if (!needed) {
        return fail(c, "formation", "is given but unused: only motion \"formation\" and \"formation-active\" "
                    "use a desired formation");
    }
    if (!json_is_array(arr) || json_array_size(arr) != (size_t)sc->n_agents) {
        return fail(c, "formation", "is %s%s, expected an array of %d {\"p\", \"psi_deg\"} objects (one per agent)",
                    type_name(arr), json_is_array(arr) ? " of the wrong length" : "", sc->n_agents);
    }
    for (k = 0; k < json_array_size(arr); ++k) {
        json_t *a = json_array_get(arr, k);
        hs_agent_init_t *ai = &sc->agent[k];
        char f[64];
        double d = 0.0;
        snprintf(f, sizeof f, "formation[%zu]", k);
        if (!json_is_object(a)) return fail(c, f, "is %s, expected an object", type_name(a));
        if (check_keys(c, a, f, keys)) return -1;
        snprintf(f, sizeof f, "formation[%zu].p", k);
        if (get_vec3(c, a, "p", f, ai->p_des)) return -1;
        snprintf(f, sizeof f, "formation[%zu].psi_deg", k);
        if (get_num(c, a, "psi_deg", f, -360.0, 360.0, &d, true)) return -1;
        ai->psi_des_rad = d * DEG;
    }
    sc->has_formation = true;
    return 0;
}

/* Infinitesimal bearing rigidity of the scenario's graph at the initial or desired poses. */
static int check_ibr(ctx_t *c, const hs_scenario_t *sc, bool desired, const char *field, const char *what)
{
    adse_vec3_t p[ADSE_MAX_AGENTS];
    adse_real_t psi[ADSE_MAX_AGENTS];
    const size_t work_len = ADSE_RIGIDITY_WORK_LEN(ADSE_MAX_AGENTS, HS_MAX_EDGES);
    adse_real_t *work = malloc(work_len * sizeof *work);
    adse_rigidity_info_t info;
    adse_status_t st;
    int k;
    if (work == NULL) return fail(c, field, "out of memory for the rigidity check");
    for (k = 0; k < sc->n_agents; ++k) {
        const double *x = desired ? sc->agent[k].p_des : sc->agent[k].p_w;
        p[k] = adse_v3((adse_real_t)x[0], (adse_real_t)x[1], (adse_real_t)x[2]);
        psi[k] = (adse_real_t)(desired ? sc->agent[k].psi_des_rad : sc->agent[k].psi_rad);
    }
    st = adse_rigidity_analyze(&info, p, psi, sc->n_agents, sc->edge, sc->n_edges, ADSE_R(1e-5), work, work_len);
    free(work);
    if (st < 0 || !info.ibr) {
        return fail(c, field, "%s is not infinitesimally bearing rigid with these edges (rank %d, expected %d)", what,
                    info.rank, 4 * sc->n_agents - 5);
    }
    return 0;
}

static int parse_root(ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = { "name", "description", "motion", "duration_s", "seed", "tick_us", "frame_us",
                                        "log_every", "agents", "edges", "formation", "sensors", "link", "integrator",
                                        "params", NULL };
    static const char *const sensor_keys[] = { "bearing_noise_deg", "velocity_noise_mps", "fov_half_angle_deg", NULL };
    static const char *const link_keys[] = { "latency_ticks", "loss", "duplicate", NULL };
    static const char *const integ_keys[] = { "rtol", "atol", NULL };
    json_t *v;
    long long ll;
    double d;

    if (!json_is_object(root)) return fail(c, "(root)", "is %s, expected an object", type_name(root));
    if (check_keys(c, root, "", keys)) return -1;

    memset(sc, 0, sizeof *sc);
    adse_params_default(&sc->params);
    v = json_object_get(root, "name");
    if (v == NULL || !json_is_string(v) || json_string_length(v) == 0 || json_string_length(v) >= sizeof sc->name) {
        return fail(c, "name", "expected a non-empty string of at most %zu characters", sizeof sc->name - 1);
    }
    snprintf(sc->name, sizeof sc->name, "%s", json_string_value(v));
    v = json_object_get(root, "description");
    if (v != NULL) {
        if (!json_is_string(v)) return fail(c, "description", "is %s, expected a string", type_name(v));
        snprintf(sc->description, sizeof sc->description, "%s", json_string_value(v));
    }
    v = json_object_get(root, "motion");
#define MOTIONS "\"active\", \"random\", \"formation\", \"formation-active\", \"hold\""
    if (v == NULL || !json_is_string(v)) return fail(c, "motion", "expected one of " MOTIONS);
    if (strcmp(json_string_value(v), "active") == 0) sc->params.motion = ADSE_MOTION_ACTIVE;
    else if (strcmp(json_string_value(v), "random") == 0) sc->params.motion = ADSE_MOTION_RANDOM;
    else if (strcmp(json_string_value(v), "formation") == 0) sc->params.motion = ADSE_MOTION_FORMATION;
    else if (strcmp(json_string_value(v), "formation-active") == 0) sc->params.motion = ADSE_MOTION_FORMATION_ACTIVE;
    else if (strcmp(json_string_value(v), "hold") == 0) sc->params.motion = ADSE_MOTION_HOLD;
    else return fail(c, "motion", "value \"%s\" is unknown, expected one of " MOTIONS, json_string_value(v));
#undef MOTIONS

    sc->duration_s = 20.0;
    if (get_num(c, root, "duration_s", "duration_s", 0.002, 3600.0, &sc->duration_s, false)) return -1;
    ll = 1;
    if (get_int(c, root, "seed", "seed", 0, 4294967295LL, &ll, false)) return -1;
    sc->seed = (uint64_t)ll;
    ll = 2000;
    if (get_int(c, root, "tick_us", "tick_us", 100, 100000, &ll, false)) return -1;
    sc->tick_us = ll;
    ll = 20000;
    if (get_int(c, root, "frame_us", "frame_us", 100, 1000000, &ll, false)) return -1;
    sc->frame_us = ll;
    if (sc->frame_us % sc->tick_us != 0) {
        return fail(c, "frame_us", "value %lld is not a multiple of tick_us = %lld", (long long)sc->frame_us,
                    (long long)sc->tick_us);
    }
    ll = 5;
    if (get_int(c, root, "log_every", "log_every", 1, 100000, &ll, false)) return -1;
    sc->log_every = (int)ll;
    if (parse_agents(c, sc, root) || parse_edges(c, sc, root) || parse_formation(c, sc, root)) return -1;

    v = json_object_get(root, "sensors");
    if (v != NULL) {
        if (!json_is_object(v)) return fail(c, "sensors", "is %s, expected an object", type_name(v));
        if (check_keys(c, v, "sensors", sensor_keys)) return -1;
        d = 0.0;
        if (get_num(c, v, "bearing_noise_deg", "sensors.bearing_noise_deg", 0.0, 10.0, &d, false)) return -1;
        sc->bearing_noise_rad = d * DEG;
        if (get_num(c, v, "velocity_noise_mps", "sensors.velocity_noise_mps", 0.0, 1.0, &sc->velocity_noise_mps,
                    false)) return -1;
        d = 0.0;
        if (get_num(c, v, "fov_half_angle_deg", "sensors.fov_half_angle_deg", 0.0, 180.0, &d, false)) return -1;
        sc->fov_half_angle_rad = d * DEG;
    }
    sc->link.latency_ticks = 1;
    v = json_object_get(root, "link");
    if (v != NULL) {
        if (!json_is_object(v)) return fail(c, "link", "is %s, expected an object", type_name(v));
        if (check_keys(c, v, "link", link_keys)) return -1;
        ll = 1;
        if (get_int(c, v, "latency_ticks", "link.latency_ticks", 1, 50, &ll, false)) return -1;
        sc->link.latency_ticks = (int)ll;
        if (get_num(c, v, "loss", "link.loss", 0.0, 0.99, &sc->link.loss, false)) return -1;
        if (get_num(c, v, "duplicate", "link.duplicate", 0.0, 0.99, &sc->link.duplicate, false)) return -1;
    }
    sc->rtol = 1e-6;
    sc->atol = 1e-8;
    v = json_object_get(root, "integrator");
    if (v != NULL) {
        if (!json_is_object(v)) return fail(c, "integrator", "is %s, expected an object", type_name(v));
        if (check_keys(c, v, "integrator", integ_keys)) return -1;
        if (get_num(c, v, "rtol", "integrator.rtol", 1e-12, 1e-2, &sc->rtol, false)) return -1;
        if (get_num(c, v, "atol", "integrator.atol", 1e-14, 1e-2, &sc->atol, false)) return -1;
    }
    if (parse_params(c, sc, root)) return -1;
    sc->params.n_agents = (uint8_t)sc->n_agents;
    sc->params.tick_us = sc->tick_us;
    if (sc->params.max_dt_us < sc->tick_us) sc->params.max_dt_us = sc->tick_us;
    if (adse_params_check(&sc->params) != ADSE_OK) {
        return fail(c, "params", "the combination is rejected by adse_params_check (e.g. consensus gains unstable "
                    "for tick_us = %lld, or chi_min >= chi_max)", (long long)sc->tick_us);
    }
    /* A team that cannot be localized is a scenario error, not a result; so is
     * a desired formation that does not define a shape. */
    if (check_ibr(c, sc, false, "edges", "the initial framework")) return -1;
    if (sc->has_formation && check_ibr(c, sc, true, "formation", "the desired formation")) return -1;
    return 0;
}

/* Parse a loaded document (root may be NULL: je then says why) and release it. */
static int parse_doc(hs_scenario_t *sc, json_t *root, const json_error_t *je, const char *source, char *err,
                     size_t errlen)
{
    ctx_t c;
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
    return parse_doc(sc, json_loads(json, JSON_REJECT_DUPLICATES, &je), &je, source, err, errlen);
}

int hs_scenario_load_file(hs_scenario_t *sc, const char *path, char *err, size_t errlen)
{
    json_error_t je;
    return parse_doc(sc, json_load_file(path, JSON_REJECT_DUPLICATES, &je), &je, path, err, errlen);
}

/* Built-in = base configuration + name, motion and description. */
static json_t *builtin_doc(const builtin_t *b)
{
    json_error_t je;
    json_t *root = json_loads(BASE_JSON, 0, &je);
    if (root == NULL) return NULL;
    json_object_set_new(root, "name", json_string(b->name));
    json_object_set_new(root, "description", json_string(b->description));
    json_object_set_new(root, "motion", json_string(b->motion));
    if (b->duration_s > 0.0) json_object_set_new(root, "duration_s", json_real(b->duration_s));
    if (strncmp(b->motion, "formation", 9) == 0) {
        json_t *f = json_loads(FORMATION_JSON, 0, &je);
        if (f == NULL) { json_decref(root); return NULL; }
        json_object_set_new(root, "formation", f);
    }
    if (b->params_json != NULL) {
        json_t *f = json_loads(b->params_json, 0, &je);
        if (f == NULL) { json_decref(root); return NULL; }
        json_object_set_new(root, "params", f);
    }
    return root;
}

int hs_scenario_load_builtin(hs_scenario_t *sc, const char *name, char *err, size_t errlen)
{
    const builtin_t *b = find_builtin(name);
    json_error_t je;
    if (b == NULL) {
        snprintf(err, errlen, "scenario '%s': unknown built-in scenario (expected one of: paper-1, paper-2, paper-3, paper-4, hold; "
                 "see 'host_sim list', or pass a JSON file with --scenario-file)", name);
        return -1;
    }
    memset(&je, 0, sizeof je);
    snprintf(je.text, sizeof je.text, "internal error: the built-in base JSON does not parse");
    return parse_doc(sc, builtin_doc(b), &je, name, err, errlen);
}

const char *hs_scenario_builtin_json(const char *name)
{
    /* Returned text is owned by the caller's process lifetime (one show per run). */
    const builtin_t *b = find_builtin(name);
    json_t *root;
    char *s;
    if (b == NULL || (root = builtin_doc(b)) == NULL) return NULL;
    s = json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER);
    json_decref(root);
    return s;
}
