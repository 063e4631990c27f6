/*
 * scenario_gen.c - the team of a "generate" object: layouts, yaws, and the
 * expansion into the scenario format (see scenario_gen.h; the graphs and the
 * CSV reader are in scenario_gen_graph.c).
 */
#include "scenario_gen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"
#include "scenario_gen_int.h"

#define GEN_PURPOSE_LAYOUT 0x474c4159ull /* "GLAY" */
#define GEN_PURPOSE_YAW 0x47594157ull    /* "GYAW" */
#define GEN_MAX_AGENTS 10000
#define GEN_DRAWS_PER_AGENT 1000

static const double PI = 3.14159265358979323846;

/* lay's optional center_m (default 0) and jitter_m (default 0). */
static int layout_common(hs_json_ctx_t *c, json_t *lay, double center[3], double *jitter)
{
    center[0] = center[1] = center[2] = 0.0;
    *jitter = 0.0;
    if (json_object_get(lay, "center_m") != NULL &&
        hs_json_get_vec3(c, lay, "center_m", "generate.layout.center_m", center))
        return -1;
    return hs_json_get_num(c, lay, "jitter_m", "generate.layout.jitter_m", 0.0, 1e3, jitter, false);
}

/* Uniform in the box, each agent at least min_sep_m from those placed before (dart throwing). */
static int layout_random(hs_json_ctx_t *c, json_t *lay, hs_gen_team_t *t, rng_t *r)
{
    double box[3], sep = 0.0;
    long long draws = 0, max_draws = (long long)t->n * GEN_DRAWS_PER_AGENT;
    int k, m, a;
    if (hs_json_get_vec3(c, lay, "box_m", "generate.layout.box_m", box)) return -1;
    if (!(box[0] > 0.0 && box[1] > 0.0 && box[2] >= 0.0))
        return hs_json_fail(c, "generate.layout.box_m", "[%g, %g, %g]: expected x and y > 0 and z >= 0 m", box[0],
                            box[1], box[2]);
    if (hs_json_get_num(c, lay, "min_sep_m", "generate.layout.min_sep_m", 0.0, 1e3, &sep, false)) return -1;
    for (k = 0; k < t->n; ++k) {
        int ok = 0;
        while (!ok) {
            if (draws++ >= max_draws)
                return hs_json_fail(c, "generate.layout.min_sep_m",
                                    "value %g m: agent %d of %d found no place in the box [%g, %g, %g] m after %lld "
                                    "draws (expected a smaller separation or a larger box)",
                                    sep, k, t->n, box[0], box[1], box[2], max_draws);
            for (a = 0; a < 3; ++a) t->p[k][a] = (rng_uniform(r) - 0.5) * box[a];
            for (ok = 1, m = 0; m < k && ok; ++m) {
                const double dx = t->p[k][0] - t->p[m][0], dy = t->p[k][1] - t->p[m][1], dz = t->p[k][2] - t->p[m][2];
                ok = dx * dx + dy * dy + dz * dz >= sep * sep;
            }
        }
    }
    return 0;
}

/* nx x ny x nz points spacing_m apart, x fastest; dims default: the smallest cube that holds n. */
static int layout_grid(hs_json_ctx_t *c, json_t *lay, hs_gen_team_t *t)
{
    double h = 0.0;
    long long d[3];
    json_t *dims = json_object_get(lay, "dims");
    int k, a;
    if (hs_json_get_num(c, lay, "spacing_m", "generate.layout.spacing_m", 1e-3, 1e3, &h, true)) return -1;
    d[0] = d[1] = d[2] = (long long)ceil(cbrt((double)t->n) - 1e-9);
    if (dims != NULL) {
        if (!json_is_array(dims) || json_array_size(dims) != 3)
            return hs_json_fail(c, "generate.layout.dims", "is %s, expected [nx, ny, nz] (integers >= 1)",
                                hs_json_type_name(dims));
        for (a = 0; a < 3; ++a) {
            json_t *v = json_array_get(dims, (size_t)a);
            d[a] = json_is_integer(v) ? json_integer_value(v) : 0;
            if (d[a] < 1 || d[a] > GEN_MAX_AGENTS)
                return hs_json_fail(c, "generate.layout.dims", "element %d: expected an integer in [1, %d]", a,
                                    GEN_MAX_AGENTS);
        }
    }
    if (d[0] * d[1] * d[2] < t->n)
        return hs_json_fail(c, "generate.layout.dims", "[%lld, %lld, %lld] holds %lld points, expected at least %d",
                            d[0], d[1], d[2], d[0] * d[1] * d[2], t->n);
    for (k = 0; k < t->n; ++k) {
        const long long ix = k % d[0], iy = (k / d[0]) % d[1], iz = k / (d[0] * d[1]); /* integer cells */
        t->p[k][0] = h * (double)ix;
        t->p[k][1] = h * (double)iy;
        t->p[k][2] = h * (double)iz;
    }
    return 0;
}

