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

#endif /* ADSE_CONSENSUS_H */
