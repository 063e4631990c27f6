/*
 * sensors.h - what an agent's own sensors give it at a tick, from the true
 * state, as a flight controller has it: body-frame velocity (+ noise),
 * attitude and body rates (every tick), and the camera's body-frame bearings
 * to the neighbours it sees (every frame). The shared adapter of codec/sensor
 * (the firmware loop's) turns them into the step's input: de-rotation to the
 * yaw frame with the measured attitude, (2). Noise from the agent's own
 * seeded stream (scenario "sensors").
 */
#ifndef HS_SENSORS_H
#define HS_SENSORS_H

#include <stdint.h>
#include "adse/agent.h"
#include "adse_sensor.h"
#include "rng.h"
#include "runner.h"
#include "scenario.h"

/* Own-motion sensing of agent i (truth tr, its quad state x, quad.h layout) at t_us into
 * *st (what the HAL reads) and in->u_b, in->w; -1 when the attitude is beyond the
 * adapter's range (|pitch| >= ADSE_SENSOR_PITCH_MAX_RAD). */
int hs_sense_motion(const hs_scenario_t *sc, const hs_truth_t *tr, int i, const double *x, int64_t t_us, rng_t *rng,
                    adse_sensor_state_t *st, adse_agent_input_t *in);

/* Agent i's camera frame at t_us into *f (body frame) and in's frame fields; returns the
 * number of its detections of sensed neighbours replaced by outliers (outliers among the
 * other robots' detections are not counted: the agent drops those by id). */
int hs_sense_camera(const hs_scenario_t *sc, const hs_truth_t *tr, int i, int64_t t_us, rng_t *rng,
                    adse_sensor_frame_t *f, adse_agent_input_t *in);

/* Is this frame lost (scenario "sensors.frame_dropout"; a draw only when it is on)? */
bool hs_sense_frame_lost(const hs_scenario_t *sc, rng_t *rng);

#endif /* HS_SENSORS_H */