/* circle: n points on a horizontal circle; sphere: a Fibonacci lattice on the sphere. */
static int layout_round(hs_json_ctx_t *c, json_t *lay, hs_gen_team_t *t, int sphere)
{
    double rad = 0.0;
    int k;
    if (hs_json_get_num(c, lay, "radius_m", "generate.layout.radius_m", 1e-3, 1e4, &rad, true)) return -1;
    for (k = 0; k < t->n; ++k) {
        if (sphere) {
            const double z = 1.0 - (2.0 * k + 1.0) / t->n, rho = sqrt(fmax(0.0, 1.0 - z * z));
            const double phi = (double)k * PI * (3.0 - sqrt(5.0));
            t->p[k][0] = rad * rho * cos(phi);
            t->p[k][1] = rad * rho * sin(phi);
            t->p[k][2] = rad * z;
        } else {
            t->p[k][0] = rad * cos(2.0 * PI * k / t->n);
            t->p[k][1] = rad * sin(2.0 * PI * k / t->n);
            t->p[k][2] = 0.0;
        }
    }
    return 0;
}

static int layout_csv(hs_json_ctx_t *c, json_t *lay, hs_gen_team_t *t, int *has_yaw)
{
    double *v = NULL;
    int rows = 0, k, a;
    *has_yaw = 0;
    if (hs_gen_read_csv(c, lay, "generate.layout.path", 3, 4, &v, &rows)) return -1;
    if (rows != t->n) {
        free(v);
        return hs_json_fail(c, "generate.n_agents",
                            "is %d but the positions file has %d rows (omit it, or make them "
                            "agree)",
                            t->n, rows);
    }
    for (k = 0; k < rows; ++k) {
        for (a = 0; a < 3; ++a) t->p[k][a] = v[4 * k + a];
        if (!isnan(v[4 * k + 3])) {
            t->psi_rad[k] = v[4 * k + 3] * PI / 180.0;
            *has_yaw = 1;
        }
    }
    free(v);
    return 0;
}

static const char *const LAYOUTS = "\"random\", \"grid\", \"circle\", \"sphere\", \"csv\"";

static int layout(hs_json_ctx_t *c, json_t *lay, hs_gen_team_t *t, uint64_t seed, int *has_yaw)
{
    static const char *const keys[] = {"kind",     "box_m",    "min_sep_m", "spacing_m", "dims",
                                       "radius_m", "center_m", "jitter_m",  "path",      NULL};
    const char *kind = json_string_value(json_object_get(lay, "kind"));
    rng_t r = rng_stream(seed, GEN_PURPOSE_LAYOUT, 0, 0);
    double center[3], jit;
    int rc, k, a;
    *has_yaw = 0;
    if (hs_json_check_keys(c, lay, "generate.layout", keys) || layout_common(c, lay, center, &jit)) return -1;
    if (strcmp(kind, "random") == 0)
        rc = layout_random(c, lay, t, &r);
    else if (strcmp(kind, "grid") == 0)
        rc = layout_grid(c, lay, t);
    else if (strcmp(kind, "circle") == 0 || strcmp(kind, "sphere") == 0)
        rc = layout_round(c, lay, t, kind[0] == 's');
    else
        rc = layout_csv(c, lay, t, has_yaw);
    if (rc) return -1;
    for (k = 0; k < t->n; ++k)
        for (a = 0; a < 3; ++a) t->p[k][a] += center[a] + (jit > 0.0 ? (2.0 * rng_uniform(&r) - 1.0) * jit : 0.0);
    return 0;
}

