/*
 * eventlog.c - the world's LCM event log (see eventlog.h).
 */
#include "eventlog.h"

#include <string.h>
#include <sys/time.h>

#include "agents.h"

int64_t hs_utime_now(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
}

int hs_evlog_open(hs_evlog_t *l, const char *path)
{
    memset(l, 0, sizeof *l);
    if (path == NULL) return 0;
    l->on = hs_lcmlog_wopen(&l->w, path) == 0;
    return l->on ? 0 : -1;
}

static void write_event(hs_evlog_t *l, const char *channel, const void *data, uint32_t len, int64_t utime)
{
    hs_lcmlog_write(&l->w, channel, data, len, utime);
    l->failed = l->w.failed;
    l->n_events = l->w.n_events;
}

void hs_evlog_own(hs_evlog_t *l, const char *channel, const void *data, uint32_t len)
{
    if (!l->on || l->failed) return;
    l->own[l->n_own++ % HS_EVLOG_OWN_RING] = hs_fnv1a(HS_FNV1A_START, data, len);
    write_event(l, channel, data, len, hs_utime_now());
}

void hs_evlog_received(hs_evlog_t *l, const lcm_recv_buf_t *rb, const char *channel)
{
    const uint64_t f = hs_fnv1a(HS_FNV1A_START, rb->data, rb->data_size);
    unsigned k;
    if (!l->on || l->failed) return;
    for (k = 0; k < HS_EVLOG_OWN_RING; ++k) {
        if (l->own[k] == f && f != 0) {
            l->own[k] = 0;
            return;
        }
    }
    write_event(l, channel, rb->data, rb->data_size, rb->recv_utime);
}

int hs_evlog_close(hs_evlog_t *l)
{
    int rc = 0;
    if (l->on) rc = hs_lcmlog_wclose(&l->w, hs_utime_now());
    l->on = false;
    return rc;
}
