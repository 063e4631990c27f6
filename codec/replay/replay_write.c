/*
 * replay_write.c - host-side replay stream writer (replay_write.h).
 */
#include "replay_write.h"

#include <string.h>

int adse_replay_writer_open(adse_replay_writer_t *w, const char *path, const adse_params_t *prm,
                            const adse_agent_config_t *cfg)
{
    uint8_t hdr[ADSE_REPLAY_IN_HDR_SIZE];
    memset(w, 0, sizeof *w);
    w->f = fopen(path, "wb");
    if (w->f == NULL) {
        w->err = -1;
        return -1;
    }
    adse_replay_put_in_header(hdr, prm, cfg);
    if (fwrite(hdr, 1, sizeof hdr, w->f) != sizeof hdr) w->err = -1;
    return w->err;
}

static bool rx_lengths_ok(const adse_replay_in_t *r)
{
    int k;
    for (k = 0; k < (int)r->n_rx; ++k) {
        if (r->rx_len[k] > ADSE_REPLAY_RX_CAP) return false;
    }
    return true;
}

/* The stream's rule: no frame -> a zero frame; bearings >= n, rx slots >= n_rx and bytes past a
 * frame's length are zero (so a recording depends only on what the loop can see). */
static void zero_unused(adse_replay_in_t *r)
{
    int k;
    if (!r->has_frame) memset(&r->frame, 0, sizeof r->frame);
    for (k = r->frame.n; k < ADSE_MAX_NEIGHBORS; ++k) memset(&r->frame.b[k], 0, sizeof r->frame.b[k]);
    for (k = 0; k < ADSE_REPLAY_MAX_RX; ++k) {
        const size_t len = k < (int)r->n_rx ? r->rx_len[k] : 0u;
        if (k >= (int)r->n_rx) r->rx_len[k] = 0;
        memset(r->rx[k] + len, 0, ADSE_REPLAY_RX_CAP - len);
    }
}

int adse_replay_writer_tick(adse_replay_writer_t *w, const adse_replay_in_t *rec)
{
    adse_replay_in_t r;
    if (w->f == NULL || w->err != 0) return -1;
    if (rec->n_rx > ADSE_REPLAY_MAX_RX || (rec->has_frame && rec->frame.n > ADSE_MAX_NEIGHBORS) ||
        !rx_lengths_ok(rec)) {
        w->err = -1;
        return -1;
    }
    r = *rec;
    r.index = w->n_records;
    zero_unused(&r);
    adse_replay_put_in(w->buf, &r);
    if (fwrite(w->buf, 1, sizeof w->buf, w->f) != sizeof w->buf) {
        w->err = -1;
        return -1;
    }
    w->n_records++;
    return 0;
}

int adse_replay_writer_close(adse_replay_writer_t *w)
{
    int rc = w->err;
    if (w->f != NULL && fclose(w->f) != 0) rc = -1;
    w->f = NULL;
    return rc;
}

void adse_replay_in_clear(adse_replay_in_t *rec, int64_t t_us)
{
    memset(rec, 0, sizeof *rec);
    rec->t_us = t_us;
}

int adse_replay_in_add_rx(adse_replay_in_t *rec, const uint8_t *bytes, size_t len)
{
    if (rec->n_rx >= ADSE_REPLAY_MAX_RX || len > ADSE_REPLAY_RX_CAP) return -1;
    memcpy(rec->rx[rec->n_rx], bytes, len);
    rec->rx_len[rec->n_rx] = (uint16_t)len;
    rec->n_rx++;
    return 0;
}
