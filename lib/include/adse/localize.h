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
 * when dt exceeds the local stability bound. The stiffness of agent i's own
 * 4 coordinates is bounded, at the start of the step, by
 *   rho = k_L [ sum_out (1/d^2 + |beta_hat_xy|^2) + sum_in 1/d^2 ]
 *       + k_d sum_dist max(0, 3 |p_hat_ij|^2 - d_ij^2)
 * (per edge the bearing curvature is 1/d^2 at the solution and at most
 * 2/sqrt(3) d^-2 anywhere; 3|p|^2 - d^2 is the largest eigenvalue of the
 * Hessian of (|p|^2 - d^2)^2 / 4), and n = ceil(dt rho / ADSE_LOC_SUBSTEP_C)
 * sub-steps of dt/n are taken, n <= max_substeps. With c = 1 every local mode
 * has h lambda <= 1.16 < 2 and does not overshoot near the solution. At
 * k_L = 100, dt = 2 ms a single edge needs sub-steps below d = sqrt(k_L dt)
 * = 0.45 m; on the 6-agent test team at 0.2 - 0.6 m, plain Euler stalls at
 * e_L ~ 0.5 while the sub-stepped filter (<= 8 sub-steps) converges as at
 * nominal size (tests). With neighbours held, each agent's linearised update
 * contracts for any stiffness.
 *
 * The team's update is a block-Jacobi iteration with one exchange per tick,
 * and sub-steps cannot stabilise that: both ends of a reciprocal edge apply
 * the distance term in the same tick, so along p_ij the relative error is
 * multiplied by about 1 - 2 dt k_d h per tick (h = 3|p|^2 - d^2 = 2 d^2 at the
 * solution), which leaves the unit circle once dt k_d 2 d^2 > 1: at k_d = 1,
 * dt = 2 ms, for d > 15.8 m (host_sim paper-2, where random motion spreads the
 * team to 16 m, diverged exactly there). The neighbour's position is also
 * old: it left the neighbour age_s ago (one tick at least) and our update
 * shows in its next one, a loop delay of tau = dt + age_s; with 2 ticks of
 * latency and 10% loss the team diverged at d ~ 10 m. adse_loc_step therefore
 * uses, per edge, the gain min(k_d, ADSE_LOC_EXCHANGE_C / (tau h)): with one
 * tick of latency the paper's k_d up to d = 11.2 m and a per-tick contraction
 * of at most 1/2 beyond; proportionally less for older data.
 *
 * The bearing terms close the same loop (not in the paper, whose analysis is
 * in continuous time): an out edge (i,j) moves p_i and psi_i, and j applies
 * the same bearing as its in edge, each from the other's estimate of a tick
 * or more ago. Their stiffness is k_L (1/d^2 + |b_xy|^2) for an out edge and
 * k_L/d^2 for an in edge, so with the paper's k_L = 100 and a 2 ms tick a
 * pair closer than ~0.9 m corrects more than half its relative error per
 * tick from each end and overshoots: measured on a static reciprocal pair at
 * 0.3 m, e_L stayed at 0.04 (the estimates flip every tick), at 0.2 m 0.04.
 * adse_loc_step uses, per bearing term, min(k_L, ADSE_LOC_EXCHANGE_C / (tau s))
 * with s that stiffness over k_L and tau = dt + age_s: unchanged beyond
 * ~0.9 m at one tick of latency, a per-tick contraction of at most 1/2 below.
 * adse_loc_rate (no tick) applies the paper's k_L.
 *
 * Estimated distances are floored at d_min in 1/d (and in rho); an edge whose
 * two estimates are closer than ADSE_LOC_COINCIDENT_M has no bearing and is
 * skipped (ADSE_W_DEGENERATE). All neighbour data, bearings and distances
 * must be finite (the caller validates); n_out, n_in, n_dist in
 * [0, ADSE_MAX_NEIGHBORS]. Cost per edge per sub-step: ~45 flops, a sqrt, 2 divisions; one
 * sin/cos pair per sub-step plus one per in-edge per call. Reentrant; no
 * allocation; self is written only on success (ADSE_OK or a warning).
 */
#ifndef ADSE_LOCALIZE_H
#define ADSE_LOCALIZE_H

#include "adse/linalg.h"
#include "adse/status.h"

