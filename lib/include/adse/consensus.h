/*
 * adse/consensus.h - dynamic average consensus, PI form (Freeman, Yang,
 * Lynch, CDC 2006 [31]):
 *   x_i' = gamma (r_i - x_i) - k_p sum_j (x_i - x_j) + k_i sum_j (z_i - z_j)
 *   z_i' = -k_i sum_j (x_i - x_j)
 * over the undirected communication graph. Every x_i tracks the network
 * average of the inputs r_i, whatever the initial x and z (robust to
 * initialisation): sum_i z_i is invariant, so the average of x tracks the
 * average of r at rate gamma. One scalar channel per call.
 *
 * Explicit Euler. On a Laplacian eigenvalue mu the (x, z) mode has the
 * characteristic polynomial s^2 + (gamma + k_p mu) s + k_i^2 mu^2; Euler
 * (Jury test) is stable for every mu in [0, mu_max] if (and for (a) only if)
 *   (a) dt k_i^2 mu_max^2 < gamma + k_p mu_max      (integral coupling)
 *   (b) dt (gamma + k_p mu_max) < 2                 (sufficient for the rest)
 * with mu_max = 2 * max_degree (Gershgorin; attained by bipartite regular
 * graphs, e.g. a ring of 6). Note (a): the integral gain enters squared and
 * is limited by gamma, so k_i cannot be raised freely at a given dt.
 * adse_consensus_params_check evaluates (a) and (b).
 *
 * Tracking a time-varying average (continuous time, low frequency): the
 * average of x lags the average of r with error ~ |d(avg r)/dt| / gamma, and
 * the disagreement of x_i is ~ gamma |r_perp'| / (k_i^2 mu_2^2), mu_2 the
 * algebraic connectivity. Cost: 2 n_nbrs + 10 flops per step. Reentrant; no
 * allocation.
 */
#ifndef ADSE_CONSENSUS_H
#define ADSE_CONSENSUS_H

#include "adse/config.h"
#include "adse/status.h"

typedef struct {
    adse_real_t gamma; /* input tracking gain [1/s] */
    adse_real_t k_p;   /* proportional coupling [1/s] */
    adse_real_t k_i;   /* integral coupling [1/s] */
} adse_consensus_params_t;

typedef struct {
    adse_real_t x, z;
} adse_consensus_t;

/*
 * ADSE_OK when the gains are valid (gamma > 0, k_p >= 0, k_i >= 0, finite)
 * and Euler at dt_s is stable for any undirected graph of degree <= max_degree
 * (conditions (a), (b) above); ADSE_E_DT when dt_s is not finite and > 0;
 * ADSE_E_PARAM for invalid gains, max_degree < 0, or an unstable combination.
 */
adse_status_t adse_consensus_params_check(const adse_consensus_params_t *prm, adse_real_t dt_s, int max_degree);

/* x = x0 (e.g. the first input), z = 0. */
void adse_consensus_init(adse_consensus_t *c, adse_real_t x0);

/*
 * One step with own input r and the neighbours' last (x_j, z_j) (n_nbrs
 * entries; may be 0). All inputs finite (the caller validates).
 */
void adse_consensus_step(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t r,
                         const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s);

/*
 * Held states: the same step when the neighbours hold our state as of our
 * last broadcast, `sent`, rather than the current one (a broadcast slower
 * than the step, adse/agent.h 'Broadcast'). The integral terms then use
 * sent:  x' = gamma (r - x) - k_p sum_j (x - x_j) + k_i sum_j (z_sent - z_j),
 *        z' = -k_i sum_j (x_sent - x_j),
 * so each edge's two terms are equal and opposite whenever both ends hold
 * each other's last broadcast: sum_i z_i stays invariant whatever the
 * period. With the current state in both (sent == c) the step is
 * adse_consensus_step. Why (measured, paper-1, float): with the neighbours'
 * states held 10 ticks, sum_i z_i of the lambda^p channel drifted to -2.7e9
 * during the start-up transient (lambda^p ~ 1e10 at lambda_floor) and stayed
 * there; float z_i ~ 4e8 then resolve no difference below 32, and the
 * agents' lambda-bar disagreed 0.35 to 2.0 for good (consensus error 0.88,
 * e_L 0.012). On held states the same run ends with sum z = -3.4e3,
 * consensus error 0.0036 and e_L 1.2e-4 (500 Hz today: 0.0012, 2.6e-4).
 * The proportional term keeps the current x: held there too it lost the
 * damping (a toy model diverged at a 25-tick hold). A lost message still
 * breaks the pairing until the next one arrives.
 */
