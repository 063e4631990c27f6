/*
 * bus.c - message bus and link model (see bus.h, link.h).
 */
#include "bus.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "agents.h"

#define PURPOSE_LINK 2  /* loss and duplication (the draws of the first link model) */
#define PURPOSE_DELAY 4 /* jitter (3: the agents' own seeds, agents.c) */

static int popcount(uint32_t x)
{
    int c = 0;
    for (; x != 0u; x &= x - 1u) ++c;
    return c;
}

int hs_bus_init(hs_bus_t *bus, const hs_scenario_t *sc, char *err, size_t errlen)
{
    int i, j, s, most = 1;
    const hs_link_t *lk = &sc->link;
    memset(bus, 0, sizeof *bus);
    bus->sc = sc;
    bus->n = sc->n_agents;
    for (i = 0; i < bus->n; ++i) {
        adse_agent_config_t cfg;
        hs_agent_config(sc, i, &cfg);
        for (s = 0; s < (int)cfg.n_nbrs; ++s) bus->comm[i] |= 1u << cfg.nbr[s].id;
        for (j = 0; j < bus->n; ++j) {
            bus->link_rng[i][j] = rng_stream(sc->seed, PURPOSE_LINK, (uint64_t)i, (uint64_t)j);
            bus->delay_rng[i][j] = rng_stream(sc->seed, PURPOSE_DELAY, (uint64_t)i, (uint64_t)j);
            bus->newest_us[i][j] = -1;
        }
        hs_bucket_init(&bus->bucket[i]);
        adse_frame_tx_init(&bus->tx[i], adse_agent_cons_channels(&sc->params));
        if (popcount(bus->comm[i]) > most) most = popcount(bus->comm[i]);
    }
    /* one frame per sender and tick, twice, over the longest delay (and the tick it was sent in) */
    bus->cap = 2 * most * (int)((lk->latency_us + lk->jitter_us) / sc->tick_us + 2);
    if (bus->cap < HS_RX_MAX) bus->cap = HS_RX_MAX;
    bus->due = malloc(sizeof *bus->due * (size_t)bus->cap);
    for (i = 0; i < bus->n && bus->due != NULL; ++i) {
        bus->inbox[i].slot = malloc(sizeof *bus->inbox[i].slot * (size_t)bus->cap);
        if (bus->inbox[i].slot == NULL) break;
    }
    if (bus->due == NULL || i < bus->n) {
        hs_bus_free(bus);
        snprintf(err, errlen, "bus: out of memory for %d in-flight frames per agent", bus->cap);
        return -1;
    }
    return 0;
}

void hs_bus_free(hs_bus_t *bus)
{
    int i;
    for (i = 0; i < ADSE_MAX_AGENTS; ++i) {
        free(bus->inbox[i].slot);
        bus->inbox[i].slot = NULL;
    }
    free(bus->due);
    bus->due = NULL;
}

/* due[0..n) stably by delivery time (equal times keep their send order). */
static void sort_due(hs_bus_msg_t *due, int n)
{
    int k, m;
    for (k = 1; k < n; ++k) {
        if (due[k].deliver_us >= due[k - 1].deliver_us) continue;
        {
            hs_bus_msg_t x = due[k];
            for (m = k; m > 0 && due[m - 1].deliver_us > x.deliver_us; --m) due[m] = due[m - 1];
            due[m] = x;
        }
    }
}

/* More than HS_RX_MAX due: keep only the newest copy of each sender (what the receiver keeps anyway). */
static int supersede(hs_bus_msg_t *due, int n, hs_link_counts_t *cnt)
{
    int k, m, out = 0;
    for (k = 0; k < n; ++k) {
        bool keep = true;
        for (m = 0; m < n && keep; ++m) {
            if (m == k || due[m].from != due[k].from) continue;
            keep = due[m].sent_us < due[k].sent_us || (due[m].sent_us == due[k].sent_us && m > k);
        }
        if (keep)
            due[out++] = due[k];
        else
            cnt->superseded++;
    }
    return out;
}

/* The schedule's events of the tick, and the age of what i holds from each neighbour. */
static void note_tick(hs_bus_t *bus, int i, int64_t t_us, bool silent, hs_link_counts_t *cnt)
{
    const hs_link_t *lk = &bus->sc->link;
    int j;
    if (hs_link_outage_begins(lk, i, t_us, bus->sc->tick_us)) cnt->outages++;
    if (hs_link_reboot_due(lk, i, t_us, bus->sc->tick_us)) {
        cnt->reboots++;
        for (j = 0; j < bus->n; ++j) bus->newest_us[i][j] = -1; /* what it held is gone */
        adse_frame_tx_init(&bus->tx[i], bus->tx[i].chan_mask);  /* and what it had sent */
    }
    if (silent) return;
    for (j = 0; j < bus->n; ++j) {
        const int64_t s = bus->newest_us[i][j];
        if ((bus->comm[i] & (1u << j)) != 0u && s >= 0 && (unsigned long long)(t_us - s) > cnt->held_age_max_us[j])
            cnt->held_age_max_us[j] = (unsigned long long)(t_us - s);
    }
}

