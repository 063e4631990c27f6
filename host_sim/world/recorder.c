/*
 * recorder.c - the firmware replay recording of one agent (see recorder.h).
 */
#include "recorder.h"

#include <stdio.h>

int hs_recorder_open(hs_recorder_t *r, const char *path, int agent, const adse_params_t *prm,
                     const adse_agent_config_t *cfg, char *err, size_t errlen)
{
    r->agent = -1;
    r->path = path;
    if (path == NULL) return 0;
    if (adse_replay_writer_open(&r->writer, path, prm, cfg) != 0) {
        snprintf(err, errlen, "cannot write the replay recording %s", path);
        return -1;
    }
    r->agent = agent;
    return 0;
}

void hs_recorder_begin(hs_recorder_t *r, int64_t t_us)
{
    if (r->agent >= 0) adse_replay_in_clear(&r->rec, t_us);
}

void hs_recorder_rx(hs_recorder_t *r, int i, const uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], const uint16_t *rx_len, int n)
{
    int k;
    if (i != r->agent) return;
    for (k = 0; k < n; ++k) (void)adse_replay_in_add_rx(&r->rec, rx[k], rx_len[k]);
}

void hs_recorder_sensed(hs_recorder_t *r, int i, const adse_sensor_state_t *st, const adse_sensor_frame_t *f)
{
    if (i != r->agent) return;
    r->rec.state_valid = true;
    r->rec.state = *st;
    r->rec.has_frame = f != NULL;
    if (f != NULL) r->rec.frame = *f;
}

int hs_recorder_tick(hs_recorder_t *r, char *err, size_t errlen)
{
    if (r->agent < 0) return 0;
    if (adse_replay_writer_tick(&r->writer, &r->rec) != 0) {
        snprintf(err, errlen, "writing the replay recording failed");
        return -1;
    }
    return 0;
}

int hs_recorder_close(hs_recorder_t *r, char *err, size_t errlen)
{
    if (r->agent < 0) return 0;
    r->agent = -1;
    if (adse_replay_writer_close(&r->writer) != 0) {
        snprintf(err, errlen, "writing the replay recording %s failed", r->path);
        return -1;
    }
    return 0;
}