/* generate.yaw_deg: a number (every agent), or "random" (uniform in [-180, 180), the default). */
static int yaws(hs_json_ctx_t *c, json_t *gen, hs_gen_team_t *t, uint64_t seed, int from_file)
{
    json_t *v = json_object_get(gen, "yaw_deg");
    rng_t r = rng_stream(seed, GEN_PURPOSE_YAW, 0, 0);
    double d = 0.0;
    int k;
    if (v != NULL && json_is_string(v) && strcmp(json_string_value(v), "random") == 0) v = NULL;
    if (v == NULL && from_file) return 0;
    if (v != NULL && hs_json_get_num(c, gen, "yaw_deg", "generate.yaw_deg", -360.0, 360.0, &d, true)) return -1;
    for (k = 0; k < t->n; ++k) t->psi_rad[k] = v != NULL ? d * PI / 180.0 : (2.0 * rng_uniform(&r) - 1.0) * PI;
    return 0;
}

/* The team's size: generate.n_agents, or the rows of a positions file. */
static int team_size(hs_json_ctx_t *c, json_t *gen, json_t *lay, int *n)
{
    long long ll = 0;
    if (json_object_get(gen, "n_agents") == NULL && strcmp(json_string_value(json_object_get(lay, "kind")), "csv") == 0)
        return hs_gen_count_csv(c, lay, "generate.layout.path", n);
    if (hs_json_get_int(c, gen, "n_agents", "generate.n_agents", 2, GEN_MAX_AGENTS, &ll, true)) return -1;
    *n = (int)ll;
    return 0;
}

/* generate.layout and .graph: objects with a known "kind". */
static int kinds(hs_json_ctx_t *c, json_t *gen, json_t **lay, json_t **graph)
{
    const char *k;
    *lay = json_object_get(gen, "layout");
    *graph = json_object_get(gen, "graph");
    if (*lay == NULL || !json_is_object(*lay) || !json_is_string(json_object_get(*lay, "kind")))
        return hs_json_fail(c, "generate.layout", "expected an object {\"kind\": one of %s, ...}", LAYOUTS);
    k = json_string_value(json_object_get(*lay, "kind"));
    if (strstr(LAYOUTS, k) == NULL || strchr(k, '"') != NULL || k[0] == '\0')
        return hs_json_fail(c, "generate.layout.kind", "value \"%s\" is unknown, expected one of %s", k, LAYOUTS);
    if (*graph == NULL || !json_is_object(*graph) || !json_is_string(json_object_get(*graph, "kind")))
        return hs_json_fail(c, "generate.graph", "expected an object {\"kind\": one of %s, ...}", HS_GEN_GRAPHS);
    return 0;
}

int hs_gen_build(hs_json_ctx_t *c, json_t *gen, uint64_t seed, hs_gen_team_t *t)
{
    static const char *const keys[] = {"n_agents", "seed", "layout", "graph", "yaw_deg", "estimate_scale", NULL};
    json_t *lay, *graph;
    long long ll = (long long)seed;
    int has_yaw = 0;
    memset(t, 0, sizeof *t);
    t->estimate_scale = 1.5;
    if (!json_is_object(gen)) return hs_json_fail(c, "generate", "is %s, expected an object", hs_json_type_name(gen));
    if (hs_json_check_keys(c, gen, "generate", keys) || kinds(c, gen, &lay, &graph)) return -1;
    if (hs_json_get_int(c, gen, "seed", "generate.seed", 0, 4294967295LL, &ll, false)) return -1;
    if (hs_json_get_num(c, gen, "estimate_scale", "generate.estimate_scale", 0.1, 10.0, &t->estimate_scale, false))
        return -1;
    if (team_size(c, gen, lay, &t->n)) return -1;
    t->p = calloc((size_t)t->n, sizeof *t->p);
    t->psi_rad = calloc((size_t)t->n, sizeof *t->psi_rad);
    if (t->p == NULL || t->psi_rad == NULL) {
        hs_gen_free(t);
        return hs_json_fail(c, "generate.n_agents", "out of memory for %d agents", t->n);
    }
    if (layout(c, lay, t, (uint64_t)ll, &has_yaw) || yaws(c, gen, t, (uint64_t)ll, has_yaw) ||
        hs_gen_graph(c, graph, t)) {
        hs_gen_free(t);
        return -1;
    }
    return 0;
}

