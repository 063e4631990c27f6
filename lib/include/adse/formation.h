/*
 * adse/formation.h - bearing formation control and active scale estimation in
 * its null space (paper Sect. IV-B: (13)-(16), Fig. 1).
 *
 * Formation task ([18], [26]): reach a configuration bearing congruent to a
 * desired framework (G, q_d), i.e. drive
 *
 *   J(q) = 1/2 sum_{(i,j) in E} |beta_ij - beta^d_ij|^2 = sum (1 - beta_ij^T beta^d_ij)
 *
 * to zero. With the bearing kinematics (7),
 *   beta_ij' = -w_i S beta_ij + chi_ij P_ij (Rz(psi_ij) u_j - u_i),
 * the gradient flow u_i = -k_F dJ'/du_i, w_i = -k_F dJ'/dw_i is, in agent i's
 * yaw frame (S = [e3]x, P_ij = I - beta_ij beta_ij^T, psi_ij = psi_j - psi_i):
 *
 *   u^F_i = -k_F sum_{j: i measures j} chi_ij P_ij beta^d_ij
 *           +k_F sum_{j: j measures i} chi_ji Rz(psi_ij) P_ji beta^d_ji
 *   w^F_i = -k_F sum_{j: i measures j} beta^d_ij^T S beta_ij
 *
 * so J' = -(1/k_F) sum_i (|u^F_i|^2 + (w^F_i)^2) <= 0 (the inputs enter J'
 * through agent i's own frame only, so this is an exact gradient flow in
 * (p, psi) as well). J is invariant to translation, scaling and a common
 * rotation about z (the null space (5)); the flow stops on a configuration BC
 * to q_d. chi is taken from the agent's estimate (1 / |p_hat_j - p_hat_i|): it
 * only weights the edges and is positive whatever the estimate's scale.
 *
 * Null-space active perception: the common rotation n_3 about the
 * barycenter p_bar changes no bearing; its share in agent i's input is
 *
 *   (13)  u_i = u^F_i + w_lambda r_i,  r_i = Rz(psi_i)^T S (p_i - p_bar),
 *         w_i = w^F_i + w_lambda
 *   (14)  d lambda-bar / d w_lambda = sum_i (d lambda-bar / d u_i) r_i
 *   (15)  w_lambda' = -k_w w_lambda + k'_lambda k_E(E) gamma / (gamma + lambda-bar) (14)
 *   (16)  k_E: [E_lo, E_hi] -> [0, 1] smooth (C-infinity) and monotone
 *
 * Every agent integrates its own copy of w_lambda from consensus estimates
 * of lambda-bar, E and the sum (14), so the copies agree to the consensus
 * error (Fig. 1). Pure functions; no state; reentrant.
 *
 * Starting (15): w_lambda = 0 is an equilibrium. Near it, with the formation
 * motion u^F still large, d lambda-bar / d w_lambda is dominated by the cross
 * term between u^F and the rotation, whose sign wanders, and the factor
 * gamma/(gamma + lambda-bar) is small: w_lambda grows at ~1/s at best. Once
 * u^F has died out the growth rate is -k_w + 4 c k'_lambda (c = lambda-bar /
 * w_lambda^2 of the pure rotation, a few m^2), but by then E, which only
 * measures chi-tilde while the motion excites (Prop. 1), has closed the gate
 * (16). Measured on paper-4: from w_lambda(t0) = 0 t_conv_s was 2.73 s, from
 * 0.1 never, from the bound 0.6 1.566 s.
 *
 * adse does two things the paper does not (both measured on paper-4):
 * - E counts as E_hi for an edge whose observer has not yet been excited
 *   (agent_edges.c), so (16) stays open until E can tell;
 * - while the gate is open, |w_lambda| is raised toward k_E w_max at the rate
 *   k_x (the sign of w_lambda kept, + from 0): the excitation that (16) asks
 *   for, reached in ~1/k_x whatever w0; (15) as printed acts on top and,
 *   once k_E drops, takes w_lambda back to 0. With k_x = 20 /s: t_conv_s
 *   1.428 / 1.424 / 1.418 / 1.40 s from w0 = 0 / 0.1 / 0.6 / -0.3.
 * Then (15) with k_E = 1 settles at |w_lambda| = w_max (the bound).
 */
#ifndef ADSE_FORMATION_H
#define ADSE_FORMATION_H

#include "adse/linalg.h"
#include "adse/status.h"

