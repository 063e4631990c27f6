/*
 * adse/rigidity.h - bearing model (2) and bearing rigidity matrices (3)-(5).
 *
 * Frames: world W; yaw frame of agent i rotated by R_i = Rz(psi_i).
 * Column layout of every full matrix: [p_1 .. p_N (3N), psi_1 .. psi_N (N)]
 * for the world-frame matrix B^W, [u_1 .. u_N, w_1 .. w_N] for the body one.
 * Row block k (3 rows) belongs to edge e_k = (i, j) in the order given.
 * Row-major storage, caller-owned. Reentrant; no allocation.
 */
#ifndef ADSE_RIGIDITY_H
#define ADSE_RIGIDITY_H

#include "adse/linalg.h"
#include "adse/status.h"

/* A directed sensing edge: agent i measures the bearing of agent j. */
typedef struct {
    adse_id_t i, j;
} adse_edge_t;

/*
 * Bearing (2): beta_ij = R_i^T (p_j - p_i)/|p_j - p_i| (yaw frame of i).
 * ADSE_W_DEGENERATE and *beta untouched when the agents coincide;
 * ADSE_E_PARAM, *beta untouched, on non-finite input (or p_j - p_i overflowing).
 * The same two rules apply to every function below that takes a configuration.
 */
adse_status_t adse_bearing(adse_vec3_t *beta_ij, adse_vec3_t p_i_w, adse_real_t psi_i_rad, adse_vec3_t p_j_w);

/* The three non-zero blocks of one row block of the body-frame matrix (4). */
typedef struct {
    adse_mat3_t d_u_i; /* -(1/d_ij) P_ij            */
    adse_mat3_t d_u_j; /*  (1/d_ij) P_ij Rz(psi_ij) */
    adse_vec3_t d_w_i; /* -S beta_ij                */
} adse_body_block_t;

/* Block (4) from the bearing, the distance (> 0, asserted) and psi_ij = psi_j - psi_i. */
void adse_rigidity_body_block(adse_body_block_t *out, adse_vec3_t beta_ij, adse_real_t d_ij, adse_real_t psi_ij_rad);

/* The three non-zero blocks of one row block of the world-frame matrix B^W. */
typedef struct {
    adse_vec3_t beta;    /* beta_ij at this configuration          */
    adse_mat3_t d_p_i;   /* -(1/d_ij) P_ij R_i^T                   */
    adse_mat3_t d_p_j;   /*  (1/d_ij) P_ij R_i^T                   */
    adse_vec3_t d_psi_i; /* -S beta_ij                             */
} adse_world_block_t;

/* World block at (p_i, psi_i, p_j). ADSE_W_DEGENERATE if p_i == p_j (out untouched). */
adse_status_t adse_rigidity_world_block(adse_world_block_t *out, adse_vec3_t p_i_w, adse_real_t psi_i_rad,
                                        adse_vec3_t p_j_w);

/*
 * Full world-frame matrix B^W (3*n_edges x 4*n_agents, row-major, zeroed
 * first) at configuration (p_w[n_agents], psi_rad[n_agents]).
 * ADSE_E_PARAM on n_agents < 1, n_edges < 0, an edge naming an agent
 * >= n_agents or i == j; ADSE_W_DEGENERATE when two agents of an edge
 * coincide. Every edge is checked before B is written: on any non-OK status
 * B is untouched. Agents that appear in no edge are not read.
 */
adse_status_t adse_rigidity_matrix_world(adse_real_t *B, const adse_vec3_t *p_w, const adse_real_t *psi_rad,
                                         int n_agents, const adse_edge_t *edges, int n_edges);

/* Full body-frame matrix B (same layout, velocities as columns), eq. (3). */
adse_status_t adse_rigidity_matrix_body(adse_real_t *B, const adse_vec3_t *p_w, const adse_real_t *psi_rad,
                                        int n_agents, const adse_edge_t *edges, int n_edges);

/* Result of the rigidity analysis of a framework. */
typedef struct {
    int rank;            /* numerical rank of B (eigenvalues of B^T B above tol) */
    bool ibr;            /* infinitesimally bearing rigid: rank == 4N - 5 */
    adse_real_t lambda6; /* lambda_6^B: 6th smallest eigenvalue of B^T B (the smallest
                              non-zero one when the framework is IBR) */
} adse_rigidity_info_t;

/*
 * Workspace (in adse_real_t elements) that adse_rigidity_analyze needs:
 * B^W (3E x 4N), then B^T B (4N x 4N), then its 4N eigenvalues.
 */
#define ADSE_RIGIDITY_WORK_LEN(n_agents, n_edges)                                                                      \
    ((size_t)3 * (size_t)(n_edges)*4u * (size_t)(n_agents) + 16u * (size_t)(n_agents) * (size_t)(n_agents) +           \
     4u * (size_t)(n_agents))

/*
 * Rank, IBR test and lambda_6^B of the world-frame matrix at (p_w, psi_rad),
 * using the symmetric eigen-solver on caller-provided workspace
 * (work_len >= ADSE_RIGIDITY_WORK_LEN). tol_rel: an eigenvalue counts as
 * non-zero above tol_rel * largest eigenvalue; choose it well above the
 * rounding level of B^T B (~4N eps): 1e-4 in float, 1e-9 in double for N <= 8.
 * Cost O(E N^2) to form B^T B plus O((4N)^3) per Jacobi sweep.
 * ADSE_E_PARAM (info untouched) on n_agents < 2, tol_rel outside (0, 1), a
 * short workspace or any rejection of adse_rigidity_matrix_world;
 * ADSE_W_DEGENERATE on coincident agents with info = {rank 0, not IBR,
 * lambda6 0} (their bearing is undefined: not rigid; every status but
 * ADSE_E_PARAM fills info), or with info filled from the unconverged
 * diagonal if Jacobi did not converge (never observed; 50 sweeps).
 */
adse_status_t adse_rigidity_analyze(adse_rigidity_info_t *info, const adse_vec3_t *p_w, const adse_real_t *psi_rad,
                                    int n_agents, const adse_edge_t *edges, int n_edges, adse_real_t tol_rel,
                                    adse_real_t *work, size_t work_len);

#endif /* ADSE_RIGIDITY_H */
