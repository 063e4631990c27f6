/*
 * eventlog.c - the world's LCM event log (see eventlog.h).
 */
#include "eventlog.h"

#include <string.h>
#include <sys/time.h>

#include "adse_tick_input.h"
#include "adse_tick_output.h"
#include "adse_world_state.h"
#include "agents.h"
#include "node.h"

int64_t hs_utime_now(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
}

void hs_evlog_open(hs_evlog_t *l, FILE *f)
{
    memset(l, 0, sizeof *l);
    if (f == NULL) return;
    hs_lcmlog_wopen(&l->w, f);
    l->on = true;
}

uint64_t hs_evlog_projected_bytes(int n_agents, int64_t n_ticks)
{
    /* per tick: every agent's input (published) and output (received), the world's state */
    const uint64_t agent = 2u * HS_LCMLOG_HEADER + sizeof "ADSE_IN_0" - 1 + sizeof "ADSE_OUT_0" - 1 +
                           (uint64_t)HS_LCM_SIZE(adse_tick_input) + (uint64_t)HS_LCM_SIZE(adse_tick_output);
    const uint64_t world = HS_LCMLOG_HEADER + sizeof "ADSE_WORLD" - 1 + (uint64_t)HS_LCM_SIZE(adse_world_state);
    return (uint64_t)(n_ticks + 1) * ((uint64_t)n_agents * agent + world);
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

const char *hs_evlog_error(const hs_evlog_t *l) { return l->w.error != 0 ? strerror(l->w.error) : "write error"; }
