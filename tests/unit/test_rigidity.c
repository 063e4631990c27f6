/* test_rigidity.c - bearing model (2), rigidity blocks (4), B^W, and the IBR analysis. */
#include "adse_test.h"

#include <string.h>

#include "adse/rigidity.h"

#define EPS ((double)ADSE_REAL_EPS)
#define NA 6
#define MAXE (NA * (NA - 1))
#define NC (4 * NA)

/*
 * Central-difference step and tolerance. Positions are within |p| <= 3.5 m
 * and pairs at d >= 1 m, unit-speed directions. Truncation: h^2/6 |beta'''|
 * with |beta'''| <~ 6/d^3 <= 6, so <= h^2; rounding: eps |p| / h.
 *  float  h = 1e-2: 1e-4 + 1.2e-7 * 3.5 / 1e-2 = 1.4e-4 -> 3e-4
 *  double h = 1e-5: 1e-10 + 2.2e-16 * 3.5 / 1e-5 = 1.8e-10 -> 1e-9
 * A wrong sign or a missing factor in a block is an O(1) error.
 */
#define FD_H ADSE_TEST_TOL(ADSE_R(1e-2), ADSE_R(1e-5))
#define FD_TOL ADSE_TEST_TOL(3e-4, 1e-9)

/* Rank threshold: B^T B formed in the real type has null eigenvalues at about
 * n eps |B|^2 (24 * 1.2e-7 = 3e-6 float, 5e-15 double); 1e-4 / 1e-9 sit well
 * above that and far below the lambda_6 / lambda_max of a generic framework. */
#define RANK_TOL ADSE_TEST_TOL(ADSE_R(1e-4), ADSE_R(1e-9))

static adse_real_t rnd(adse_test_rng_t *r, double lo, double hi) { return (adse_real_t)adse_test_rng_range(r, lo, hi); }

/* n agents in [-2, 2]^3 with pairwise distance >= 1 m, yaws in [-pi, pi). */
static void random_config(adse_vec3_t *p, adse_real_t *psi, int n, adse_test_rng_t *rng)
{
    int i = 0, k;
    while (i < n) {
        bool ok = true;
        p[i] = adse_v3(rnd(rng, -2.0, 2.0), rnd(rng, -2.0, 2.0), rnd(rng, -2.0, 2.0));
        for (k = 0; k < i; ++k) ok = ok && adse_v3_norm(adse_v3_sub(p[i], p[k])) >= ADSE_R(1.0);
        if (!ok) continue;
        psi[i] = rnd(rng, -3.14159265, 3.14159265);
        ++i;
    }
}

static adse_vec3_t col(adse_mat3_t m, int c) { return adse_v3(m.m[0][c], m.m[1][c], m.m[2][c]); }

static adse_vec3_t bearing_ok(adse_vec3_t p_i, adse_real_t psi_i, adse_vec3_t p_j)
{
    adse_vec3_t b = adse_v3_zero();
    assert_int_equal(adse_bearing(&b, p_i, psi_i, p_j), ADSE_OK);
    return b;
}

static adse_vec3_t central_diff(adse_vec3_t plus, adse_vec3_t minus, adse_real_t h)
{
    return adse_v3_scale(adse_v3_sub(plus, minus), ADSE_R(0.5) / h);
}

/* ------------------------------------------------------------ bearing (2) */

