/*
 * link.c - the link model's pieces (see link.h).
 */
#include "link.h"

#include <math.h>

/* HS_LINK_N_SCALARS is the length of HS_LINK_SCALARS */
#define SLOT(name) SLOT_##name,
enum { HS_LINK_SCALARS(SLOT) N_SLOTS };
#undef SLOT
typedef char n_scalars_right[N_SLOTS == HS_LINK_N_SCALARS ? 1 : -1];

void hs_link_counts_pack(const hs_link_counts_t *c, int64_t *flat)
{
    int k = 0;
#define PACK(name) flat[k++] = (int64_t)c->name;
    HS_LINK_SCALARS(PACK)
#undef PACK
}

void hs_link_counts_unpack(hs_link_counts_t *c, const int64_t *flat)
{
    int k = 0;
#define UNPACK(name) c->name = (unsigned long long)flat[k++];
    HS_LINK_SCALARS(UNPACK)
#undef UNPACK
}

static bool in_outage(const hs_link_t *lk, int i, int64_t t_us)
{
    int k;
    for (k = 0; k < lk->n_outages; ++k)
        if (lk->outage[k].agent == i && t_us >= lk->outage[k].from_us && t_us < lk->outage[k].until_us) return true;
    return false;
}

bool hs_link_down(const hs_link_t *lk, int i, int64_t t_us)
{
    int k;
    for (k = 0; k < lk->n_reboots; ++k)
        if (lk->reboot[k].agent == i && t_us >= lk->reboot[k].at_us && t_us < lk->reboot[k].up_us) return true;
    return false;
}

bool hs_link_silent(const hs_link_t *lk, int i, int64_t t_us)
{
    return in_outage(lk, i, t_us) || hs_link_down(lk, i, t_us);
}

/* t is the first tick at or after t_event: t_event in (t - tick, t] */
static bool first_tick_at(int64_t t_event_us, int64_t t_us, int64_t tick_us)
{
    return t_event_us <= t_us && t_event_us > t_us - tick_us;
}

bool hs_link_reboot_due(const hs_link_t *lk, int i, int64_t t_us, int64_t tick_us)
{
    int k;
    for (k = 0; k < lk->n_reboots; ++k)
        if (lk->reboot[k].agent == i && first_tick_at(lk->reboot[k].up_us, t_us, tick_us)) return true;
    return false;
}

bool hs_link_outage_begins(const hs_link_t *lk, int i, int64_t t_us, int64_t tick_us)
{
    int k;
    for (k = 0; k < lk->n_outages; ++k)
        if (lk->outage[k].agent == i && first_tick_at(lk->outage[k].from_us, t_us, tick_us)) return true;
    return false;
}

void hs_bucket_init(hs_bucket_t *b)
{
    b->tokens_ubyte = -1; /* full: filled at the first frame, when its size is known */
    b->t_last_us = 0;
}

int hs_bucket_admit(hs_bucket_t *b, const hs_link_t *lk, int64_t t_us, int64_t n_bytes)
{
    const int64_t R = lk->bandwidth_Bps;
    int64_t depth, dt_us;
    if (R <= 0) return 1;
    depth = (lk->bandwidth_burst_B > 0 ? lk->bandwidth_burst_B : 2 * n_bytes) * 1000000;
    if (n_bytes * 1000000 > depth) return -1;
    /* R [B/s] * dt [us] is the refill in micro-bytes; dt capped where the bucket is full anyway */
    dt_us = t_us - b->t_last_us;
    if (b->tokens_ubyte < 0 || dt_us > depth / R + 1)
        b->tokens_ubyte = depth;
    else
        b->tokens_ubyte += dt_us * R;
    if (b->tokens_ubyte > depth) b->tokens_ubyte = depth;
    b->t_last_us = t_us;
    if (b->tokens_ubyte < n_bytes * 1000000) return 0;
    b->tokens_ubyte -= n_bytes * 1000000;
    return 1;
}

bool hs_link_lost(hs_burst_t *s, const hs_link_t *lk, double u)
{
    double p_gb, p_bg;
    if (lk->burst_loss <= 0.0) return u < lk->loss;
    /* stationary P(bad) = p_gb / (p_gb + p_bg) = loss; mean stay in bad = 1 / p_bg = burst_loss */
    p_bg = 1.0 / lk->burst_loss;
    p_gb = lk->loss / (1.0 - lk->loss) * p_bg;
    s->bad = s->bad ? !(u < p_bg) : u < p_gb;
    return s->bad;
}

int64_t hs_link_delay_us(const hs_link_t *lk, double u)
{
    if (lk->jitter_us == 0) return lk->latency_us;
    return lk->latency_us + (int64_t)llround((2.0 * u - 1.0) * (double)lk->jitter_us);
}
