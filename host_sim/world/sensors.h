/*
 * sensors.h - what an agent's own sensors give it at a tick, from the true
 * state: yaw-frame velocity and yaw rate (every tick), and the camera's
 * bearings to the neighbours it sees (every frame), body frame de-rotated to
 * the yaw frame with the measured attitude, (2). Noise from the agent's own
 * seeded stream (scenario "sensors").
 */
#ifndef HS_SENSORS_H
#define HS_SENSORS_H

#include <stdint.h>
#include "adse/agent.h"
#include "rng.h"
#include "runner.h"
#include "scenario.h"

/* Own-motion sensing of agent i from its quad state x (quad.h layout): in->u_b, in->w. */
void hs_sense_motion(const hs_scenario_t *sc, const double *x, rng_t *rng, adse_agent_input_t *in);

/* Agent i's camera frame at t_us: in->has_frame, frame_t_us, bearing[], n_bearings. */
void hs_sense_camera(const hs_scenario_t *sc, const hs_truth_t *tr, int i, int64_t t_us, rng_t *rng,
                     adse_agent_input_t *in);

#endif /* HS_SENSORS_H */