static void bearing_values_and_status(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("bearing", 31);
    const adse_vec3_t sentinel = adse_v3(ADSE_R(5.0), ADSE_R(5.0), ADSE_R(5.0));
    adse_vec3_t b = sentinel;
    int t;
    (void)state;
    /* i at the origin facing +y (psi = pi/2): j straight ahead at 2 m is +x in i's yaw frame. */
    b = bearing_ok(adse_v3_zero(), ADSE_PI / ADSE_R(2.0), adse_v3(ADSE_R(0.0), ADSE_R(2.0), ADSE_R(0.0)));
    ADSE_ASSERT_V3_NEAR(b, adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0)), 4.0 * EPS);
    /* Yaw does not touch the vertical component. */
    b = bearing_ok(adse_v3_zero(), ADSE_R(1.0), adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(-3.0)));
    ADSE_ASSERT_V3_NEAR(b, adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(-1.0)), 0.0);

    for (t = 0; t < 100; ++t) {
        adse_vec3_t p[2];
        adse_real_t psi[2];
        random_config(p, psi, 2, &rng);
        b = bearing_ok(p[0], psi[0], p[1]);
        ADSE_ASSERT_NEAR(adse_v3_norm(b), 1.0, 4.0 * EPS);
        /* R_i beta_ij points from i to j in the world frame. */
        ADSE_ASSERT_NEAR(adse_v3_dot(adse_v3_rotz(psi[0], b), adse_v3_sub(p[1], p[0])),
                         adse_v3_norm(adse_v3_sub(p[1], p[0])), 16.0 * EPS * 7.0);
    }

    b = sentinel;
    assert_int_equal(adse_bearing(&b, adse_v3(ADSE_R(1.0), ADSE_R(2.0), ADSE_R(3.0)), ADSE_R(0.3),
                                  adse_v3(ADSE_R(1.0), ADSE_R(2.0), ADSE_R(3.0))),
                     ADSE_W_DEGENERATE);
    assert_int_equal(adse_bearing(&b, adse_v3((adse_real_t)NAN, ADSE_R(0.0), ADSE_R(0.0)), ADSE_R(0.0),
                                  adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0))),
                     ADSE_E_PARAM);
    assert_int_equal(
        adse_bearing(&b, adse_v3_zero(), (adse_real_t)INFINITY, adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0))),
        ADSE_E_PARAM);
    assert_int_equal(
        adse_bearing(&b, adse_v3_zero(), ADSE_R(0.0), adse_v3(ADSE_R(1.0), (adse_real_t)-INFINITY, ADSE_R(0.0))),
        ADSE_E_PARAM);
    ADSE_ASSERT_V3_NEAR(b, sentinel, 0.0);
}

/* ------------------------------------------------------------ body block (4) */

/*
 * Model (1): p_i' = R_i u_i, psi_i' = w_i, p_j' = R_j u_j. (4) must be the
 * derivative of beta_ij along that motion: beta(q + h qdot) by central differences.
 */
static void body_block_vs_model_fd(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("body_block_fd", 32);
    const adse_real_t h = FD_H;
    int t, k, c;
    (void)state;
    for (t = 0; t < 50; ++t) {
        adse_vec3_t p[2];
        adse_real_t psi[2];
        adse_body_block_t blk;
        adse_vec3_t beta;
        adse_real_t d;
        random_config(p, psi, 2, &rng);
        beta = bearing_ok(p[0], psi[0], p[1]);
        d = adse_v3_norm(adse_v3_sub(p[1], p[0]));
        adse_rigidity_body_block(&blk, beta, d, psi[1] - psi[0]);

        /* 7 inputs: u_i (3), u_j (3), w_i (1), each a unit input. */
        for (k = 0; k < 7; ++k) {
            adse_vec3_t u_i = adse_v3_zero(), u_j = adse_v3_zero(), fd, an;
            adse_real_t w_i = ADSE_R(0.0);
            adse_real_t *e = k < 3 ? &u_i.x : &u_j.x;
            if (k < 6)
                e[k % 3] = ADSE_R(1.0);
            else
                w_i = ADSE_R(1.0);
            {
                const adse_vec3_t vi = adse_v3_rotz(psi[0], u_i), vj = adse_v3_rotz(psi[1], u_j);
                fd = central_diff(bearing_ok(adse_v3_axpy(p[0], h, vi), psi[0] + h * w_i, adse_v3_axpy(p[1], h, vj)),
                                  bearing_ok(adse_v3_axpy(p[0], -h, vi), psi[0] - h * w_i, adse_v3_axpy(p[1], -h, vj)),
                                  h);
            }
            an = adse_v3_add(adse_v3_add(adse_m3_mulv(blk.d_u_i, u_i), adse_m3_mulv(blk.d_u_j, u_j)),
                             adse_v3_scale(blk.d_w_i, w_i));
            ADSE_ASSERT_V3_NEAR(an, fd, FD_TOL);
        }
        /* Structure of (4): the rows are orthogonal to beta (|beta| = 1 is preserved). */
        for (c = 0; c < 3; ++c) {
            ADSE_ASSERT_NEAR(adse_v3_dot(beta, col(blk.d_u_i, c)), 0.0, 16.0 * EPS);
            ADSE_ASSERT_NEAR(adse_v3_dot(beta, col(blk.d_u_j, c)), 0.0, 16.0 * EPS);
        }
        ADSE_ASSERT_NEAR(adse_v3_dot(beta, blk.d_w_i), 0.0, 4.0 * EPS);
    }
}