void hs_gen_free(hs_gen_team_t *t)
{
    free(t->p);
    free(t->psi_rad);
    free(t->edge);
    memset(t, 0, sizeof *t);
}

static json_t *vec3(const double *x, double s) { return json_pack("[fff]", s * x[0], s * x[1], s * x[2]); }

/* The team as the scenario's "agents" and "edges". */
static int to_doc(json_t *root, const hs_gen_team_t *t)
{
    json_t *agents = json_array(), *edges = json_array();
    int k;
    for (k = 0; k < t->n; ++k) {
        const double deg = t->psi_rad[k] * 180.0 / PI;
        json_array_append_new(agents, json_pack("{s:o,s:f,s:o,s:f}", "p", vec3(t->p[k], 1.0), "psi_deg", deg, "p_hat0",
                                                vec3(t->p[k], t->estimate_scale), "psi_hat0_deg", deg));
    }
    for (k = 0; k < t->n_edges; ++k) json_array_append_new(edges, json_pack("[ii]", t->edge[k].i, t->edge[k].j));
    json_object_set_new(root, "agents", agents);
    json_object_set_new(root, "edges", edges);
    return json_array_size(agents) == (size_t)t->n && json_array_size(edges) == (size_t)t->n_edges ? 0 : -1;
}

/* The team's size against this build's limit. */
static int too_many(hs_json_ctx_t *c, long long n)
{
    return hs_json_fail(c, "generate.n_agents",
                        "generates %lld agents; this build runs at most %d per team (ADSE_MAX_AGENTS, "
                        "lib/include/adse/config.h)",
                        n, ADSE_MAX_AGENTS);
}

int hs_gen_expand(hs_json_ctx_t *c, json_t *root)
{
    json_t *gen = json_object_get(root, "generate");
    hs_gen_team_t t;
    long long seed = 1;
    int agent = -1, deg;
    if (gen == NULL) return 0;
    if (json_object_get(root, "agents") != NULL || json_object_get(root, "edges") != NULL)
        return hs_json_fail(c, "generate", "is given with \"agents\" or \"edges\": expected one or the other");
    if (hs_json_get_int(c, root, "seed", "seed", 0, 4294967295LL, &seed, false)) return -1;
    if (json_is_object(gen) && json_is_integer(json_object_get(gen, "n_agents")) &&
        json_integer_value(json_object_get(gen, "n_agents")) > ADSE_MAX_AGENTS) /* before building it */
        return too_many(c, (long long)json_integer_value(json_object_get(gen, "n_agents")));
    if (hs_gen_build(c, gen, (uint64_t)seed, &t)) return -1;
    if (t.n > ADSE_MAX_AGENTS) {
        const int n = t.n;
        hs_gen_free(&t);
        return too_many(c, n);
    }
    deg = hs_gen_max_degree(&t, &agent);
    if (deg > ADSE_MAX_NEIGHBORS) {
        hs_gen_free(&t);
        return hs_json_fail(c, "generate.graph",
                            "agent %d gets %d neighbours; this build supports at most %d (ADSE_MAX_NEIGHBORS, "
                            "lib/include/adse/config.h): expected a sparser graph, or a build with more (make NBR=%d)",
                            agent, deg, ADSE_MAX_NEIGHBORS, deg);
    }
    if (to_doc(root, &t)) {
        hs_gen_free(&t);
        return hs_json_fail(c, "generate", "out of memory for the generated document");
    }
    hs_gen_free(&t);
    json_object_del(root, "generate");
    return 0;
}
