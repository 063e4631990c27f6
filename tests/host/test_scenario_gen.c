/*
 * test_scenario_gen.c - the sparse bearing-rigidity test (host_sim/world/sparse_rigidity.c)
 * and the scenario generators (host_sim/cli/scenario_gen*.c): known rigid and non-rigid
 * frameworks, scale invariance, coincident agents, the rank against lib's dense analysis,
 * every layout and graph, their errors, the build's limits, and a 1000-agent team.
 */
#include "adse_test.h"

#include <string.h>

#include "adse/rigidity.h"
#include "scenario.h"
#include "scenario_gen.h"
#include "scenario_json.h"
#include "sparse_rigidity.h"

static hs_scenario_t sc;

/* The built-in formation (paper-1): positions, yaws, edges. */
static int base(double p[][3], double *psi, hs_pair_t *e)
{
    char err[512];
    int k;
    assert_int_equal(hs_scenario_load_builtin(&sc, "paper-1", err, sizeof err), 0);
    for (k = 0; k < sc.n_agents; ++k) {
        memcpy(p[k], sc.agent[k].p_w, sizeof p[k]);
        psi[k] = sc.agent[k].psi_rad;
    }
    for (k = 0; k < sc.n_edges; ++k) {
        e[k].i = sc.edge[k].i;
        e[k].j = sc.edge[k].j;
    }
    return sc.n_edges;
}

static void rigid_base_any_scale(void **state)
{
    static const double scales[] = {1.0, 100.0, 0.01, 1e-3};
    double p[16][3], q[16][3], psi[16];
    hs_pair_t e[64];
    hs_rig_result_t r;
    const int m = base(p, psi, e);
    size_t s;
    int k, a;
    (void)state;
    for (s = 0; s < sizeof scales / sizeof scales[0]; ++s) {
        for (k = 0; k < 6; ++k)
            for (a = 0; a < 3; ++a) q[k][a] = scales[s] * p[k][a] + 1e3 * (a == 0);
        assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])q, psi, 6, e, m, HS_RIG_TOL_DEFAULT), 0);
        assert_int_equal(r.status, HS_RIG_RIGID);
        assert_int_equal(r.rank, 19);
        assert_int_equal(r.rank_ibr, 19);
        assert_int_equal(r.extra_dof, 0);
        assert_int_equal(r.agent_a, -1);
        assert_int_equal(r.n_movers, 0);
        ADSE_ASSERT_REL(r.scale_m, scales[s] * 1.9152, 1e-4);
    }
}

/* The chain 0-1-2-3-4-5 (reciprocal): 4 degrees of freedom beyond the trivial ones. */
static void chain_not_rigid(void **state)
{
    double p[16][3], psi[16];
    hs_pair_t e[64];
    hs_rig_result_t r;
    int k;
    (void)state;
    (void)base(p, psi, e);
    for (k = 0; k < 5; ++k) {
        e[2 * k].i = k, e[2 * k].j = k + 1;
        e[2 * k + 1].i = k + 1, e[2 * k + 1].j = k;
    }
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])p, psi, 6, e, 10, HS_RIG_TOL_DEFAULT), -1);
    assert_int_equal(r.status, HS_RIG_NOT_RIGID);
    assert_int_equal(r.rank, 15);
    assert_int_equal(r.extra_dof, 4);
    assert_int_equal(r.n_movers, 3);
    assert_non_null(strstr(r.msg, "4 degrees of freedom beyond the 5 trivial ones"));
}

/* The base plus agent 6 on one reciprocal edge to agent 0: it slides along that bearing. */
static void pendant_agent_named(void **state)
{
    double p[16][3], psi[16];
    hs_pair_t e[64];
    hs_rig_result_t r;
    int m = base(p, psi, e);
    (void)state;
    p[6][0] = 3.0, p[6][1] = -1.0, p[6][2] = 2.5, psi[6] = 0.3;
    e[m].i = 0, e[m++].j = 6;
    e[m].i = 6, e[m++].j = 0;
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])p, psi, 7, e, m, HS_RIG_TOL_DEFAULT), -1);
    assert_int_equal(r.status, HS_RIG_NOT_RIGID);
    assert_int_equal(r.extra_dof, 1);
    assert_int_equal(r.mover[0], 6);
    assert_true(r.mover_share[0] > 0.5);
    assert_non_null(strstr(r.msg, "moves most agent 6"));
}