/* ------------------------------------------------------------ world blocks */

static void world_block_vs_bearing_fd(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("world_block_fd", 33);
    const adse_real_t h = FD_H;
    int t, c;
    (void)state;
    for (t = 0; t < 50; ++t) {
        adse_vec3_t p[2];
        adse_real_t psi[2];
        adse_world_block_t blk;
        random_config(p, psi, 2, &rng);
        assert_int_equal(adse_rigidity_world_block(&blk, p[0], psi[0], p[1]), ADSE_OK);
        ADSE_ASSERT_V3_NEAR(blk.beta, bearing_ok(p[0], psi[0], p[1]), 0.0);
        for (c = 0; c < 3; ++c) {
            adse_vec3_t e = adse_v3_zero();
            (&e.x)[c] = ADSE_R(1.0);
            ADSE_ASSERT_V3_NEAR(col(blk.d_p_i, c),
                                central_diff(bearing_ok(adse_v3_axpy(p[0], h, e), psi[0], p[1]),
                                             bearing_ok(adse_v3_axpy(p[0], -h, e), psi[0], p[1]), h),
                                FD_TOL);
            ADSE_ASSERT_V3_NEAR(col(blk.d_p_j, c),
                                central_diff(bearing_ok(p[0], psi[0], adse_v3_axpy(p[1], h, e)),
                                             bearing_ok(p[0], psi[0], adse_v3_axpy(p[1], -h, e)), h),
                                FD_TOL);
        }
        ADSE_ASSERT_V3_NEAR(blk.d_psi_i,
                            central_diff(bearing_ok(p[0], psi[0] + h, p[1]), bearing_ok(p[0], psi[0] - h, p[1]), h),
                            FD_TOL);
    }
    {
        adse_world_block_t blk;
        memset(&blk, 0x5a, sizeof blk);
        {
            const adse_world_block_t before = blk;
            assert_int_equal(adse_rigidity_world_block(&blk, adse_v3_zero(), ADSE_R(0.0), adse_v3_zero()),
                             ADSE_W_DEGENERATE);
            assert_memory_equal(&blk, &before, sizeof blk);
        }
    }
}

/* ------------------------------------------------------------ full matrices */

static const adse_edge_t layout_edges[] = {{0, 1}, {2, 0}, {3, 2}, {1, 3}, {1, 0}};
#define LAYOUT_NE 5
#define LAYOUT_NA 4

