/* rigidity.c - bearing model (2) and bearing rigidity matrices (3)-(5). */
#include <string.h>

#include "adse/rigidity.h"

/*
 * Eq. (2). Shared by every function of this file so that all of them agree on
 * when an edge is degenerate. R_i^T v = Rz(-psi_i) v.
 */
static adse_status_t edge_geometry(adse_vec3_t *beta, adse_real_t *d_ij, adse_vec3_t p_i, adse_real_t psi_i,
                                   adse_vec3_t p_j)
{
    const adse_vec3_t p_ij = adse_v3_sub(p_j, p_i);
    adse_real_t d;
    if (!adse_v3_isfinite(p_i) || !adse_v3_isfinite(p_j) || !isfinite(psi_i)) return ADSE_E_PARAM;
    d = adse_v3_norm(p_ij);
    if (!isfinite(d)) return ADSE_E_PARAM; /* p_j - p_i overflowed */
    if (!(d > ADSE_R(0.0))) return ADSE_W_DEGENERATE;
    *d_ij = d;
    *beta = adse_v3_rotz_cs(ADSE_COS(psi_i), -ADSE_SIN(psi_i), adse_v3_scale(p_ij, ADSE_R(1.0) / d));
    return ADSE_OK;
}

adse_status_t adse_bearing(adse_vec3_t *beta_ij, adse_vec3_t p_i_w, adse_real_t psi_i_rad, adse_vec3_t p_j_w)
{
    adse_real_t d;
    ADSE_ASSERT(beta_ij != NULL);
    return edge_geometry(beta_ij, &d, p_i_w, psi_i_rad, p_j_w);
}

/* -S beta = -(e3 x beta): the yaw-rate column shared by (4) and B^W. */
static adse_vec3_t minus_s_beta(adse_vec3_t beta) { return adse_v3_neg(adse_v3_skew_e3(beta)); }

/* Eq. (4). */
void adse_rigidity_body_block(adse_body_block_t *out, adse_vec3_t beta_ij, adse_real_t d_ij, adse_real_t psi_ij_rad)
{
    adse_mat3_t p;
    ADSE_ASSERT(out != NULL && d_ij > ADSE_R(0.0));
    p = adse_m3_scale(adse_m3_projector(beta_ij), ADSE_R(1.0) / d_ij);
    out->d_u_i = adse_m3_scale(p, ADSE_R(-1.0));
    out->d_u_j = adse_m3_mul(p, adse_m3_rotz(psi_ij_rad));
    out->d_w_i = minus_s_beta(beta_ij);
}

/*
 * World-frame blocks: d beta / d p_j = R_i^T (I - b b^T)/d with b = R_i beta
 * the world-frame bearing, and R_i^T (I - b b^T) = P_ij R_i^T; d/d psi_i of
 * Rz(psi_i)^T is -S Rz(psi_i)^T (S commutes with Rz).
 */
adse_status_t adse_rigidity_world_block(adse_world_block_t *out, adse_vec3_t p_i_w, adse_real_t psi_i_rad,
                                        adse_vec3_t p_j_w)
{
    adse_vec3_t beta;
    adse_real_t d;
    adse_mat3_t m;
    adse_status_t st;
    ADSE_ASSERT(out != NULL);
    st = edge_geometry(&beta, &d, p_i_w, psi_i_rad, p_j_w);
    if (st != ADSE_OK) return st;
    m = adse_m3_mul(adse_m3_scale(adse_m3_projector(beta), ADSE_R(1.0) / d),
                    adse_m3_transpose(adse_m3_rotz(psi_i_rad)));
    out->beta = beta;
    out->d_p_i = adse_m3_scale(m, ADSE_R(-1.0));
    out->d_p_j = m;
    out->d_psi_i = minus_s_beta(beta);
    return ADSE_OK;
}

static void put_m3(adse_real_t *row0, int ncols, int col0, adse_mat3_t m)
{
    int r, c;
    for (r = 0; r < 3; ++r)
        for (c = 0; c < 3; ++c) row0[r * ncols + col0 + c] = m.m[r][c];
}

static void put_col(adse_real_t *row0, int ncols, int col, adse_vec3_t v)
{
    row0[col] = v.x;
    row0[ncols + col] = v.y;
    row0[2 * ncols + col] = v.z;
}

/*
 * Both full matrices. Every edge is validated before B is written, so a
 * rejected call leaves B untouched; the body matrix is (3): B^W diag(R_i, I),
 * whose row block is (4).
 */
