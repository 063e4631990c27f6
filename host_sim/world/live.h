/*
 * live.h - the simulated world as a truth source (runner.h): the fleet of
 * quadrotors (dyn/fleet.h, CVODE), their sensors (sensors.h), the message
 * bus (bus.h) and the optional recording of one agent (recorder.h).
 */
#ifndef HS_LIVE_H
#define HS_LIVE_H

#include <stddef.h>
#include "runner.h"
#include "scenario.h"

/*
 * Start the world of sc at t = 0 for duration_s (> 0; else the scenario's),
 * recording agent record_agent to record_path (NULL: no recording). Fills
 * *src; NULL with a message on failure. src->close frees it.
 */
void *hs_live_open(const hs_scenario_t *sc, double duration_s, const char *record_path, int record_agent,
                   hs_truth_src_t *src, char *err, size_t errlen);

#endif /* HS_LIVE_H */