static void coincident_named(void **state)
{
    double p[16][3], psi[16];
    hs_pair_t e[64];
    hs_rig_result_t r;
    const int m = base(p, psi, e);
    (void)state;
    memcpy(p[4], p[2], sizeof p[4]);
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])p, psi, 6, e, m, HS_RIG_TOL_DEFAULT), -1);
    assert_int_equal(r.status, HS_RIG_COINCIDENT);
    assert_int_equal(r.agent_a, 2);
    assert_int_equal(r.agent_b, 4);
    assert_int_equal(r.rank, -1);
    assert_int_equal(r.extra_dof, 0);
    assert_non_null(strstr(r.msg, "agents 2 and 4 coincide"));
    memset(p, 0, sizeof p); /* all at one point */
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])p, psi, 6, e, m, HS_RIG_TOL_DEFAULT), -1);
    assert_int_equal(r.status, HS_RIG_COINCIDENT);
    assert_int_equal(r.agent_a, 0);
    assert_int_equal(r.agent_b, 1);
}

static void bad_input(void **state)
{
    double p[16][3], psi[16];
    hs_pair_t e[64];
    hs_rig_result_t r;
    const int m = base(p, psi, e);
    (void)state;
    e[3].j = 6;
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])p, psi, 6, e, m, HS_RIG_TOL_DEFAULT), -1);
    assert_int_equal(r.status, HS_RIG_BAD_INPUT);
    assert_non_null(strstr(r.msg, "edge 3 (2, 6) does not name two different agents in [0, 5]"));
    e[3].j = 1;
    psi[5] = NAN;
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])p, psi, 6, e, m, HS_RIG_TOL_DEFAULT), -1);
    assert_int_equal(r.status, HS_RIG_BAD_INPUT);
    assert_int_equal(r.agent_a, 5);
}

