/*
 * adse/localize.h - agent i's row of the decentralized bearing localization
 * filter (6), with virtual distances 1/chi-hat on reciprocal edges.
 *
 * All estimates live in the team's shared estimation frame (hats):
 *   p_hat_i' = k_L [ sum_{out (i,j)} -(1/d_ij) R_i P_ij beta_ij_meas
 *                  + sum_{in (k,i)}  (1/d_ki) R_k P_ki beta_ki_meas ]
 *            + Rz(psi_hat_i) u_i
 *            + k_d sum_{recip (i,j)} (|p_hat_ij|^2 - d_ij^2) p_hat_ij
 *   psi_hat_i' = k_L sum_{out (i,j)} -(S beta_hat_ij)^T beta_ij_meas + w_i
 * where d, R, P, beta_hat are evaluated at the estimate. The distance term
 * descends (|p_hat_ij|^2 - d^2)^2 / 4 (the paper prints the opposite sign of
 * D_lk; this is the sign that converges, see tests).
 *
 * Integration: explicit Euler, automatically sub-stepped (neighbours held)
 * when dt exceeds the local stability bound 1/rho, rho estimated from the
 * gains and the estimated distances; k_L = 100 at 2 ms is near that bound for
 * short distances. Reentrant; no allocation.
 */
#ifndef ADSE_LOCALIZE_H
#define ADSE_LOCALIZE_H

#include "adse/linalg.h"
#include "adse/status.h"

typedef struct {
    adse_vec3_t p;        /* position estimate [m], shared estimation frame */
    adse_real_t psi;      /* yaw estimate [rad] */
} adse_pose_t;

/* An edge term of the gradient: the neighbour's estimate and the measured bearing. */
typedef struct {
    adse_pose_t nbr;          /* neighbour's estimated pose (extrapolated to now by the caller) */
    adse_vec3_t beta_meas;    /* out edge: beta_ij measured by i; in edge: beta_ki measured by k */
} adse_loc_bearing_t;

/* A virtual distance on a reciprocal edge. */
typedef struct {
    adse_vec3_t p_nbr;        /* neighbour's estimated position */
    adse_real_t d;            /* virtual distance 1/chi_hat [m], > 0 */
} adse_loc_dist_t;

typedef struct {
    adse_real_t k_L;          /* bearing gain (paper: 100) */
    adse_real_t k_d;          /* distance gain (paper: 1) [1/(m^2 s)] */
    adse_real_t d_min;        /* estimated distances are floored here in 1/d [m] */
    int max_substeps;         /* upper bound on automatic sub-steps (>= 1) */
} adse_loc_params_t;

typedef struct {
    adse_vec3_t p_dot;        /* last total rate of p_hat_i [m/s] */
    adse_real_t psi_dot;      /* last total rate of psi_hat_i [rad/s] */
    int substeps;             /* sub-steps used by the last call */
} adse_loc_rate_t;

adse_status_t adse_loc_params_check(const adse_loc_params_t *prm);

/*
 * Rate of agent i's estimate at 'self' (no integration).
 * out: n_out bearings i measures; in: n_in bearings others measure of i;
 * dist: n_dist virtual distances. u_i yaw-frame velocity, w_i yaw rate.
 */
void adse_loc_rate(adse_vec3_t *p_dot, adse_real_t *psi_dot, const adse_loc_params_t *prm, adse_pose_t self,
                   adse_vec3_t u_i, adse_real_t w_i,
                   const adse_loc_bearing_t *out, int n_out, const adse_loc_bearing_t *in, int n_in,
                   const adse_loc_dist_t *dist, int n_dist);

/*
 * Integrate agent i's estimate over dt_s (sub-stepping as needed); psi
 * wrapped to [-pi, pi). rate (may be NULL) receives the rate at the start and
 * the sub-step count. ADSE_W_CLAMPED when max_substeps limited the
 * sub-stepping (the step is still taken).
 */
adse_status_t adse_loc_step(adse_pose_t *self, adse_loc_rate_t *rate, const adse_loc_params_t *prm,
                            adse_vec3_t u_i, adse_real_t w_i,
                            const adse_loc_bearing_t *out, int n_out, const adse_loc_bearing_t *in, int n_in,
                            const adse_loc_dist_t *dist, int n_dist, adse_real_t dt_s);

#endif /* ADSE_LOCALIZE_H */
