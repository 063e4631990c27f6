/*
 * fuzz_scenario.c - libFuzzer target: the scenario loader
 * (host_sim/cli/scenario.c, hs_scenario_load_string) on any text.
 * Contract: it loads or refuses with a message, no sanitizer report; a loaded
 * scenario has a team the agents can be configured for (every agent's
 * configuration initialises an agent with the scenario's parameters).
 */
#include <string.h>

#include "adse/agent.h"
#include "agents.h"
#include "fuzz.h"
#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static hs_scenario_t sc;
    static adse_agent_t ag;
    char err[1024], *json = malloc(size + 1);
    adse_agent_config_t cfg;
    int i;
    if (json == NULL) return 0;
    memcpy(json, data, size);
    json[size] = '\0';
    err[0] = '\0';
    if (hs_scenario_load_string(&sc, json, "fuzz", err, sizeof err) != 0) {
        FUZZ_CHECK(err[0] != '\0', "a refusal has a message");
    } else {
        FUZZ_CHECK(sc.n_agents >= 1 && sc.n_agents <= ADSE_MAX_AGENTS, "a loaded team size is in range");
        for (i = 0; i < sc.n_agents; ++i) {
            hs_agent_config(&sc, i, &cfg);
            FUZZ_CHECK(adse_agent_init(&ag, &sc.params, &cfg) == ADSE_OK,
                       "every agent of a loaded scenario initialises");
        }
    }
    free(json);
    return 0;
}
