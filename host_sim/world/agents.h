/*
 * agents.h - the configuration of agent i of a scenario, built the same way
 * by the world (host_sim), by an agent process (adse_agent) and by the
 * offline replay (adse_replay), and a digest to check that they agree.
 */
#ifndef HS_AGENTS_H
#define HS_AGENTS_H

#include <stddef.h>
#include <stdint.h>
#include "scenario.h"

/*
 * Agent i's configuration (neighbours and their flags from the sensing edges,
 * initial estimate, own random seed). Pure: same scenario and i, same bytes.
 * Precondition: 0 <= i < sc->n_agents.
 */
void hs_agent_config(const hs_scenario_t *sc, int i, adse_agent_config_t *cfg);

/*
 * Desired bearing of sensing edge e (i measures j) of a formation scenario:
 * beta^d_ij = Rz(psi^d_i)^T (p^d_j - p^d_i) / |p^d_j - p^d_i|, in i's yaw frame.
 */
void hs_beta_des(const hs_scenario_t *sc, int e, double beta[3]);

/* FNV-1a 64: h (0xCBF29CE484222325 to start) continued over n bytes at p. */
uint64_t hs_fnv1a(uint64_t h, const void *p, size_t n);
#define HS_FNV1A_START 0xCBF29CE484222325ull

/* FNV-1a 64 over the bytes of the parameters and of cfg (both zero-padded by construction). */
uint64_t hs_agent_digest(const adse_params_t *prm, const adse_agent_config_t *cfg);

#endif /* HS_AGENTS_H */