/* The rank of B^W by eigenvalues of B^T B in double (cyclic Jacobi): the dense reference. */
static int dense_rank(const double p[][3], const double *psi, int n, const hs_pair_t *e, int m)
{
    static double b[3 * 56][32], k[32][32];
    const int nc = 4 * n;
    int r, c, i, sweep, rank = 0;
    double dmax = 0.0;
    memset(b, 0, sizeof b);
    for (i = 0; i < m; ++i) { /* in double: P(beta) R_i^T / d, -S beta; checked against lib's float block */
        const int a = e[i].i, o = e[i].j;
        const double cs = cos(psi[a]), sn = sin(psi[a]), rt[3][3] = {{cs, sn, 0.0}, {-sn, cs, 0.0}, {0.0, 0.0, 1.0}};
        double d = 0.0, bw[3], beta[3];
        adse_world_block_t blk;
        assert_int_equal(
            adse_rigidity_world_block(&blk, adse_v3((adse_real_t)p[a][0], (adse_real_t)p[a][1], (adse_real_t)p[a][2]),
                                      (adse_real_t)psi[a],
                                      adse_v3((adse_real_t)p[o][0], (adse_real_t)p[o][1], (adse_real_t)p[o][2])),
            ADSE_OK);
        for (r = 0; r < 3; ++r) d += (p[o][r] - p[a][r]) * (p[o][r] - p[a][r]);
        d = sqrt(d);
        for (r = 0; r < 3; ++r) bw[r] = (p[o][r] - p[a][r]) / d;
        for (r = 0; r < 3; ++r) beta[r] = rt[r][0] * bw[0] + rt[r][1] * bw[1] + rt[r][2] * bw[2];
        for (r = 0; r < 3; ++r) {
            for (c = 0; c < 3; ++c) {
                double x = 0.0;
                int q;
                for (q = 0; q < 3; ++q) x += ((r == q) - beta[r] * beta[q]) * rt[q][c] / d;
                ADSE_ASSERT_NEAR(x, blk.d_p_j.m[r][c], 1e-5 * (1.0 + fabs(x)));
                b[3 * i + r][3 * a + c] = -x;
                b[3 * i + r][3 * o + c] = x;
            }
        }
        b[3 * i][3 * n + a] = beta[1];
        b[3 * i + 1][3 * n + a] = -beta[0];
        ADSE_ASSERT_NEAR(beta[1], blk.d_psi_i.x, 1e-5);
        ADSE_ASSERT_NEAR(-beta[0], blk.d_psi_i.y, 1e-5);
    }
    for (r = 0; r < nc; ++r)
        for (c = 0; c < nc; ++c) {
            double s = 0.0;
            for (i = 0; i < 3 * m; ++i) s += b[i][r] * b[i][c];
            k[r][c] = s;
        }
    for (sweep = 0; sweep < 60; ++sweep)
        for (r = 0; r < nc; ++r)
            for (c = r + 1; c < nc; ++c) {
                double th, t, cs, sn;
                if (fabs(k[r][c]) < 1e-300) continue;
                th = (k[c][c] - k[r][r]) / (2.0 * k[r][c]);
                t = (th >= 0.0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                cs = 1.0 / sqrt(t * t + 1.0), sn = t * cs;
                for (i = 0; i < nc; ++i) {
                    const double x = k[i][r], y = k[i][c];
                    k[i][r] = cs * x - sn * y, k[i][c] = sn * x + cs * y;
                }
                for (i = 0; i < nc; ++i) {
                    const double x = k[r][i], y = k[c][i];
                    k[r][i] = cs * x - sn * y, k[c][i] = sn * x + cs * y;
                }
            }
    for (i = 0; i < nc; ++i) dmax = fmax(dmax, k[i][i]);
    for (i = 0; i < nc; ++i) rank += k[i][i] > 1e-14 * dmax; /* singular values above 1e-7 */
    return rank;
}

/* Random small graphs: the sparse rank equals the dense double reference (lib's float analysis
 * with its 1e-5 eigenvalue tolerance calls singular values near 1e-3 zero: it is not the reference). */
static void rank_matches_dense(void **state)
{
    adse_test_rng_t g = adse_test_rng_seeded("rank_matches_dense", 1313);
    int trial, rigid = 0, not_rigid = 0;
    (void)state;
    for (trial = 0; trial < 300; ++trial) {
        const int n = 3 + (int)(adse_test_rng_uniform(&g) * 6.0);
        double p[8][3], psi[8];
        hs_pair_t e[56];
        hs_rig_result_t r;
        int i, j, m = 0, want;
        for (i = 0; i < n; ++i) {
            for (j = 0; j < 3; ++j) p[i][j] = adse_test_rng_range(&g, -2.0, 2.0);
            psi[i] = adse_test_rng_range(&g, -3.0, 3.0);
        }
        for (i = 0; i < n; ++i)
            for (j = 0; j < n; ++j)
                if (i != j && adse_test_rng_uniform(&g) < 0.45) e[m].i = i, e[m++].j = j;
        if (m == 0) continue;
        want = dense_rank((const double(*)[3])p, psi, n, e, m);
        (void)hs_rigidity_check(&r, (const double(*)[3])p, psi, n, e, m, HS_RIG_TOL_DEFAULT);
        if (r.rank != want) fail_msg("trial %d: n %d, %d edges: sparse rank %d, dense %d", trial, n, m, r.rank, want);
        assert_int_equal(r.status == HS_RIG_RIGID, want == 4 * n - 5);
        rigid += r.status == HS_RIG_RIGID;
        not_rigid += r.status == HS_RIG_NOT_RIGID;
    }
    printf("# 300 random graphs: %d rigid, %d not, every rank as the dense reference\n", rigid, not_rigid);
    assert_true(rigid > 30 && not_rigid > 30);
}

/* ------------------------------------------------------------------ generators */

static char gen_err[1024];

/* Build the team of a "generate" document; source names the (maybe virtual) scenario file. */
static int gen(const char *json, const char *source, hs_gen_team_t *t)
{
    json_error_t je;
    json_t *g = json_loads(json, 0, &je);
    hs_json_ctx_t c;
    int rc;
    if (g == NULL) fail_msg("test JSON: %s", je.text);
    c.source = source;
    c.buf = gen_err;
    c.len = sizeof gen_err;
    c.failed = 0;
    gen_err[0] = '\0';
    rc = hs_gen_build(&c, g, 1, t);
    json_decref(g);
    return rc;
}

static double gdist(const hs_gen_team_t *t, int i, int j)
{
    const double dx = t->p[j][0] - t->p[i][0], dy = t->p[j][1] - t->p[i][1], dz = t->p[j][2] - t->p[i][2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

static void gen_random_seeded(void **state)
{
    static const char doc[] =
        "{\"n_agents\": 40, \"seed\": 5, \"layout\": {\"kind\": \"random\", \"box_m\": [10, 10, 4],"
        " \"min_sep_m\": 1.0, \"center_m\": [0, 0, 3]}, \"graph\": {\"kind\": \"knn\", \"k\": 4}}";
    hs_gen_team_t a, b;
    int i, j, deg;
    (void)state;
    assert_int_equal(gen(doc, "t.json", &a), 0);
    assert_int_equal(gen(doc, "t.json", &b), 0);
    assert_int_equal(a.n, 40);
    assert_memory_equal(a.p, b.p, 40 * sizeof *a.p); /* same document, same team */
    assert_memory_equal(a.psi_rad, b.psi_rad, 40 * sizeof *a.psi_rad);
    assert_int_equal(a.n_edges, b.n_edges);
    for (i = 0; i < 40; ++i) {
        assert_true(fabs(a.p[i][0]) <= 5.0 && fabs(a.p[i][1]) <= 5.0 && fabs(a.p[i][2] - 3.0) <= 2.0);
        assert_true(a.psi_rad[i] >= -3.15 && a.psi_rad[i] <= 3.15);
        for (j = i + 1; j < 40; ++j) assert_true(gdist(&a, i, j) >= 1.0);
    }
    for (i = 0; i < a.n_edges; ++i) { /* sorted, no repeats, each with its reverse */
        hs_pair_t rev;
        rev.i = a.edge[i].j, rev.j = a.edge[i].i;
        assert_true(i == 0 || a.edge[i - 1].i < a.edge[i].i ||
                    (a.edge[i - 1].i == a.edge[i].i && a.edge[i - 1].j < a.edge[i].j));
        for (j = 0; j < a.n_edges && (a.edge[j].i != rev.i || a.edge[j].j != rev.j); ++j) continue;
        assert_true(j < a.n_edges);
    }
    deg = hs_gen_max_degree(&a, &i);
    assert_true(deg >= 4 && a.n_edges >= 40 * 4);
    hs_gen_free(&b);
    assert_int_equal(gen("{\"n_agents\": 40, \"seed\": 6, \"layout\": {\"kind\": \"random\", \"box_m\": [10, 10, 4]},"
                         " \"graph\": {\"kind\": \"knn\", \"k\": 4}}",
                         "t.json", &b),
                     0);
    assert_true(memcmp(a.p, b.p, 40 * sizeof *a.p) != 0); /* another seed, another team */
    hs_gen_free(&a);
    hs_gen_free(&b);
}

static void gen_grid_round_graphs(void **state)
{
    hs_gen_team_t t;
    hs_rig_result_t r;
    int k;
    (void)state;
    assert_int_equal(
        gen("{\"n_agents\": 6, \"yaw_deg\": 30, \"layout\": {\"kind\": \"grid\", \"spacing_m\": 2, \"dims\":"
            " [3, 2, 1]}, \"graph\": {\"kind\": \"complete\"}}",
            "t.json", &t),
        0);
    ADSE_ASSERT_NEAR(t.p[4][0], 2.0, 0.0);
    ADSE_ASSERT_NEAR(t.p[4][1], 2.0, 0.0);
    ADSE_ASSERT_NEAR(t.psi_rad[3], 30.0 * 3.14159265358979323846 / 180.0, 1e-15);
    assert_int_equal(t.n_edges, 30);
    assert_int_equal(hs_rigidity_check(&r, (const double(*)[3])t.p, t.psi_rad, t.n, t.edge, t.n_edges, 1e-8), 0);
    hs_gen_free(&t);
    assert_int_equal(gen("{\"n_agents\": 8, \"layout\": {\"kind\": \"circle\", \"radius_m\": 3}, \"graph\": {\"kind\":"
                         " \"ring\", \"hops\": 2}}",
                         "t.json", &t),
                     0);
    for (k = 0; k < 8; ++k) ADSE_ASSERT_NEAR(gdist(&t, k, k) + hypot(t.p[k][0], t.p[k][1]), 3.0, 1e-12);
    assert_int_equal(t.n_edges, 32);
    hs_gen_free(&t);
    assert_int_equal(gen("{\"n_agents\": 30, \"layout\": {\"kind\": \"sphere\", \"radius_m\": 2}, \"graph\": {\"kind\":"
                         " \"disk\", \"radius_m\": 1.5}}",
                         "t.json", &t),
                     0);
    for (k = 0; k < 30; ++k)
        ADSE_ASSERT_NEAR(sqrt(t.p[k][0] * t.p[k][0] + t.p[k][1] * t.p[k][1] + t.p[k][2] * t.p[k][2]), 2.0, 1e-12);
    for (k = 0; k < t.n_edges; ++k) assert_true(gdist(&t, t.edge[k].i, t.edge[k].j) <= 1.5);
    assert_true(t.n_edges > 30);
    hs_gen_free(&t);
}

static void gen_from_csv(void **state)
{
    char dir[] = "/tmp/adse_gen_XXXXXX", path[256];
    FILE *f;
    hs_gen_team_t t;
    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/pos.csv", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "x,y,z,psi_deg\n# four agents\n0,0,1,10\n2, 0.5, 1.2, -20\n1,2,0.8,45\n\n-1,1,1.5,90\n");
    fclose(f);
    snprintf(path, sizeof path, "%s/edges.csv", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "0,1\n1,2\n2,3\n3,0\n0,2\n1,3\n");
    fclose(f);
    snprintf(path, sizeof path, "%s/scenario.json", dir);
    assert_int_equal(gen("{\"layout\": {\"kind\": \"csv\", \"path\": \"pos.csv\"}, \"graph\": {\"kind\": \"csv\", "
                         "\"path\": \"edges.csv\"}}",
                         path, &t),
                     0);
    assert_int_equal(t.n, 4);
    ADSE_ASSERT_NEAR(t.p[1][1], 0.5, 0.0);
    ADSE_ASSERT_NEAR(t.psi_rad[3], 3.14159265358979323846 / 2.0, 1e-15);
    assert_int_equal(t.n_edges, 12); /* both directions */
    hs_gen_free(&t);
    assert_int_equal(gen("{\"layout\": {\"kind\": \"csv\", \"path\": \"pos.csv\"}, \"graph\": {\"kind\": \"csv\", "
                         "\"path\": \"edges.csv\", \"reciprocal\": false}}",
                         path, &t),
                     0);
    assert_int_equal(t.n_edges, 6);
    hs_gen_free(&t);
    snprintf(path, sizeof path, "%s/pos.csv", dir);
    f = fopen(path, "a");
    assert_non_null(f);
    fprintf(f, "1,2,oops\n");
    fclose(f);
    snprintf(path, sizeof path, "%s/scenario.json", dir);
    assert_int_equal(
        gen("{\"layout\": {\"kind\": \"csv\", \"path\": \"pos.csv\"}, \"graph\": {\"kind\": \"ring\"}}", path, &t), -1);
    assert_non_null(strstr(gen_err, "field 'generate.layout.path'"));
    assert_non_null(strstr(gen_err, "pos.csv line 8: expected 3 to 4 numbers"));
    snprintf(path, sizeof path, "rm -rf %s", dir);
    assert_int_equal(system(path), 0);
}

static void gen_errors(void **state)
{
    static const struct {
        const char *doc, *want;
    } cases[] = {
        {"{\"n_agents\": 5, \"layout\": {\"kind\": \"hex\"}, \"graph\": {\"kind\": \"ring\"}}",
         "field 'generate.layout.kind': value \"hex\" is unknown, expected one of \"random\""},
        {"{\"n_agents\": 5, \"layout\": {\"kind\": \"grid\", \"spacing_m\": 1}, \"graph\": {\"kind\": \"star\"}}",
         "field 'generate.graph.kind': value \"star\" is unknown"},
        {"{\"n_agents\": 50, \"layout\": {\"kind\": \"random\", \"box_m\": [2, 2, 2], \"min_sep_m\": 1.5}, \"graph\":"
         " {\"kind\": \"ring\"}}",
         "field 'generate.layout.min_sep_m': value 1.5 m: agent "},
        {"{\"n_agents\": 5, \"layout\": {\"kind\": \"grid\", \"spacing_m\": 1}, \"graph\": {\"kind\": \"knn\", \"k\": "
         "5}}",
         "field 'generate.graph.k': value 5 is out of range, expected [1, 4]"},
        {"{\"n_agents\": 9, \"layout\": {\"kind\": \"grid\", \"spacing_m\": 1, \"dims\": [2, 2, 2]}, \"graph\": "
         "{\"kind\": \"ring\"}}",
         "field 'generate.layout.dims': [2, 2, 2] holds 8 points, expected at least 9"},
        {"{\"n_agents\": 5, \"layout\": {\"kind\": \"csv\", \"path\": \"/nonexistent/p.csv\"}, \"graph\": {\"kind\": "
         "\"ring\"}}",
         "field 'generate.layout.path': /nonexistent/p.csv: No such file or directory"},
        {"{\"n_agents\": 5, \"layout\": {\"kind\": \"grid\", \"spacing_m\": 1, \"radius\": 2}, \"graph\": {\"kind\": "
         "\"ring\"}}",
         "field 'generate.layout.radius': unknown key"},
        {"{\"n_agents\": 5, \"layout\": {\"kind\": \"csv\", \"path\": \"/dev/null\"}, \"graph\": {\"kind\": "
         "\"ring\"}}",
         "field 'generate.layout.path': /dev/null: not a regular file"},
        {"{\"n_agents\": 4000, \"layout\": {\"kind\": \"grid\", \"spacing_m\": 1}, \"graph\": {\"kind\": "
         "\"complete\"}}",
         "field 'generate.graph': more than 10000000 edges for 4000 agents"},
    };
    size_t k;
    hs_gen_team_t t;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        assert_int_equal(gen(cases[k].doc, "s.json", &t), -1);
        if (strstr(gen_err, cases[k].want) == NULL) fail_msg("case %zu: '%s' lacks '%s'", k, gen_err, cases[k].want);
        assert_null(t.p); /* nothing left to free */
    }
}

/* A generated scenario loads through the scenario parser; above this build's limits it names them. */
static void gen_scenario_limits(void **state)
{
    static const char head[] = "{\"name\": \"g\", \"motion\": \"active\", \"generate\": {\"n_agents\": %d, \"layout\":"
                               " {\"kind\": \"random\", \"box_m\": [6, 6, 3], \"min_sep_m\": 1.2}, \"graph\": %s}}";
    char doc[512], err[1024];
    (void)state;
    snprintf(doc, sizeof doc, head, 8, "{\"kind\": \"knn\", \"k\": 3}");
    if (hs_scenario_load_string(&sc, doc, "gen.json", err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(sc.n_agents, 8);
    assert_true(sc.n_edges >= 24);
    ADSE_ASSERT_REL(sc.agent[3].p_hat0[0], 1.5 * sc.agent[3].p_w[0], 1e-12);
    snprintf(doc, sizeof doc, head, 20, "{\"kind\": \"knn\", \"k\": 3}");
    assert_int_equal(hs_scenario_load_string(&sc, doc, "gen.json", err, sizeof err), -1);
    assert_non_null(strstr(err, "field 'generate.n_agents': generates 20 agents; this build runs at most 8 per team "
                                "(ADSE_MAX_AGENTS"));
    snprintf(doc, sizeof doc, head, 8, "{\"kind\": \"complete\"}");
    assert_int_equal(hs_scenario_load_string(&sc, doc, "gen.json", err, sizeof err), -1);
    assert_non_null(strstr(err, "field 'generate.graph': agent 0 gets 7 neighbours; this build supports at most 6 "
                                "(ADSE_MAX_NEIGHBORS"));
    snprintf(doc, sizeof doc, head, 6, "{\"kind\": \"ring\"}");
    assert_int_equal(hs_scenario_load_string(&sc, doc, "gen.json", err, sizeof err), -1);
    assert_non_null(strstr(err, "not infinitesimally bearing rigid"));
}

/* 1000 agents, 6-nearest: generated and checked rigid (the time is in make bench-rigidity, not here). */
static void gen_1000_knn_rigid(void **state)
{
    hs_gen_team_t t;
    hs_rig_result_t r;
    (void)state;
    assert_int_equal(gen("{\"n_agents\": 1000, \"seed\": 3, \"layout\": {\"kind\": \"random\", \"box_m\": [60, 60, 20],"
                         " \"min_sep_m\": 1.0}, \"graph\": {\"kind\": \"knn\", \"k\": 6}}",
                         "t.json", &t),
                     0);
    assert_int_equal(t.n, 1000);
    if (hs_rigidity_check(&r, (const double(*)[3])t.p, t.psi_rad, t.n, t.edge, t.n_edges, HS_RIG_TOL_DEFAULT) != 0)
        fail_msg("%s", r.msg);
    assert_int_equal(r.rank, 3995);
    hs_gen_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rigid_base_any_scale),
        cmocka_unit_test(chain_not_rigid),
        cmocka_unit_test(pendant_agent_named),
        cmocka_unit_test(coincident_named),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(rank_matches_dense),
        cmocka_unit_test(gen_random_seeded),
        cmocka_unit_test(gen_grid_round_graphs),
        cmocka_unit_test(gen_from_csv),
        cmocka_unit_test(gen_errors),
        cmocka_unit_test(gen_scenario_limits),
        cmocka_unit_test(gen_1000_knn_rigid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