static adse_status_t fill_matrix(adse_real_t *B, const adse_vec3_t *p_w, const adse_real_t *psi_rad, int n_agents,
                                 const adse_edge_t *edges, int n_edges, bool body)
{
    const int ncols = 4 * n_agents;
    int k;
    ADSE_ASSERT(B != NULL && p_w != NULL && psi_rad != NULL && (edges != NULL || n_edges == 0));
    if (n_agents < 1 || n_edges < 0) return ADSE_E_PARAM;

    for (k = 0; k < n_edges; ++k) {
        const int i = edges[k].i, j = edges[k].j;
        adse_vec3_t beta;
        adse_real_t d;
        adse_status_t st;
        if (i >= n_agents || j >= n_agents || i == j) return ADSE_E_PARAM;
        st = edge_geometry(&beta, &d, p_w[i], psi_rad[i], p_w[j]);
        if (st != ADSE_OK) return st;
        if (!isfinite(psi_rad[j])) return ADSE_E_PARAM;
    }

    memset(B, 0, (size_t)3 * (size_t)n_edges * (size_t)ncols * sizeof *B);
    for (k = 0; k < n_edges; ++k) {
        const int i = edges[k].i, j = edges[k].j;
        adse_real_t *row0 = B + (size_t)3 * (size_t)k * (size_t)ncols;
        if (body) {
            adse_body_block_t blk;
            /* Initialised only for static analysis: the first pass proved this edge OK. */
            adse_vec3_t beta = adse_v3_zero();
            adse_real_t d = ADSE_R(1.0);
            (void)edge_geometry(&beta, &d, p_w[i], psi_rad[i], p_w[j]);
            adse_rigidity_body_block(&blk, beta, d, psi_rad[j] - psi_rad[i]);
            put_m3(row0, ncols, 3 * i, blk.d_u_i);
            put_m3(row0, ncols, 3 * j, blk.d_u_j);
            put_col(row0, ncols, 3 * n_agents + i, blk.d_w_i);
        } else {
            adse_world_block_t blk;
            (void)adse_rigidity_world_block(&blk, p_w[i], psi_rad[i], p_w[j]);
            put_m3(row0, ncols, 3 * i, blk.d_p_i);
            put_m3(row0, ncols, 3 * j, blk.d_p_j);
            put_col(row0, ncols, 3 * n_agents + i, blk.d_psi_i);
        }
    }
    return ADSE_OK;
}

adse_status_t adse_rigidity_matrix_world(adse_real_t *B, const adse_vec3_t *p_w, const adse_real_t *psi_rad,
                                         int n_agents, const adse_edge_t *edges, int n_edges)
{
    return fill_matrix(B, p_w, psi_rad, n_agents, edges, n_edges, false);
}

adse_status_t adse_rigidity_matrix_body(adse_real_t *B, const adse_vec3_t *p_w, const adse_real_t *psi_rad,
                                        int n_agents, const adse_edge_t *edges, int n_edges)
{
    return fill_matrix(B, p_w, psi_rad, n_agents, edges, n_edges, true);
}

/* Enough for any 4N <= 128 matrix: Jacobi converges quadratically, typically in < 10 sweeps. */
#define RIGIDITY_MAX_SWEEPS 50

adse_status_t adse_rigidity_analyze(adse_rigidity_info_t *info, const adse_vec3_t *p_w, const adse_real_t *psi_rad,
                                    int n_agents, const adse_edge_t *edges, int n_edges, adse_real_t tol_rel,
                                    adse_real_t *work, size_t work_len)
{
    int n, rows, r, c, k, sweeps;
    adse_real_t *B, *BtB, *eig;
    adse_status_t st;

    ADSE_ASSERT(info != NULL && work != NULL);
    /* 4N >= 6 so that lambda_6 exists. */
    if (n_agents < 2 || n_edges < 0 || !(tol_rel > ADSE_R(0.0) && tol_rel < ADSE_R(1.0)) ||
        work_len < ADSE_RIGIDITY_WORK_LEN(n_agents, n_edges))
        return ADSE_E_PARAM;

    n = 4 * n_agents;
    rows = 3 * n_edges;
    B = work;
    BtB = B + (size_t)rows * (size_t)n;
    eig = BtB + (size_t)n * (size_t)n;
    st = adse_rigidity_matrix_world(B, p_w, psi_rad, n_agents, edges, n_edges);
    if (st == ADSE_W_DEGENERATE) {
        /* coincident agents: their bearing is undefined, the framework not rigid */
        info->rank = 0;
        info->ibr = false;
        info->lambda6 = ADSE_R(0.0);
    }
    if (st != ADSE_OK) return st;

    /*
     * rank(B) = rank(B^T B) and the eigenvalues of B^T B are the squared
     * singular values of B; the null space of B^W is that of B (3), so either
     * matrix gives the same rank and lambda_6.
     */
    for (r = 0; r < n; ++r) {
        for (c = r; c < n; ++c) {
            adse_real_t s = ADSE_R(0.0);
            for (k = 0; k < rows; ++k) s += B[(size_t)k * (size_t)n + (size_t)r] * B[(size_t)k * (size_t)n + (size_t)c];
            BtB[r * n + c] = s;
            BtB[c * n + r] = s;
        }
    }
    sweeps = adse_linalg_sym_eig(BtB, eig, n, RIGIDITY_MAX_SWEEPS);

    /* Eigenvalues are ascending: the largest is last. */
    info->rank = 0;
    for (k = 0; k < n; ++k)
        if (eig[k] > tol_rel * eig[n - 1]) ++info->rank;
    info->ibr = info->rank == n - 5;
    info->lambda6 = eig[5];
    return sweeps < 0 ? ADSE_W_DEGENERATE : ADSE_OK;
}