static void full_matrix_row_layout(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("full_matrix_layout", 34);
    adse_vec3_t p[LAYOUT_NA];
    adse_real_t psi[LAYOUT_NA];
    adse_real_t Bw[3 * LAYOUT_NE * 4 * LAYOUT_NA], Bb[3 * LAYOUT_NE * 4 * LAYOUT_NA];
    const int nc = 4 * LAYOUT_NA;
    int k, r, c;
    (void)state;
    random_config(p, psi, LAYOUT_NA, &rng);
    /* Non-zero garbage first: the functions must zero the matrix. */
    for (k = 0; k < 3 * LAYOUT_NE * nc; ++k) Bw[k] = Bb[k] = ADSE_R(9.0);
    assert_int_equal(adse_rigidity_matrix_world(Bw, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_OK);
    assert_int_equal(adse_rigidity_matrix_body(Bb, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_OK);

    for (k = 0; k < LAYOUT_NE; ++k) {
        const int i = layout_edges[k].i, j = layout_edges[k].j;
        adse_world_block_t wb;
        adse_body_block_t bb;
        assert_int_equal(adse_rigidity_world_block(&wb, p[i], psi[i], p[j]), ADSE_OK);
        adse_rigidity_body_block(&bb, wb.beta, adse_v3_norm(adse_v3_sub(p[j], p[i])), psi[j] - psi[i]);
        for (r = 0; r < 3; ++r) {
            const adse_real_t *rw = Bw + (3 * k + r) * nc, *rb = Bb + (3 * k + r) * nc;
            for (c = 0; c < nc; ++c) {
                double ew = 0.0, eb = 0.0;
                if (c / 3 == i && c < 3 * LAYOUT_NA) {
                    ew = (double)wb.d_p_i.m[r][c % 3];
                    eb = (double)bb.d_u_i.m[r][c % 3];
                }
                if (c / 3 == j && c < 3 * LAYOUT_NA) {
                    ew = (double)wb.d_p_j.m[r][c % 3];
                    eb = (double)bb.d_u_j.m[r][c % 3];
                }
                if (c == 3 * LAYOUT_NA + i) {
                    ew = (double)(&wb.d_psi_i.x)[r];
                    eb = (double)(&bb.d_w_i.x)[r];
                }
                /* Exactly the block entries (same arithmetic), exact zeros elsewhere. */
                ADSE_ASSERT_NEAR(rw[c], ew, 0.0);
                ADSE_ASSERT_NEAR(rb[c], eb, 1e-30 + 32.0 * EPS);
            }
        }
    }
    /*
     * (3): B = B^W diag(R_i, I). Entries |.| <= 1/d <= 1, the product of three
     * rounded factors per entry: a few eps.
     */
    for (r = 0; r < 3 * LAYOUT_NE; ++r) {
        for (c = 0; c < 3 * LAYOUT_NA; ++c) {
            const adse_mat3_t R = adse_m3_rotz(psi[c / 3]);
            double s = 0.0;
            int m;
            for (m = 0; m < 3; ++m) s += (double)Bw[r * nc + 3 * (c / 3) + m] * (double)R.m[m][c % 3];
            ADSE_ASSERT_NEAR(Bb[r * nc + c], s, 16.0 * EPS);
        }
        for (c = 3 * LAYOUT_NA; c < nc; ++c) ADSE_ASSERT_NEAR(Bb[r * nc + c], Bw[r * nc + c], 16.0 * EPS);
    }
}

static void full_matrix_rejects(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("full_matrix_rejects", 35);
    adse_vec3_t p[LAYOUT_NA];
    adse_real_t psi[LAYOUT_NA];
    adse_real_t B[3 * LAYOUT_NE * 4 * LAYOUT_NA];
    const size_t len = sizeof B / sizeof B[0];
    adse_edge_t e[LAYOUT_NE];
    size_t k;
    (void)state;
    random_config(p, psi, LAYOUT_NA, &rng);
    for (k = 0; k < len; ++k) B[k] = ADSE_R(7.0);

    memcpy(e, layout_edges, sizeof e);
    e[3].j = LAYOUT_NA; /* unknown agent */
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, LAYOUT_NA, e, LAYOUT_NE), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_matrix_body(B, p, psi, LAYOUT_NA, e, LAYOUT_NE), ADSE_E_PARAM);
    e[3].j = e[3].i; /* self loop */
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, LAYOUT_NA, e, LAYOUT_NE), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, 0, e, 0), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, LAYOUT_NA, layout_edges, -1), ADSE_E_PARAM);

    /* Edge 3 (1->3) fails after three valid ones: nothing may have been written for those. */
    p[3] = p[1];
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_W_DEGENERATE);
    assert_int_equal(adse_rigidity_matrix_body(B, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_W_DEGENERATE);
    random_config(p, psi, LAYOUT_NA, &rng);
    psi[2] = (adse_real_t)NAN;
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_matrix_body(B, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_E_PARAM);
    psi[2] = ADSE_R(0.0);
    p[1].z = (adse_real_t)INFINITY;
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, LAYOUT_NA, layout_edges, LAYOUT_NE), ADSE_E_PARAM);
    for (k = 0; k < len; ++k) ADSE_ASSERT_NEAR(B[k], 7.0, 0.0);
}