/* Sub-step safety constant c (< 2): each sub-step has h rho <= c. */
#define ADSE_LOC_SUBSTEP_C ADSE_R(1.0)
/* Bound of the distance term over the exchange loop, tau k_d h <= C (header comment). */
#define ADSE_LOC_EXCHANGE_C ADSE_R(0.5)
/* Estimates closer than this have no defined bearing [m]. */
#define ADSE_LOC_COINCIDENT_M ADSE_R(1e-6)

typedef struct {
    adse_vec3_t p;   /* position estimate [m], shared estimation frame */
    adse_real_t psi; /* yaw estimate [rad] */
} adse_pose_t;

/* An edge term of the gradient: the neighbour's estimate and the measured bearing. */
typedef struct {
    adse_pose_t nbr;       /* neighbour's estimated pose, extrapolated to now by the caller (adse/agent.h, 'Latency') */
    adse_vec3_t beta_meas; /* out edge: beta_ij measured by i; in edge: beta_ki measured by k */
    adse_real_t age_s;     /* age of the neighbour's data (message latency) [s], >= 0 */
} adse_loc_bearing_t;

/* A virtual distance on a reciprocal edge. */
typedef struct {
    adse_vec3_t p_nbr; /* neighbour's estimated position */
    adse_real_t d;     /* virtual distance 1/chi_hat [m], > 0 */
    adse_real_t age_s; /* age of the neighbour's data (message latency) [s], >= 0 */
} adse_loc_dist_t;

typedef struct {
    adse_real_t k_L;   /* bearing gain (paper: 100) */
    adse_real_t k_d;   /* distance gain (paper: 1) [1/(m^2 s)] */
    adse_real_t d_min; /* estimated distances are floored here in 1/d [m] */
    int max_substeps;  /* upper bound on automatic sub-steps (>= 1) */
} adse_loc_params_t;

typedef struct {
    adse_vec3_t p_dot;   /* last total rate of p_hat_i [m/s] */
    adse_real_t psi_dot; /* last total rate of psi_hat_i [rad/s] */
    int substeps;        /* sub-steps used by the last call */
} adse_loc_rate_t;

/* ADSE_OK when k_L >= 0, k_d >= 0 (finite), d_min > 0 (finite), max_substeps >= 1; else ADSE_E_PARAM. */
adse_status_t adse_loc_params_check(const adse_loc_params_t *prm);

/*
 * Rate of agent i's estimate at 'self' (no integration).
 * out: n_out bearings i measures; in: n_in bearings others measure of i;
 * dist: n_dist virtual distances. u_i yaw-frame velocity, w_i yaw rate.
 * The bearing part is k_L times the gradient w.r.t. (p_i, psi_i) of
 * sum_edges beta_hat . beta_meas (agent i's rows of k_L B^W(q_hat)^T beta);
 * the distance part is -k_d times the gradient of sum (|p_hat_ij|^2 - d^2)^2/4.
 */
void adse_loc_rate(adse_vec3_t *p_dot, adse_real_t *psi_dot, const adse_loc_params_t *prm, adse_pose_t self,
                   adse_vec3_t u_i, adse_real_t w_i, const adse_loc_bearing_t *out, int n_out,
                   const adse_loc_bearing_t *in, int n_in, const adse_loc_dist_t *dist, int n_dist);

/*
 * Integrate agent i's estimate over dt_s (sub-stepping as needed); psi
 * wrapped to [-pi, pi). rate (may be NULL) receives the rate at the start and
 * the sub-step count whenever the step is attempted (ADSE_OK or ADSE_W_*); it
 * is untouched on ADSE_E_*. ADSE_W_CLAMPED when max_substeps limited the
 * sub-stepping (the step is still taken); ADSE_W_DEGENERATE when an edge
 * was skipped for coincident estimates, or when the step would have made the
 * estimate non-finite (then self is left unchanged). ADSE_E_DT for dt_s not
 * finite and > 0, ADSE_E_VEL_NONFINITE for non-finite u_i / w_i, ADSE_E_PARAM
 * for invalid params: nothing changed.
 */
adse_status_t adse_loc_step(adse_pose_t *self, adse_loc_rate_t *rate, const adse_loc_params_t *prm, adse_vec3_t u_i,
                            adse_real_t w_i, const adse_loc_bearing_t *out, int n_out, const adse_loc_bearing_t *in,
                            int n_in, const adse_loc_dist_t *dist, int n_dist, adse_real_t dt_s);

#endif /* ADSE_LOCALIZE_H */
