/*
 * adse/observ.h - observability of the SfM problem and the unconstrained
 * active law (paper (11), (12)).
 *
 * lambda_ij = u_ij^T P_ij u_ij (the only eigenvalue of Omega Omega^T);
 * lambda-bar = (sum lambda^p)^(1/p), p < 0 (paper: -5), a smooth minimum.
 * lambda is floored at lambda_floor before the negative power (flagged).
 * Choose the floor so that (number of edges) * floor^p stays finite in
 * float (p = -5: floor >= 1e-7). The team's consensus on lambda^p runs in
 * ln (adse/consensus.h, 'Log channel') and holds any such range; the
 * default 1e-2 (adse/params.h) is for the gradient: at 1e-4 paper-1's t_conv
 * median over 10 seeds was 1.95 s against 1.79 s, the weakest edges' weights
 * (lambda_ij / lambda-bar)^(p-1) taking the whole gradient early on.
 * Integer exponents with |p| <= 16 are computed by multiplication, others by pow.
 * Everything in the yaw frame of the computing agent. Reentrant; no state.
 */
#ifndef ADSE_OBSERV_H
#define ADSE_OBSERV_H

#include "adse/linalg.h"
#include "adse/status.h"

/* lambda_ij = |P_ij u_ij|^2 for unit beta_ij. */
adse_real_t adse_observ_lambda(adse_vec3_t beta_ij, adse_vec3_t u_ij);

/* max(lambda, floor)^p. *floored (may be NULL) tells whether the floor acted. */
adse_real_t adse_observ_pow(adse_real_t lambda, adse_real_t p, adse_real_t floor, bool *floored);

/* lambda-bar = sum_pow^(1/p) for sum_pow > 0; 0 for sum_pow <= 0 or non-finite. */
adse_real_t adse_observ_lambda_bar(adse_real_t sum_pow, adse_real_t p);

/*
 * One edge's contribution to (d lambda-bar / d u_i)^T:
 *   -2 min(1, (lambda_ij / lambda_bar)^(p-1)) P_ij u_ij
 * The factor is capped at 1 since a true lambda-bar never exceeds any
 * lambda_ij; the cap only acts on a (consensus) estimate of lambda-bar that
 * is too large. *capped (may be NULL) tells whether it acted. lambda_ij in
 * the factor is floored like in adse_observ_pow. Zero vector when
 * lambda_bar <= 0 (or NaN). Summed over i's reciprocal edges this is
 * (d lambda-bar / d u_i)^T of (12).
 */
adse_vec3_t adse_observ_grad_edge(adse_vec3_t beta_ij, adse_vec3_t u_ij, adse_real_t lambda_bar, adse_real_t p,
                                  adse_real_t lambda_floor, bool *capped);

typedef struct {
    adse_real_t k_nu;     /* speed-norm gain of (12) (paper: 10) [1/s] */
    adse_real_t nu_star;  /* desired nu = |u|^2/2 (paper: 0.25) [m^2/s^2] */
    adse_real_t k_lambda; /* gradient gain of (12) (paper: 15), >= 0 (0: constant direction) */
} adse_active_params_t;

/* ADSE_E_PARAM unless k_nu > 0, nu_star > 0, k_lambda >= 0, all finite. */
adse_status_t adse_active_params_check(const adse_active_params_t *prm);

/*
 * One step of (12),
 *   u_dot = -(k_nu/2) (nu - nu*)/nu u + k_lambda (I - u u^T/(2 nu)) grad,
 * nu = |u|^2/2, grad = (d lambda-bar / d u_i)^T. The second term is
 * orthogonal to u, so nu' = -k_nu (nu - nu*) exactly: the step sets
 * |u_next|^2/2 = nu* + (nu - nu*) exp(-k_nu dt) (exact, monotone, no overshoot
 * whatever dt is) and turns the direction by an Euler step of the second term,
 * u_next = sqrt(2 nu_next) d/|d| with d = u + dt k_lambda (I - u u^T/|u|^2) grad.
 * ADSE_W_DEGENERATE and *u_next = u_i when |u_i|^2 <= ADSE_REAL_EPS * 2 nu*
 * (the direction is undefined there). ADSE_E_DT (*u_next untouched) if
 * !(dt_s > 0). Inputs must be finite (the caller validates).
 * Cost: ~30 flops, one exp, one sqrt, one divide.
 */
adse_status_t adse_active_step(adse_vec3_t *u_next, adse_vec3_t u_i, adse_vec3_t grad, const adse_active_params_t *prm,
                               adse_real_t dt_s);

#endif /* ADSE_OBSERV_H */