/* ------------------------------------------------------------ IBR analysis */

/* Ring in both directions plus chords: 16 directed edges, 7 reciprocal pairs. */
static const adse_edge_t ibr_edges[] = {
    {0, 1}, {1, 0}, {1, 2}, {2, 1}, {2, 3}, {3, 2}, {3, 4}, {4, 5},
    {5, 0}, {0, 5}, {0, 3}, {3, 0}, {1, 4}, {2, 5}, {5, 2}, {4, 1},
};
#define IBR_NE ((int)(sizeof ibr_edges / sizeof ibr_edges[0]))

/* Generic positions (metres): no three collinear, not coplanar. */
static const double ibr_p[NA][3] = {
    {0.0, 0.0, 0.0}, {2.1, 0.3, 0.4}, {2.9, 2.2, -0.3}, {1.2, 3.4, 0.8}, {-0.9, 2.5, -0.5}, {-1.3, 0.9, 1.1},
};
static const double ibr_psi[NA] = {0.1, -1.2, 2.5, 3.0, -2.9, 0.7};

static void load_ibr(adse_vec3_t *p, adse_real_t *psi)
{
    int i;
    for (i = 0; i < NA; ++i) {
        p[i] = adse_v3((adse_real_t)ibr_p[i][0], (adse_real_t)ibr_p[i][1], (adse_real_t)ibr_p[i][2]);
        psi[i] = (adse_real_t)ibr_psi[i];
    }
}

/* Frobenius norm^2 of B^W = trace(B^T B) >= its largest eigenvalue. */
static double trace_btb(const adse_vec3_t *p, const adse_real_t *psi, int n, const adse_edge_t *e, int ne)
{
    adse_real_t B[3 * MAXE * NC];
    double s = 0.0;
    int k;
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, n, e, ne), ADSE_OK);
    for (k = 0; k < 3 * ne * 4 * n; ++k) s += (double)B[k] * (double)B[k];
    return s;
}

static void ibr_framework(void **state)
{
    adse_vec3_t p[NA];
    adse_real_t psi[NA];
    adse_real_t work[ADSE_RIGIDITY_WORK_LEN(NA, MAXE)];
    adse_rigidity_info_t info;
    double tr;
    (void)state;
    load_ibr(p, psi);
    assert_int_equal(
        adse_rigidity_analyze(&info, p, psi, NA, ibr_edges, IBR_NE, RANK_TOL, work, ADSE_RIGIDITY_WORK_LEN(NA, IBR_NE)),
        ADSE_OK);
    tr = trace_btb(p, psi, NA, ibr_edges, IBR_NE);
    print_message("IBR framework: rank %d, lambda6 %.6g, trace(B^T B) %.6g\n", info.rank, (double)info.lambda6, tr);
    assert_int_equal(info.rank, 4 * NA - 5);
    assert_true(info.ibr);
    /* lambda_6 is a genuine non-zero eigenvalue: well above the rank threshold (tol * lambda_max <= tol * trace). */
    assert_true((double)info.lambda6 > 10.0 * (double)RANK_TOL * tr);

    /* Invariance: a common world translation and yaw rotation (all psi += a) leaves B^T B's spectrum. */
    {
        adse_vec3_t p2[NA];
        adse_real_t psi2[NA];
        adse_rigidity_info_t info2;
        const adse_real_t a = ADSE_R(0.9);
        int i;
        for (i = 0; i < NA; ++i) {
            p2[i] = adse_v3_add(adse_v3_rotz(a, p[i]), adse_v3(ADSE_R(10.0), ADSE_R(-3.0), ADSE_R(2.0)));
            psi2[i] = psi[i] + a;
        }
        assert_int_equal(adse_rigidity_analyze(&info2, p2, psi2, NA, ibr_edges, IBR_NE, RANK_TOL, work,
                                               sizeof work / sizeof work[0]),
                         ADSE_OK);
        assert_int_equal(info2.rank, info.rank);
        /* Positions rounded at |p| ~ 10 m: the spectrum moves by ~ eps |p| / d relative; Jacobi adds n eps. */
        ADSE_ASSERT_REL(info2.lambda6, info.lambda6, ADSE_TEST_TOL(1e-4, 1e-11));
    }
}