void adse_consensus_step_held(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t r,
                              const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s, const adse_consensus_t *sent);

/*
 * Stability of held states. A broadcast every K ticks is a sampled-data
 * system: between broadcasts the neighbours' (x_j, z_j) and our own `sent`
 * are constant, so the Euler check above (K = 1) no longer decides. On a
 * mode of a d-regular graph (Laplacian eigenvalue mu, adjacency d - mu), from
 * one broadcast to the next, with c = 1 - dt (gamma + k_p d):
 *   x+ = (c^K + (1 - c^K) k_p (d - mu) / (gamma + k_p d)) x
 *        + (1 - c^K) k_i mu / (gamma + k_p d) z
 *   z+ = z - K dt k_i mu x
 * and adse_consensus_hold_check applies Jury's test (|det| < 1,
 * |trace| < 1 + det) to that 2x2 map for d = 1..max_degree and mu on a grid
 * of ADSE_CONSENSUS_HOLD_GRID points in (0, 2d]. At K = 1 it is the Euler map.
 * What it covers, measured against the full 4N-state map of the graph over
 * one period (tools/consensus_hold.py validate): 300 random connected graphs
 * of 3-8 agents, degree <= 6, gamma 20-100, k_p 2-20, k_i 2-15, holds 1-25
 * ticks: none passed the check and was unstable; 24 stable ones were refused.
 * On a regular graph it is exact (the ring of 6: refused from 19 ticks with
 * (20, 10, 10), where the ring's radius crosses 1; test_consensus). paper-1's graph with
 * the outer gains (20, 10, 10) at 2 ms: spectral radius 0.95 at 10 ticks, 1.18
 * at 15 (the check refuses from 10 ticks at degree 4, from 5 at degree 6: it
 * is conservative for graphs that are not regular); the run at a 30 ms
 * broadcast (15 ticks) took the energy consensus to 1e22. What it does not
 * cover: holds that vary (a lost message doubles one, agents' clocks dephase
 * their broadcasts), which the caller checks at the period and one tick more.
 * The integral gain is what a slow broadcast limits: at 20 ms and degree 6,
 * k_i = 10 fails with gamma 100 and k_p 10, k_i = 5 passes up to 40 ms.
 */
#define ADSE_CONSENSUS_HOLD_GRID 128
#define ADSE_CONSENSUS_HOLD_MAX 100000 /* ticks: beyond it no broadcast is meant */

/*
 * ADSE_OK when adse_consensus_params_check passes and the held-state map over
 * hold_ticks ticks of dt_s is stable for every mode above; ADSE_E_PARAM when
 * it is not, or hold_ticks is outside [1, ADSE_CONSENSUS_HOLD_MAX]; ADSE_E_DT
 * as adse_consensus_params_check. Cost: 128 max_degree modes, each a
 * geometric sum by doubling (about 4 log2(hold_ticks) multiplications).
 */
adse_status_t adse_consensus_hold_check(const adse_consensus_params_t *prm, adse_real_t dt_s, int hold_ticks,
                                        int max_degree);

