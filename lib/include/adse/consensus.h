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

#endif /* ADSE_CONSENSUS_H */
