/*
 * replay_write.h - HOST-side writer of a replay input stream (adse_replay.h),
 * called by host_sim once per tick for the recorded agent.
 *
 *   adse_replay_writer_t w;
 *   adse_replay_writer_open(&w, "agent0.adri", &prm, &cfg);
 *   per tick: fill an adse_replay_in_t (adse_replay_in_clear, then state,
 *             optional frame, adse_replay_in_add_rx per delivered LCM frame),
 *             adse_replay_writer_tick(&w, &rec);
 *   adse_replay_writer_close(&w);
 *
 * The record holds what the agent's HAL would have seen (adse_sensor.h): own
 * velocity in the body frame, attitude (R_w_b = Rz(yaw) Ry(pitch) Rx(roll))
 * and body rates, the camera's bearings in the body frame as it measured
 * them, received frames as raw LCM bytes.
 * Uses stdio; not for the target. Errors are sticky: after a failed call the
 * writer refuses everything and close reports the failure.
 */
#ifndef ADSE_REPLAY_WRITE_H
#define ADSE_REPLAY_WRITE_H

#include <stdio.h>
#include "adse_replay.h"

typedef struct {
    FILE *f;
    uint32_t n_records;
    int err; /* 0, or -1 after any failure */
    uint8_t buf[ADSE_REPLAY_IN_REC_SIZE];
} adse_replay_writer_t;

/* Create/truncate path and write the header. 0 or -1 (errno set by stdio). */
int adse_replay_writer_open(adse_replay_writer_t *w, const char *path, const adse_params_t *prm,
                            const adse_agent_config_t *cfg);
/* Append one tick; rec->index is ignored and replaced by the running count. 0 or -1. */
int adse_replay_writer_tick(adse_replay_writer_t *w, const adse_replay_in_t *rec);
/* Flush and close. 0 when every call succeeded, else -1. */
int adse_replay_writer_close(adse_replay_writer_t *w);

/* Zero a record and set its tick time. */
void adse_replay_in_clear(adse_replay_in_t *rec, int64_t t_us);
/* Append one received frame (len <= ADSE_REPLAY_RX_CAP). 0, or -1 when the record is full / too long. */
int adse_replay_in_add_rx(adse_replay_in_t *rec, const uint8_t *bytes, size_t len);

#endif /* ADSE_REPLAY_WRITE_H */
