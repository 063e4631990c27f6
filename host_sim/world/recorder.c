/*
 * recorder.c - the firmware replay recording of one agent (see recorder.h).
 */
#include "recorder.h"

#include <math.h>
#include <stdio.h>

#include "dvec.h"
#include "quad.h"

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

void hs_recorder_rx(hs_recorder_t *r, int i, const uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], int n)
{
    int k;
    if (i != r->agent) return;
    for (k = 0; k < n; ++k) (void)adse_replay_in_add_rx(&r->rec, rx[k], ADSE_MSG_WIRE_SIZE);
}

/* The recorded agent's tick as its HAL would have seen it (body frame, attitude, LCM bytes). */
static void record_tick(hs_recorder_t *w, const double *x, const hs_tick_t *io)
{
    const int i = w->agent;
    const double *R = io->truth.R_w_b[i];
    adse_replay_in_t *r = &w->rec;
    double v_b[3];
    const float roll = (float)atan2(R[7], R[8]), pitch = (float)-asin(fmax(-1.0, fmin(1.0, R[6])));
    int k;
    mat_tmul(R, io->truth.v_w[i], v_b);
    r->state_valid = true;
    r->state.t_us = io->t_us;
    for (k = 0; k < 3; ++k) {
        r->state.v_b[k] = (float)v_b[k];
        r->state.rate_b[k] = (float)x[HS_QUAD_OMEGA_B + k];
    }
    r->state.roll_rad = roll;
    r->state.pitch_rad = pitch;
    r->state.yaw_rad = (float)io->truth.psi[i];
    r->has_frame = io->in[i].has_frame;
    if (r->has_frame) {
        r->frame.t_us = io->in[i].frame_t_us;
        r->frame.roll_rad = roll;
        r->frame.pitch_rad = pitch;
        r->frame.n = io->in[i].n_bearings;
        for (k = 0; k < (int)io->in[i].n_bearings; ++k) {
            const float y[3] = { (float)io->in[i].bearing[k].beta.x, (float)io->in[i].bearing[k].beta.y,
                                 (float)io->in[i].bearing[k].beta.z };
            r->frame.b[k].id = io->in[i].bearing[k].id;
            adse_replay_yaw_to_body(r->frame.b[k].beta_b, y, roll, pitch);
        }
    }
}

int hs_recorder_tick(hs_recorder_t *r, const double *x, const hs_tick_t *io, char *err, size_t errlen)
{
    if (r->agent < 0) return 0;
    record_tick(r, x, io);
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