/*
 * Log channel: the same PI estimator for a positive average whose inputs
 * span many decades (lambda^p of (11): ~1e20 at start-up with lambda at a
 * floor of 1e-4, ~10 once the team moves). The state is y = ln x, z its
 * integral state, and the input term is gamma (r_i e^{-y_i} - 1):
 *   y_i' = gamma (r_i e^{-y_i} - 1) - k_p sum_j (y_i - y_j) + k_i sum_j (z_i - z_j)
 *   z_i' = -k_i sum_j (y_i - y_j)
 * The Laplacian terms sum to zero over the agents as in the linear form, so
 * at a common y the equilibrium is sum_i (r_i e^{-y} - 1) = 0, e^y = avg r:
 * exactly the average, any initial (y, z). The term is linear in r (what
 * makes the equilibrium the arithmetic mean) and bounded by clipping the
 * ratio r_i e^{-y_i} to ratio_max. At the equilibrium the ratio is
 * r_i / avg r <= N (N agents: N when one agent holds the whole sum), so pass
 * ratio_max = 2 N: strictly above N, so that a clipped state is never an
 * equilibrium (at ratio_max = N every common e^y below avg r was one when a
 * single agent held the sum: test_consensus caught it converging to 8% of
 * the average); the sum of the input terms is then decreasing in y, zero
 * only at e^y = avg r.
 * Why (a departure from [31] on this channel, measured on paper-1, float):
 * on x = lambda^p the start-up residue (1e10 at lambda_floor 1e-2) was
 * stored in z and decayed with the slowest mode k_i^2 mu^2 / (gamma + k_p mu)
 * (0.9 1/s at mu = 1), and float could not resolve it: at 1 s the agents'
 * lambda-bar spread 0.03 to 1.5 around a true 0.62; a 30 / 40 / 60 ms
 * broadcast left consensus errors 2.9 / 6.6 / 10 (scale error 1.5 / 1.8 /
 * 3.0%), 30% loss at 10 ms latency 0.59, lambda_floor 1e-4 15.8. In ln the
 * residue is a few units: 0.0070 / 0.0087 / 0.0094 (scale error 0.19 /
 * 0.23 / 0.26%), 0.0009 with 30% loss (scale error 0.72% -> 0.13%), 0.0009
 * at lambda_floor 1e-4 (t_conv_s 10.7 -> 1.674 s).
 * Stability: at the equilibrium the input term's gain on y_i is gamma r_i /
 * avg r, in [0, gamma N], not gamma; the step is cut into sub-steps of
 * slope at most 1 ('Team size' below) and the caller checks the Euler and
 * held-state conditions at the sub-stepped slopes of q = N and q = 1 / N
 * (adse/params.c). Above the
 * equilibrium range the term is bounded (the clip), and per agent the map
 * q -> q e^{-gamma dt (q - 1)} of its ratio q settles for gamma dt q* < 2.
 * Cost: one exp and one division per step.
 */
#define ADSE_CONSENSUS_LOG_MAX ADSE_R(80.0) /* |y| bound of the value: e^80 ~ 5.5e34 < FLT_MAX */
/*
 * Team size: the input term's slope in y_i over one Euler step is gamma dt q,
 * q = r_i e^{-y_i} (up to N at the equilibrium, ratio_max = 2 N above it):
 * 2.4 for N = 6 at the 2 ms tick and gamma 100 at the clip, and plain Euler
 * bounded the team to N = 8 (the caller's checks at gamma N). The step is
 * therefore cut into n sub-steps of dt / n with the neighbours held, n the
 * least with gamma dt q / n <= ADSE_CONSENSUS_LOG_SLOPE (1: the input term
 * alone never overshoots); each sub-step takes q anew. The sub-steps are Euler
 * steps of the same equations, so the fixed point is the same (at the
 * equilibrium every rate is zero): the arithmetic mean, which any nonlinear
 * treatment of the term loses (the exact solution of the input term over dt,
 * ln(1 + (q - 1)(1 - e^{-gamma dt})), put one holder of the whole sum of 6
 * agents at 572 instead of 1000: measured, not kept). Cost: n - 1 more exps
 * and divisions; n = 1 while gamma dt q <= 1, i.e. q <= 5 at the defaults.
 */
#define ADSE_CONSENSUS_LOG_SLOPE ADSE_R(1.0)
#define ADSE_CONSENSUS_LOG_SUBSTEPS_MAX 4096 /* gamma dt ratio_max <= 4096: the caller's check (params.c) */
/* The sub-steps of one step: the least n with gamma_dt ratio / n <= ADSE_CONSENSUS_LOG_SLOPE (1 for any
 * smaller product, without a floor), at most ADSE_CONSENSUS_LOG_SUBSTEPS_MAX. */
int adse_consensus_log_substeps(adse_real_t gamma_dt, adse_real_t ratio);

/* e^y, y clamped to +-ADSE_CONSENSUS_LOG_MAX: the estimate of avg r (> 0, finite). */
adse_real_t adse_consensus_log_value(const adse_consensus_t *c);

/* y = ln r (0 for r <= 0), z = 0; *value = adse_consensus_log_value(c). */
void adse_consensus_init_log(adse_consensus_t *c, adse_real_t r, adse_real_t *value);

/* One step of the log channel on held states (as adse_consensus_step_held;
 * r >= 0 finite, ratio_max > 1: 2 N). *value is the caller's copy of
 * adse_consensus_log_value(c): read as the e^y of the input term, then
 * written with the new one (one exp per step, shared with its readers). */
void adse_consensus_step_log_held(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t r,
                                  const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s,
                                  const adse_consensus_t *sent, adse_real_t ratio_max, adse_real_t *value);

#endif /* ADSE_CONSENSUS_H */
