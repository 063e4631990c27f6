/*
 * bus.c - message bus and link model (see bus.h).
 */
#include "bus.h"

#include <stdio.h>
#include <string.h>

#include "agents.h"

void hs_bus_init(hs_bus_t *bus, const hs_scenario_t *sc)
{
    int i, j, s;
    memset(bus, 0, sizeof *bus);
    bus->sc = sc;
    bus->n = sc->n_agents;
    for (i = 0; i < bus->n; ++i) {
        adse_agent_config_t cfg;
        hs_agent_config(sc, i, &cfg);
        for (s = 0; s < (int)cfg.n_nbrs; ++s) bus->comm[i] |= 1u << cfg.nbr[s].id;
        for (j = 0; j < bus->n; ++j) bus->link_rng[i][j] = rng_stream(sc->seed, 2, (uint64_t)i, (uint64_t)j);
    }
}

int hs_bus_due(hs_bus_t *bus, int i, int64_t t_us, uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], int *n_rx, char *err,
               size_t errlen)
{
    int k, m = 0;
    *n_rx = 0;
    for (k = 0; k < bus->inbox[i].n; ++k) {
        hs_bus_msg_t *b = &bus->inbox[i].slot[k];
        if (b->deliver_us > t_us) {
            bus->inbox[i].slot[m++] = *b;
            continue;
        }
        if (*n_rx >= HS_RX_MAX) {
            snprintf(err, errlen, "bus: more than %d messages due to agent %d at t = %.3f s", HS_RX_MAX, i,
                     (double)t_us * 1e-6);
            return -1;
        }
        memcpy(rx[(*n_rx)++], b->bytes, sizeof b->bytes);
    }
    bus->inbox[i].n = m;
    return 0;
}

int hs_bus_send(hs_bus_t *bus, int i, int64_t t_us, const adse_msg_t *msg, hs_link_counts_t *cnt, char *err,
                size_t errlen)
{
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
    int j;
    const hs_link_t *lk = &bus->sc->link;
    if (adse_msg_encode(bytes, sizeof bytes, msg) != ADSE_MSG_WIRE_SIZE) {
        snprintf(err, errlen, "agent %d: message encoding failed", i);
        return -1;
    }
    for (j = 0; j < bus->n; ++j) {
        int copies = 1, c;
        rng_t *r = &bus->link_rng[i][j];
        if ((bus->comm[i] & (1u << j)) == 0u) continue;
        cnt->sent++;
        /* the link model draws its numbers whether or not they act, so loss
         * and duplication settings do not shift each other's streams */
        {
            const double u_loss = rng_uniform(r), u_dup = rng_uniform(r);
            if (u_loss < lk->loss) {
                cnt->lost++;
                continue;
            }
            if (u_dup < lk->duplicate) {
                copies = 2;
                cnt->duplicated++;
            }
        }
        for (c = 0; c < copies; ++c) {
            hs_bus_msg_t *slot;
            if (bus->inbox[j].n >= HS_BUS_SLOTS) {
                snprintf(err, errlen, "bus: inbox of agent %d overflowed (latency too long?)", j);
                return -1;
            }
            slot = &bus->inbox[j].slot[bus->inbox[j].n++];
            slot->deliver_us = t_us + (int64_t)lk->latency_ticks * bus->sc->tick_us;
            slot->from = (uint8_t)i;
            memcpy(slot->bytes, bytes, sizeof bytes);
        }
    }
    return 0;
}