/* Eq. (5): translations n1 (3 vectors), dilation n2, and the coordinated rotation n3 span N(B^W). */
static void ibr_null_space_eq5(void **state)
{
    adse_vec3_t p[NA];
    adse_real_t psi[NA];
    adse_real_t B[3 * IBR_NE * NC];
    double n[5][NC], bar[3] = {0.0, 0.0, 0.0};
    int i, v, r, c;
    (void)state;
    load_ibr(p, psi);
    assert_int_equal(adse_rigidity_matrix_world(B, p, psi, NA, ibr_edges, IBR_NE), ADSE_OK);
    for (i = 0; i < NA; ++i) {
        bar[0] += (double)p[i].x / NA;
        bar[1] += (double)p[i].y / NA;
        bar[2] += (double)p[i].z / NA;
    }
    memset(n, 0, sizeof n);
    for (i = 0; i < NA; ++i) {
        const double q[3] = {(double)p[i].x - bar[0], (double)p[i].y - bar[1], (double)p[i].z - bar[2]};
        for (c = 0; c < 3; ++c) n[c][3 * i + c] = 1.0;  /* n1 */
        for (c = 0; c < 3; ++c) n[3][3 * i + c] = q[c]; /* n2 */
        n[4][3 * i + 0] = -q[1];                        /* n3 = (I (x) S)(p - pbar), 1 */
        n[4][3 * i + 1] = q[0];
        n[4][3 * NA + i] = 1.0;
    }
    for (v = 0; v < 5; ++v) {
        for (r = 0; r < 3 * IBR_NE; ++r) {
            double s = 0.0, mag = 0.0;
            for (c = 0; c < NC; ++c) {
                s += (double)B[r * NC + c] * n[v][c];
                mag += fabs((double)B[r * NC + c] * n[v][c]);
            }
            /* Exactly zero in exact arithmetic; each B entry carries a few eps of rounding. */
            ADSE_ASSERT_NEAR(s, 0.0, 16.0 * EPS * mag + 1e-300);
        }
    }
    /* Not vacuous: moving one agent alone, or one yaw alone, is seen by B^W. */
    {
        double s0 = 0.0, s1 = 0.0;
        for (r = 0; r < 3 * IBR_NE; ++r) {
            s0 += fabs((double)B[r * NC + 0]);
            s1 += fabs((double)B[r * NC + 3 * NA + 2]);
        }
        assert_true(s0 > 0.1 && s1 > 0.1);
    }
}