void hs_bus_due(hs_bus_t *bus, int i, int64_t t_us, uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], uint16_t *rx_len, int *n_rx,
                hs_link_counts_t *cnt)
{
    const bool silent = hs_link_silent(&bus->sc->link, i, t_us);
    int k, m = 0, n_due = 0;
    for (k = 0; k < bus->inbox[i].n; ++k) {
        const hs_bus_msg_t *b = &bus->inbox[i].slot[k];
        if (b->deliver_us > t_us)
            bus->inbox[i].slot[m++] = *b;
        else if (silent)
            cnt->lost_outage++;
        else
            bus->due[n_due++] = *b;
    }
    bus->inbox[i].n = m;
    sort_due(bus->due, n_due);
    if (n_due > HS_RX_MAX) n_due = supersede(bus->due, n_due, cnt);
    for (k = 0; k < n_due; ++k) {
        const hs_bus_msg_t *b = &bus->due[k];
        int64_t *newest = &bus->newest_us[i][b->from];
        cnt->delivered++;
        if ((unsigned long long)(t_us - b->sent_us) > cnt->max_age_us)
            cnt->max_age_us = (unsigned long long)(t_us - b->sent_us);
        if (b->sent_us < *newest) cnt->reordered++;
        if (b->sent_us > *newest) *newest = b->sent_us;
        memcpy(rx[k], b->bytes, b->len);
        rx_len[k] = b->len;
    }
    *n_rx = n_due;
    note_tick(bus, i, t_us, silent, cnt);
}

/* One frame of sender i on its link to j: lost, once or twice into j's inbox. */
static int to_link(hs_bus_t *bus, int i, int j, int64_t t_us, const uint8_t *bytes, int n_bytes, bool on_air,
                   hs_link_counts_t *cnt, char *err, size_t errlen)
{
    const hs_link_t *lk = &bus->sc->link;
    rng_t *r = &bus->link_rng[i][j];
    /* the link model draws its numbers whether or not they act, so loss, duplication, delays,
     * outages and budgets do not shift each other's streams */
    const double u_loss = rng_uniform(r), u_dup = rng_uniform(r);
    const double u_delay[2] = {rng_uniform(&bus->delay_rng[i][j]), rng_uniform(&bus->delay_rng[i][j])};
    int copies = 1, c;
    if (!on_air) return 0;
    cnt->sent++;
    if (hs_link_lost(&bus->burst[i][j], lk, u_loss)) {
        cnt->lost++;
        return 0;
    }
    if (u_dup < lk->duplicate) {
        copies = 2;
        cnt->duplicated++;
    }
    for (c = 0; c < copies; ++c) {
        hs_bus_msg_t *slot;
        if (bus->inbox[j].n >= bus->cap) {
            snprintf(err, errlen, "bus: inbox of agent %d overflowed (%d frames in flight)", j, bus->cap);
            return -1;
        }
        slot = &bus->inbox[j].slot[bus->inbox[j].n++];
        slot->deliver_us = t_us + hs_link_delay_us(lk, u_delay[c]);
        slot->sent_us = t_us;
        slot->from = (uint8_t)i;
        slot->len = (uint16_t)n_bytes;
        memcpy(slot->bytes, bytes, (size_t)n_bytes);
    }
    return 0;
}

int hs_bus_send(hs_bus_t *bus, int i, int64_t t_us, const adse_msg_t *msg, hs_link_counts_t *cnt, char *err,
                size_t errlen)
{
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
    const hs_link_t *lk = &bus->sc->link;
    const size_t mtu = lk->frame_mtu < ADSE_MSG_WIRE_SIZE ? (size_t)lk->frame_mtu : sizeof bytes;
    /* the scheduler moves on when the frame goes out (or the sender believes it does:
     * an outage), not when its budget refuses it */
    adse_frame_tx_t next = bus->tx[i];
    const int n_bytes = lk->frame_mtu > 0 ? adse_frame_encode(&next, bytes, mtu, msg)
                                          : adse_msg_encode(bytes, sizeof bytes, msg);
    bool on_air = true, refused = false;
    int j, fits;
    if (n_bytes <= 0) {
        snprintf(err, errlen, "agent %d: %s encoding failed (status %d)", i, lk->frame_mtu > 0 ? "frame" : "message",
                 n_bytes);
        return -1;
    }
    cnt->offered++;
    if (hs_link_silent(lk, i, t_us)) {
        cnt->silenced++;
        on_air = false;
    } else if ((fits = hs_bucket_admit(&bus->bucket[i], lk, t_us, n_bytes)) <= 0) {
        if (fits < 0) {
            snprintf(err, errlen, "link.bandwidth_burst_B = %lld: smaller than agent %d's frame of %d bytes",
                     (long long)lk->bandwidth_burst_B, i, n_bytes);
            return -1;
        }
        cnt->dropped_bw++;
        on_air = false;
        refused = true;
    }
    if (on_air) cnt->bytes_sent += (unsigned long long)n_bytes;
    if (!refused) bus->tx[i] = next;
    for (j = 0; j < bus->n; ++j) {
        if ((bus->comm[i] & (1u << j)) == 0u) continue;
        if (to_link(bus, i, j, t_us, bytes, n_bytes, on_air, cnt, err, errlen) != 0) return -1;
    }
    return 0;
}
