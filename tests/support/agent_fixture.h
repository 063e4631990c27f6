/*
 * agent_fixture.h - the one-agent fixture of the intake tests (test_agent_rx.c,
 * test_agent_frames.c): agent 0 of a team of n_agents, with neighbours 1, 2
 * and 3, each sensing and sensed (reciprocal), at the paper's defaults.
 */
#ifndef ADSE_AGENT_FIXTURE_H
#define ADSE_AGENT_FIXTURE_H

#include <string.h>
#include "adse/agent.h"
#include "adse_test.h"

static inline void adse_fixture_agent0(adse_agent_t *a, adse_params_t *prm, int n_agents)
{
    adse_agent_config_t cfg;
    int k;
    adse_params_default(prm);
    prm->n_agents = (uint8_t)n_agents;
    memset(&cfg, 0, sizeof cfg);
    cfg.id = 0u;
    cfg.n_nbrs = 3u;
    for (k = 0; k < 3; ++k) {
        cfg.nbr[k].id = (uint8_t)(k + 1);
        cfg.nbr[k].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    }
    cfg.pose0.p = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
    assert_int_equal(adse_agent_init(a, prm, &cfg), ADSE_OK);
}

#endif /* ADSE_AGENT_FIXTURE_H */
