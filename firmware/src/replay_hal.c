/*
 * replay_hal.c - the recorded-input HAL (see replay_hal.h).
 */
#include "replay_hal.h"

#include <string.h>
#include "loop.h"

static struct {
    const adse_replay_in_t *rec;
    uint8_t next_rx;
    bool frame_taken;
    uint32_t n_sent;
    uint64_t n_sent_bytes; /* what the loop handed to the radio, envelopes included */
    uint32_t max_sent;     /* the longest frame of them */
    int64_t last_t_us;
} H;

void adse_replay_hal_feed(const adse_replay_in_t *rec)
{
    H.rec = rec;
    H.next_rx = 0;
    H.frame_taken = false;
    H.last_t_us = rec->t_us;
    adse_replay_auth_feed(rec);
}

int64_t adse_hal_time_us(void) { return H.last_t_us; }

/*
 * A signed replay (adse_replay_hal_auth): a fixed test key, 00 01 .. 0f
 * (SipHash's reference key; a replay is a test, never a flight), boot session 1.
 */
bool adse_hal_team_key(uint8_t key[ADSE_AUTH_KEY_SIZE])
{
    uint8_t k;
    if (!adse_replay_auth_on()) return false;
    for (k = 0; k < ADSE_AUTH_KEY_SIZE; ++k) key[k] = k;
    return true;
}

bool adse_hal_boot_session(uint32_t *session)
{
    *session = 1u;
    return true;
}

bool adse_hal_state_read(adse_hal_state_t *out)
{
    if (H.rec == NULL || !H.rec->state_valid) return false;
    *out = H.rec->state;
    return true;
}

bool adse_hal_camera_poll(adse_hal_frame_t *out, uint32_t *n_dropped)
{
    (void)n_dropped; /* a recording holds at most one frame per tick: nothing is dropped here */
    if (H.rec == NULL || !H.rec->has_frame || H.frame_taken) return false;
    H.frame_taken = true;
    *out = H.rec->frame;
    return true;
}

int adse_hal_radio_recv(uint8_t *buf, size_t cap)
{
    size_t len;
    if (adse_replay_auth_on()) return adse_replay_auth_recv(buf, cap);
    if (H.rec == NULL || H.next_rx >= H.rec->n_rx) return 0;
    len = H.rec->rx_len[H.next_rx];
    if (len > cap) {
        H.next_rx++;
        return -1;
    }
    memcpy(buf, H.rec->rx[H.next_rx], len);
    H.next_rx++;
    return (int)len;
}

int adse_hal_radio_send(const uint8_t *buf, size_t len)
{
    adse_replay_auth_sent(buf, len);
    H.n_sent++;
    H.n_sent_bytes += len;
    if (len > H.max_sent) H.max_sent = (uint32_t)len;
    return 0;
}

void adse_hal_setpoint(const float u_y[3], float yaw_rate_rad_s)
{
    (void)u_y; /* the loop's report carries the setpoint */
    (void)yaw_rate_rad_s;
}

uint32_t adse_replay_hal_n_sent(void) { return H.n_sent; }
uint64_t adse_replay_hal_tx_bytes(void) { return H.n_sent_bytes; }
uint32_t adse_replay_hal_tx_max(void) { return H.max_sent; }

void adse_replay_out_fill(adse_replay_out_t *o, uint32_t index)
{
    const adse_loop_report_t *r = adse_loop_report();
    const adse_loop_counters_t *c = adse_loop_counters();
    const adse_agent_t *a = adse_loop_agent();
    int k;
    memset(o, 0, sizeof *o);
    o->index = index;
    o->t_us = r->t_us;
    o->status = (int32_t)r->status;
    for (k = 0; k < 3; ++k) o->u_cmd_y[k] = r->u_cmd_y[k];
    o->w_cmd = r->w_cmd;
    if (r->status >= 0) {
        const adse_agent_telemetry_t *t = &r->out->tel;
        o->pose[0] = (float)t->pose.p.x;
        o->pose[1] = (float)t->pose.p.y;
        o->pose[2] = (float)t->pose.p.z;
        o->pose[3] = (float)t->pose.psi;
        o->lambda_bar = (float)t->lambda_bar;
        o->n_nbrs = t->n_nbrs > ADSE_MAX_NEIGHBORS ? (uint8_t)ADSE_MAX_NEIGHBORS : t->n_nbrs;
        for (k = 0; k < o->n_nbrs; ++k) {
            o->nbr_id[k] = t->nbr[k].id;
            if (t->nbr[k].owned) o->owned_mask |= 1u << k;
            if (t->nbr[k].sfm_active) o->sfm_mask |= 1u << k;
            o->chi_hat[k] = (t->nbr[k].owned && t->nbr[k].sfm_active) ? (float)t->nbr[k].chi_hat : 0.0f;
        }
    } else {
        /* Rejected/skipped tick: the agent is unchanged; report its state. */
        o->pose[0] = (float)a->pose.p.x;
        o->pose[1] = (float)a->pose.p.y;
        o->pose[2] = (float)a->pose.p.z;
        o->pose[3] = (float)a->pose.psi;
        o->n_nbrs = a->cfg.n_nbrs > ADSE_MAX_NEIGHBORS ? (uint8_t)ADSE_MAX_NEIGHBORS : a->cfg.n_nbrs;
        for (k = 0; k < o->n_nbrs; ++k) {
            const adse_nbr_state_t *n = &a->nbr[k];
            o->nbr_id[k] = a->cfg.nbr[k].id;
            if (n->owner) o->owned_mask |= 1u << k;
            if (n->sfm_active) o->sfm_mask |= 1u << k;
            o->chi_hat[k] = (n->owner && n->sfm_active) ? (float)n->sfm.chi_hat : 0.0f;
        }
    }
    o->cnt[0] = (uint32_t)c->n_rx;
    o->cnt[1] = (uint32_t)c->n_rx_size;
    o->cnt[2] = (uint32_t)c->n_rx_decode;
    o->cnt[3] = (uint32_t)c->n_rx_invalid;
    o->cnt[4] = (uint32_t)c->n_rx_superseded;
    o->cnt[5] = (uint32_t)c->n_steps_rejected;
    o->cnt[6] = (uint32_t)c->n_frame_bad;
    o->cnt[7] = (uint32_t)c->n_tx_fail;
}
