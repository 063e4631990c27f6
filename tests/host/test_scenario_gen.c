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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rigid_base_any_scale),
        cmocka_unit_test(chain_not_rigid),
        cmocka_unit_test(pendant_agent_named),
        cmocka_unit_test(coincident_named),
        cmocka_unit_test(bad_input),
        cmocka_unit_test(rank_matches_dense),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
