/*
 * recorder.h - the recording hook: one agent's input stream as its firmware
 * HAL would have seen it (body-frame state and bearings, attitude, the LCM
 * bytes delivered), in the replay stream format (codec/replay), for
 * host_sim run --record-agent I.
 */
#ifndef HS_RECORDER_H
#define HS_RECORDER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "adse/agent.h"
#include "adse_sensor.h"
#include "replay_write.h"
#include "runner.h"

typedef struct {
    int agent; /* the recorded agent, -1: none */
    const char *path;
    adse_replay_writer_t writer;
    adse_replay_in_t rec; /* its record of the current tick */
} hs_recorder_t;

/* Record agent `agent` (cfg: its configuration) to path; path NULL: record nothing. */
int hs_recorder_open(hs_recorder_t *r, const char *path, int agent, const adse_params_t *prm,
                     const adse_agent_config_t *cfg, char *err, size_t errlen);
/* A new tick at t_us. */
void hs_recorder_begin(hs_recorder_t *r, int64_t t_us);
/* The n wire messages delivered to agent i this tick. */
void hs_recorder_rx(hs_recorder_t *r, int i, const uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], const uint16_t *rx_len, int n);
/* What agent i's sensors gave its HAL this tick (f: the camera frame, NULL if none):
 * the record holds exactly what the shared adapter received. */
void hs_recorder_sensed(hs_recorder_t *r, int i, const adse_sensor_state_t *st, const adse_sensor_frame_t *f);
/* The tick's record written out. */
int hs_recorder_tick(hs_recorder_t *r, char *err, size_t errlen);
/* Flush and close; -1 with a message when any write failed. */
int hs_recorder_close(hs_recorder_t *r, char *err, size_t errlen);

#endif /* HS_RECORDER_H */
