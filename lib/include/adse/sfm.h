/*
 * adse/sfm.h - the inverse-depth SfM observer (8) of one reciprocal edge,
 * with the paper's gain design H = V C V^T, C = diag(2 sqrt(alpha lambda), h, h).
 *
 * For the 1x3 Omega = u_ij^T P_ij this is H = h I + (2 sqrt(alpha lambda) - h) v v^T,
 * v = Omega^T/|Omega|. When lambda <= lambda_floor, v is undefined and H = h I
 * (the defined fallback; counted, status ADSE_W_DEGENERATE).
 * chi_hat is bounded to [chi_min, chi_max] (finite-time escape under weak
 * excitation, design.md sect. 3); each bound hit is counted (ADSE_W_CLAMPED).
 *
 * Frames: everything in the yaw frame of the owner i. Explicit Euler.
 * With the paper's gains the fastest mode of (17) is h = 10 1/s (and
 * 2 sqrt(alpha lambda) along v), so dt = 2 ms is far inside the Euler
 * stability limit 2/max(h, 2 sqrt(alpha lambda)).
 * Cost: ~60 flops + one sqrt per call. Reentrant; no allocation.
 */
#ifndef ADSE_SFM_H
#define ADSE_SFM_H

#include "adse/linalg.h"
#include "adse/status.h"

typedef struct {
    adse_real_t alpha;        /* gain alpha of (8), > 0 (paper: 10) */
    adse_real_t h;            /* the two free eigenvalues of H, > 0 (paper: 10) [1/s] */
    adse_real_t chi_min;      /* lower bound of chi_hat, > 0 [1/m] */
    adse_real_t chi_max;      /* upper bound of chi_hat, > chi_min [1/m] */
    adse_real_t lambda_floor; /* lambda <= this: H = h I, > 0 (e.g. 1e-6) [m^2/s^2] */
    /* The stated noise (adse/sfm.h, "Under noise"): 0 = the paper's constant gains. */
    adse_real_t sigma_b;    /* bearing noise of a detection: 1-sigma angle (sigma_b^2/2 per axis) [rad] */
    adse_real_t sigma_u;    /* error density of u_ij (velocity, relative yaw) [m/s/sqrt(Hz)] */
    adse_real_t chi0_sigma; /* 1-sigma error of chi_hat(t0), relative to chi_hat(t0) [-] */
} adse_sfm_params_t;

typedef struct {
    adse_vec3_t beta_hat;  /* estimated bearing (not renormalised) */
    adse_real_t chi_hat;   /* estimated inverse distance [1/m] */
    adse_vec3_t xi;        /* last innovation beta_hat - beta */
    adse_real_t lambda;    /* last lambda_ij = u^T P u */
    uint32_t n_degenerate; /* calls with lambda <= lambda_floor */
    uint32_t n_clamped;    /* calls where chi_hat hit a bound */
    /* covariance of (beta_hat, chi_hat) for the gains under noise (sigma_b > 0) */
    adse_real_t P[4][4];
} adse_sfm_t;

/* ADSE_E_PARAM unless alpha > 0, h > 0, 0 < chi_min < chi_max, lambda_floor > 0, all finite. */
adse_status_t adse_sfm_params_check(const adse_sfm_params_t *prm);

/* beta_hat(0) = beta0, chi_hat(0) = chi0 (clamped into range), counters zeroed. */
void adse_sfm_init(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta0, adse_real_t chi0);

/*
 * One Euler step of (8) over dt_s with the current bearing beta (unit),
 * relative velocity u_ij = Rz(psi_ij) u_j - u_i and own yaw rate w_i.
 * Updates xi and lambda first (at the pre-step state), then integrates.
 * Returns ADSE_OK, ADSE_W_DEGENERATE (lambda <= lambda_floor) or
 * ADSE_W_CLAMPED (chi_hat was bounded; takes precedence when both happen,
 * each counter counts its own event); the state is updated in all three.
 * ADSE_E_DT (nothing changed) if !(dt_s > 0). Inputs must be finite and
 * beta unit (the caller validates).
 */
adse_status_t adse_sfm_step(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta, adse_vec3_t u_ij,
                            adse_real_t w_i, adse_real_t dt_s);

/* The gain H (symmetric 3x3) used for a given bearing and relative velocity
 * (eigenvalues 2 sqrt(alpha lambda) along v and h, h orthogonal to it; h I at the floor). */
adse_mat3_t adse_sfm_gain(const adse_sfm_params_t *prm, adse_vec3_t beta, adse_vec3_t u_ij);

/*
 * Under noise (sigma_b > 0): the same state and model (8), with H and alpha
 * Omega^T from the covariance P of (beta_hat, chi_hat) instead of constants:
 * an extended Kalman filter on (8)'s state. Not in the paper, which assumes
 * exact bearings. Why: with the constant gains and 0.5 deg of bearing noise
 * the observer tracks the noise (paper-1, 6 seeds: |chi-tilde| ~ 0.005 1/m,
 * t_conv_s median 16 s, scale error 3-25% at 20 s); alpha = 1 halves the
 * error but triples the noise-free convergence time. Gains that fall as the
 * information int lambda dt / sigma_b^2 accumulates give both (measured:
 * host_sim/README.md, "Noise"). The structure is the paper's: beta_hat and
 * chi_hat follow (8) between frames; at a frame the innovation beta - beta_hat
 * moves both through the Kalman gain, whose chi row plays alpha Omega and whose
 * beta block plays H; along v = P u the pair (xi_v, chi-tilde) is the same
 * second-order loop as (17), its bandwidth now set by P.
 *
 * adse_sfm_kf_init: P = diag(sigma_b^2/2 I, (chi0_sigma chi0)^2).
 * adse_sfm_kf_predict: one tick of (8) without innovation, and
 *   P <- Phi P Phi^T + Q, Phi = I + dt F (F the Jacobian of (8)'s model),
 *   Q = dt sigma_u^2 diag(chi^2 P_beta, chi^4) (u_ij's error through (8)).
 *   Updates lambda and xi = beta_hat - beta as adse_sfm_step does. Same statuses.
 * adse_sfm_kf_update: a frame's bearing beta (unit): R = sigma_b^2/2 I,
 *   K = P H^T (H P H^T + R)^-1, x += K (beta - beta_hat), P -= K H P.
 *   chi_hat is clamped as in adse_sfm_step (ADSE_W_CLAMPED).
 * Cost: ~250 flops per predict, ~150 per update; no allocation.
 */
void adse_sfm_kf_init(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta0, adse_real_t chi0);
adse_status_t adse_sfm_kf_predict(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta, adse_vec3_t u_ij,
                                  adse_real_t w_i, adse_real_t dt_s);
adse_status_t adse_sfm_kf_update(adse_sfm_t *s, const adse_sfm_params_t *prm, adse_vec3_t beta);

#endif /* ADSE_SFM_H */
