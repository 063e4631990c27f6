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

static void write_event(hs_evlog_t *l, const char *channel, const void *data, uint32_t len, int64_t utime)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.channel = (char *)channel;
    ev.datalen = (int32_t)len;
    ev.data = (void *)data;
    if (lcm_eventlog_write_event(l->log, &ev) != 0) l->failed = true;
    l->n_events++;
}

int hs_evlog_open(hs_evlog_t *l, const char *path)
{
    memset(l, 0, sizeof *l);
    if (path == NULL) return 0;
    l->log = lcm_eventlog_create(path, "w");
    return l->log != NULL ? 0 : -1;
}

void hs_evlog_own(hs_evlog_t *l, const char *channel, const void *data, uint32_t len)
{
    if (l->log == NULL || l->failed) return;
    l->own[l->n_own++ % HS_EVLOG_OWN_RING] = hs_fnv1a(HS_FNV1A_START, data, len);
    write_event(l, channel, data, len, hs_utime_now());
}

void hs_evlog_received(hs_evlog_t *l, const lcm_recv_buf_t *rb, const char *channel)
{
    const uint64_t f = hs_fnv1a(HS_FNV1A_START, rb->data, rb->data_size);
    unsigned k;
    if (l->log == NULL || l->failed) return;
    for (k = 0; k < HS_EVLOG_OWN_RING; ++k) {
        if (l->own[k] == f && f != 0) {
            l->own[k] = 0;
            return;
        }
    }
    write_event(l, channel, rb->data, rb->data_size, rb->recv_utime);
}

void hs_evlog_close(hs_evlog_t *l)
{
    if (l->log != NULL) lcm_eventlog_destroy(l->log);
    l->log = NULL;
}