/*
 * Add the term of an edge agent i measures: beta_ij (unit, i's yaw frame),
 * desired beta^d_ij (unit), chi_ij = 1/d_ij > 0, gain k_F > 0.
 *   *u_F += -k_F chi P_ij beta^d,  *w_F += -k_F beta^d^T S beta
 */
void adse_formation_add_out(adse_vec3_t *u_F, adse_real_t *w_F, adse_vec3_t beta_ij, adse_vec3_t beta_des_ij,
                            adse_real_t chi_ij, adse_real_t k_F);

/*
 * Add the term of an edge the neighbour j measures: beta_ji and beta^d_ji in
 * j's yaw frame, chi_ji = 1/d_ij, psi_ij = psi_j - psi_i (rotates j's frame
 * into i's).   *u_F += k_F chi Rz(psi_ij) P_ji beta^d_ji
 */
void adse_formation_add_in(adse_vec3_t *u_F, adse_vec3_t beta_ji, adse_vec3_t beta_des_ji, adse_real_t chi_ji,
                           adse_real_t psi_ij, adse_real_t k_F);

/*
 * Bound the formation input to a speed: when |u^F| > u_max, (u^F, w^F) are
 * scaled by the same factor u_max/|u^F| (true when that happened). Scaling an
 * agent's share of the gradient by a positive factor keeps J' <= 0, so the
 * law still descends; it lets k_F be high enough for a fast final approach
 * (near q_d the flow's rate is ~ k_F chi^2 times the weakest mode of the
 * bearing Laplacian) without commanding large speeds far from it.
 */
bool adse_formation_saturate(adse_vec3_t *u_F, adse_real_t *w_F, adse_real_t u_max);

/* r_i of (13): Rz(psi_i)^T S (p_i - p_bar), in i's yaw frame [m]. */
adse_vec3_t adse_nullspace_dir(adse_real_t psi_i, adse_vec3_t p_i, adse_vec3_t p_bar);

/* (16): 0 for E <= E_lo, 1 for E >= E_hi, and in between
 *   k_E = g(s) / (g(s) + g(1 - s)),  s = (E - E_lo)/(E_hi - E_lo),  g(s) = exp(-1/s),
 * C-infinity everywhere (all derivatives vanish at both ends), strictly
 * increasing on (E_lo, E_hi), k_E(mid) = 1/2. Needs 0 <= E_lo < E_hi (ASSERTed);
 * NaN E gives 0 (optimisation off). */
adse_real_t adse_k_E(adse_real_t E, adse_real_t E_lo, adse_real_t E_hi);

typedef struct {
    adse_real_t k_w;      /* damping of (15) (paper: 1) [1/s] */
    adse_real_t gamma;    /* (15) (paper: 0.05) [m^2/s^2] */
    adse_real_t k_lambda; /* k'_lambda of (15) (paper: 2) */
    adse_real_t w_max;    /* |w_lambda| bound (a vehicle's yaw-rate limit) [rad/s] */
    adse_real_t w0;       /* w_lambda(t0), the same in every agent, |w0| <= w_max [rad/s] */
    adse_real_t k_x;      /* excitation: |w_lambda| raised toward k_E w_max at this rate (0: (15) as printed) [1/s] */
} adse_nullspace_params_t;

/* ADSE_E_PARAM unless k_w, gamma, k_lambda, w_max are finite and > 0 and |w0| <= w_max. */
adse_status_t adse_nullspace_params_check(const adse_nullspace_params_t *prm);

/*
 * One explicit Euler step of (15) from w_lambda with the sum (14) grad_w,
 * lambda-bar >= 0 and k_E in [0, 1]:
 *   w + dt (-k_w w + k_lambda k_E gamma/(gamma + lambda_bar) grad_w)
 *     + sgn(w) max(0, k_E w_max - |w|) (1 - exp(-k_x dt))   (the excitation, above),
 * bounded to +-w_max (*clamped, may be NULL, tells whether the bound acted).
 * Stable for dt k_w < 2 (the caller's parameter check). A non-finite
 * grad_w or lambda_bar contributes nothing (the damping still acts).
 */
adse_real_t adse_wlambda_step(adse_real_t w_lambda, adse_real_t grad_w, adse_real_t lambda_bar, adse_real_t k_E,
                              const adse_nullspace_params_t *prm, adse_real_t dt_s, bool *clamped);

#endif /* ADSE_FORMATION_H */
