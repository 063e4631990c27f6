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
 * Explicit Euler; stable for dt (gamma + 2 k_p deg + k_i) < 1, deg the
 * number of neighbours (checked by adse_consensus_params_check for a given
 * dt and maximum degree). Reentrant; no allocation.
 */
#ifndef ADSE_CONSENSUS_H
#define ADSE_CONSENSUS_H

#include "adse/config.h"
#include "adse/status.h"

typedef struct {
    adse_real_t gamma;  /* input tracking gain [1/s] */
    adse_real_t k_p;    /* proportional coupling [1/s] */
    adse_real_t k_i;    /* integral coupling [1/s] */
} adse_consensus_params_t;

typedef struct { adse_real_t x, z; } adse_consensus_t;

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