static void non_rigid_detected(void **state)
{
    adse_vec3_t p[NA];
    adse_real_t psi[NA];
    adse_real_t work[ADSE_RIGIDITY_WORK_LEN(NA, MAXE)];
    adse_edge_t all[MAXE];
    adse_rigidity_info_t info;
    int i, j, ne = 0;
    (void)state;
    load_ibr(p, psi);

    /* (a) A directed chain: 5 edges, each of rank 2, so rank <= 10 < 19. */
    {
        static const adse_edge_t chain[] = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}};
        assert_int_equal(
            adse_rigidity_analyze(&info, p, psi, NA, chain, 5, RANK_TOL, work, sizeof work / sizeof work[0]), ADSE_OK);
        assert_int_equal(info.rank, 10);
        assert_false(info.ibr);
        ADSE_ASSERT_NEAR(info.lambda6, 0.0, (double)RANK_TOL * trace_btb(p, psi, NA, chain, 5));
    }
    /* (b) Collinear agents, complete directed graph: sliding along the line keeps every bearing. */
    for (i = 0; i < NA; ++i) {
        const adse_real_t s = (adse_real_t)(i * i) * ADSE_R(0.3) + (adse_real_t)i; /* uneven spacing */
        p[i] = adse_v3(ADSE_R(0.5) + ADSE_R(0.6) * s, ADSE_R(-1.0) + ADSE_R(0.48) * s, ADSE_R(0.2) + ADSE_R(0.64) * s);
        for (j = 0; j < NA; ++j)
            if (i != j) {
                all[ne].i = (uint8_t)i;
                all[ne].j = (uint8_t)j;
                ++ne;
            }
    }
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, all, ne, RANK_TOL, work, sizeof work / sizeof work[0]),
                     ADSE_OK);
    print_message("collinear: rank %d, lambda6 %.3g\n", info.rank, (double)info.lambda6);
    assert_true(info.rank < 4 * NA - 5);
    assert_false(info.ibr);
    ADSE_ASSERT_NEAR(info.lambda6, 0.0, (double)RANK_TOL * trace_btb(p, psi, NA, all, ne));

    /* (c) The same complete graph at the generic positions is IBR: (b) failed because of the geometry. */
    load_ibr(p, psi);
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, all, ne, RANK_TOL, work, sizeof work / sizeof work[0]),
                     ADSE_OK);
    assert_true(info.ibr);

    /*
     * (d) One short of IBR: agent 5 sees nobody, so nothing measures its yaw
     * (its column of B^W is zero) while its position is still pinned by the
     * others' bearings: rank exactly 4N - 6.
     */
    for (i = 0, j = 0; i < ne; ++i)
        if (all[i].i != NA - 1) all[j++] = all[i];
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, all, j, RANK_TOL, work, sizeof work / sizeof work[0]),
                     ADSE_OK);
    assert_int_equal(info.rank, 4 * NA - 6);
    assert_false(info.ibr);
}

static void analyze_rejects(void **state)
{
    adse_vec3_t p[NA];
    adse_real_t psi[NA];
    adse_real_t work[ADSE_RIGIDITY_WORK_LEN(NA, IBR_NE)];
    const size_t len = sizeof work / sizeof work[0];
    adse_rigidity_info_t info, before;
    (void)state;
    load_ibr(p, psi);
    memset(&info, 0x3c, sizeof info);
    before = info;
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, 1, ibr_edges, 0, RANK_TOL, work, len), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, ibr_edges, IBR_NE, ADSE_R(0.0), work, len), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, ibr_edges, IBR_NE, ADSE_R(1.0), work, len), ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, ibr_edges, IBR_NE, (adse_real_t)NAN, work, len),
                     ADSE_E_PARAM);
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, ibr_edges, IBR_NE, RANK_TOL, work, len - 1),
                     ADSE_E_PARAM);
    assert_memory_equal(&info, &before, sizeof info); /* ADSE_E_PARAM: untouched */
    /* coincident agents: a warning, and info filled (it was left as it was: host_sim's lambda_6^B read
     * it uninitialised, issue 16) */
    p[4] = p[3];
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, NA, ibr_edges, IBR_NE, RANK_TOL, work, len),
                     ADSE_W_DEGENERATE);
    assert_int_equal(info.rank, 0);
    assert_false(info.ibr);
    assert_true(info.lambda6 == ADSE_R(0.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bearing_values_and_status), cmocka_unit_test(body_block_vs_model_fd),
        cmocka_unit_test(world_block_vs_bearing_fd), cmocka_unit_test(full_matrix_row_layout),
        cmocka_unit_test(full_matrix_rejects),       cmocka_unit_test(ibr_framework),
        cmocka_unit_test(ibr_null_space_eq5),        cmocka_unit_test(non_rigid_detected),
        cmocka_unit_test(analyze_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
