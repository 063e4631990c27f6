/*
 * agents.c - per-agent configuration of a scenario (see agents.h).
 */
#include "agents.h"

#include <math.h>
#include <string.h>
#include "dvec.h"
#include "rng.h"

void hs_beta_des(const hs_scenario_t *sc, int e, double beta[3])
{
    const double *pi = sc->agent[sc->edge[e].i].p_des, *pj = sc->agent[sc->edge[e].j].p_des;
    const double psi = sc->agent[sc->edge[e].i].psi_des_rad, c = cos(psi), s = sin(psi);
    const double d[3] = {pj[0] - pi[0], pj[1] - pi[1], pj[2] - pi[2]};
    double n;
    int k;
    beta[0] = c * d[0] + s * d[1];
    beta[1] = -s * d[0] + c * d[1];
    beta[2] = d[2];
    n = sqrt(beta[0] * beta[0] + beta[1] * beta[1] + beta[2] * beta[2]);
    for (k = 0; k < 3; ++k) beta[k] /= n;
}

void hs_agent_config(const hs_scenario_t *sc, int i, adse_agent_config_t *cfg)
{
    uint8_t flags[ADSE_MAX_AGENTS];
    int e, j;
    rng_t r;
    memset(flags, 0, sizeof flags);
    for (e = 0; e < sc->n_edges; ++e) {
        if (sc->edge[e].i == i) flags[sc->edge[e].j] |= ADSE_NBR_SENSES;
        if (sc->edge[e].j == i) flags[sc->edge[e].i] |= ADSE_NBR_SENSED;
    }
    memset(cfg, 0, sizeof *cfg);
    cfg->id = (adse_id_t)i;
    for (j = 0; j < sc->n_agents; ++j) {
        if (flags[j] == 0u || cfg->n_nbrs >= ADSE_MAX_NEIGHBORS) continue; /* too many: adse_agent_init says so */
        cfg->nbr[cfg->n_nbrs].id = (adse_id_t)j;
        cfg->nbr[cfg->n_nbrs].flags = flags[j];
        for (e = 0; e < sc->n_edges && sc->has_formation; ++e) {
            double b[3];
            if (!((sc->edge[e].i == i && sc->edge[e].j == j) || (sc->edge[e].i == j && sc->edge[e].j == i))) continue;
            hs_beta_des(sc, e, b);
            if (sc->edge[e].i == i)
                cfg->nbr[cfg->n_nbrs].beta_des = to_v3(b);
            else
                cfg->nbr[cfg->n_nbrs].beta_des_in = to_v3(b);
        }
        cfg->n_nbrs++;
    }
    {
        /* the seeded randomisation of the initial estimate (scenario "randomize"): stream 3 */
        rng_t g = rng_stream(sc->seed, 3, (uint64_t)i, 0);
        double p0[3], psi0 = sc->agent[i].psi_hat0_rad;
        int k;
        for (k = 0; k < 3; ++k) p0[k] = sc->agent[i].p_hat0[k];
        if (sc->p_hat0_sigma_m > 0.0)
            for (k = 0; k < 3; ++k) p0[k] += sc->p_hat0_sigma_m * rng_normal(&g);
        if (sc->psi_hat0_sigma_rad > 0.0) psi0 += sc->psi_hat0_sigma_rad * rng_normal(&g);
        cfg->pose0.p = to_v3(p0);
        cfg->pose0.psi = (adse_real_t)psi0;
    }
    r.s = sc->seed ^ ((uint64_t)0x5EED << 32) ^ (uint64_t)i;
    cfg->seed = rng_u64(&r);
}

uint64_t hs_fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    size_t k;
    for (k = 0; k < n; ++k) {
        h ^= b[k];
        h *= 0x100000001B3ull;
    }
    return h;
}

uint64_t hs_agent_digest(const adse_params_t *prm, const adse_agent_config_t *cfg)
{
    return hs_fnv1a(hs_fnv1a(HS_FNV1A_START, prm, sizeof *prm), cfg, sizeof *cfg);
}
