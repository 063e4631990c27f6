/*
 * scenario_link.c - a scenario's "link" object (scenario_json.h; host_sim/README.md
 * "Link model"): delays, losses, the bandwidth budget, outages and reboots.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "adse/agent.h"
#include "adse_frame.h"
#include "scenario.h"
#include "scenario_json.h"

static int64_t to_us(double s) { return (int64_t)llround(s * 1e6); }

/* "outages" (kind 0) or "reboots" (kind 1): their entries' agent and two times. */
static int parse_event(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *o, int kind, size_t k)
{
    static const char *const outage_keys[] = {"agent", "from_s", "duration_s", NULL};
    static const char *const reboot_keys[] = {"agent", "at_s", "down_s", NULL};
    const char *const *keys = kind == 0 ? outage_keys : reboot_keys;
    char where[64], f[96];
    long long agent;
    double t0 = 0.0, d = 0.0;
    snprintf(where, sizeof where, "link.%s[%zu]", kind == 0 ? "outages" : "reboots", k);
    if (!json_is_object(o)) return hs_json_fail(c, where, "is %s, expected an object", hs_json_type_name(o));
    if (hs_json_check_keys(c, o, where, keys)) return -1;
    snprintf(f, sizeof f, "%s.agent", where);
    if (hs_json_get_int(c, o, "agent", f, 0, sc->n_agents - 1, &agent, true)) return -1;
    snprintf(f, sizeof f, "%s.%s", where, keys[1]);
    /* a reboot at 0 would be the start itself */
    if (hs_json_get_num(c, o, keys[1], f, kind == 0 ? 0.0 : 1e-6, 1e6, &t0, true)) return -1;
    snprintf(f, sizeof f, "%s.%s", where, keys[2]);
    if (hs_json_get_num(c, o, keys[2], f, kind == 0 ? 1e-6 : 0.0, 1e6, &d, true)) return -1;
    if (kind == 0) {
        sc->link.outage[k].agent = (int)agent;
        sc->link.outage[k].from_us = to_us(t0);
        sc->link.outage[k].until_us = to_us(t0 + d);
    } else {
        sc->link.reboot[k].agent = (int)agent;
        sc->link.reboot[k].at_us = to_us(t0);
        sc->link.reboot[k].up_us = to_us(t0 + d);
    }
    return 0;
}

static int parse_events(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *link, int kind)
{
    const char *name = kind == 0 ? "outages" : "reboots";
    json_t *a = json_object_get(link, name);
    char where[32];
    size_t k;
    snprintf(where, sizeof where, "link.%s", name);
    if (a == NULL) return 0;
    if (!json_is_array(a)) return hs_json_fail(c, where, "is %s, expected an array", hs_json_type_name(a));
    if (json_array_size(a) > HS_MAX_LINK_EVENTS)
        return hs_json_fail(c, where, "has %zu entries, at most %d are supported", json_array_size(a),
                            HS_MAX_LINK_EVENTS);
    for (k = 0; k < json_array_size(a); ++k)
        if (parse_event(c, sc, json_array_get(a, k), kind, k)) return -1;
    if (kind == 0)
        sc->link.n_outages = (int)json_array_size(a);
    else
        sc->link.n_reboots = (int)json_array_size(a);
    return 0;
}

/* latency_ticks (the first model's key) or latency_s, and jitter_s */
static int parse_delay(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *v)
{
    hs_link_t *lk = &sc->link;
    long long ll = 1;
    double lat = 0.0, jit = 0.0;
    if (json_object_get(v, "latency_ticks") != NULL && json_object_get(v, "latency_s") != NULL)
        return hs_json_fail(c, "link.latency_s", "is given with link.latency_ticks: expected one of the two");
    if (hs_json_get_int(c, v, "latency_ticks", "link.latency_ticks", 1, HS_LINK_LATENCY_MAX, &ll, false)) return -1;
    lk->latency_ticks = (int)ll;
    lk->latency_us = ll * sc->tick_us;
    if (json_object_get(v, "latency_s") != NULL) {
        if (hs_json_get_num(c, v, "latency_s", "link.latency_s", 0.0, 1.0, &lat, true)) return -1;
        lk->latency_ticks = 0;
        lk->latency_us = to_us(lat);
    }
    if (hs_json_get_num(c, v, "jitter_s", "link.jitter_s", 0.0, 1.0, &jit, false)) return -1;
    lk->jitter_us = to_us(jit);
    if (lk->jitter_us > lk->latency_us)
        return hs_json_fail(c, "link.jitter_s",
                            "%g is more than the latency %g s: expected at most the latency (the delay is uniform "
                            "in [latency - jitter, latency + jitter] and cannot be negative)",
                            jit, (double)lk->latency_us * 1e-6);
    return 0;
}

static int parse_losses(hs_json_ctx_t *c, hs_link_t *lk, json_t *v)
{
    if (hs_json_get_num(c, v, "loss", "link.loss", 0.0, 0.99, &lk->loss, false)) return -1;
    if (hs_json_get_num(c, v, "duplicate", "link.duplicate", 0.0, 0.99, &lk->duplicate, false)) return -1;
    if (hs_json_get_num(c, v, "burst_loss", "link.burst_loss", 0.0, 1e6, &lk->burst_loss, false)) return -1;
    if (lk->burst_loss > 0.0 && lk->burst_loss < 1.0)
        return hs_json_fail(c, "link.burst_loss", "%g: expected 0 (independent losses) or a mean burst of >= 1 frame",
                            lk->burst_loss);
    /* p(good -> bad) = loss / (1 - loss) / burst <= 1 */
    if (lk->burst_loss > 0.0 && lk->loss / (1.0 - lk->loss) > lk->burst_loss)
        return hs_json_fail(c, "link.burst_loss",
                            "%g: with loss %g the mean burst must be at least loss / (1 - loss) = %g frames",
                            lk->burst_loss, lk->loss, lk->loss / (1.0 - lk->loss));
    return 0;
}

int hs_scenario_parse_link(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *v)
{
    long long bw = 0, burst = 0, mtu = HS_FRAME_MTU_DEFAULT;
    memset(&sc->link, 0, sizeof sc->link);
    sc->link.latency_ticks = 1;
    sc->link.latency_us = sc->tick_us;
    sc->link.frame_mtu = HS_FRAME_MTU_DEFAULT;
    if (v == NULL) return 0;
    if (parse_delay(c, sc, v) || parse_losses(c, &sc->link, v)) return -1;
    if (hs_json_get_int(c, v, "bandwidth_Bps", "link.bandwidth_Bps", 0, 1000000000, &bw, false)) return -1;
    if (hs_json_get_int(c, v, "bandwidth_burst_B", "link.bandwidth_burst_B", 0, 1000000000, &burst, false)) return -1;
    sc->link.bandwidth_Bps = bw;
    sc->link.bandwidth_burst_B = burst;
    if (hs_json_get_int(c, v, "frame_mtu", "link.frame_mtu", 0, 65535, &mtu, false)) return -1;
    /* a frame that cannot hold the largest item would never carry a bearing: the neighbours'
     * back bearings would silently never arrive */
    if (mtu != 0 && mtu < ADSE_FRAME_HEADER + ADSE_FRAME_BEARING)
        return hs_json_fail(c, "link.frame_mtu",
                            "%lld: a frame must hold its %d-byte header and state and one %d-byte bearing, at least "
                            "%d bytes (0: the whole message)",
                            mtu, ADSE_FRAME_HEADER, ADSE_FRAME_BEARING, ADSE_FRAME_HEADER + ADSE_FRAME_BEARING);
    sc->link.frame_mtu = (int)mtu;
    return parse_events(c, sc, v, 0) || parse_events(c, sc, v, 1);
}

/*
 * Frames and max_msg_age_us (issue 12; host_sim/README.md "Radio frames"): an
 * item a frame does not carry waits for a later one, and its receiver drops
 * it once older than max_msg_age_us. Agent i's message has c consensus
 * channels (8 B each) and one bearing per neighbour it senses (12 B), k =
 * ceil(items / (frame_mtu - header)) frames; an item is then up to
 * latency + jitter + k x broadcast_period_us old. Measured: paper-4 at 50 ms
 * and 50 Hz over 64 B frames, 50 + 3 x 20 = 110 ms > 100 ms: 2.9% scale
 * error, 0.23% with max_msg_age_us 200 ms.
 */
int hs_link_age_warning(const hs_scenario_t *sc, char *msg, size_t n)
{
    const int room = sc->link.frame_mtu - ADSE_FRAME_HEADER;
    const uint8_t chans = adse_agent_cons_channels(&sc->params);
    int c = 0, i, e, worst = -1, worst_b = 0, worst_k = 0;
    int64_t age = 0;
    if (sc->link.frame_mtu <= 0 || room <= 0) return 0;
    for (i = 0; i < ADSE_CONS_CHANNELS; ++i) c += (chans >> i) & 1;
    for (i = 0; i < sc->n_agents; ++i) {
        int b = 0, k;
        for (e = 0; e < sc->n_edges; ++e) b += sc->edge[e].i == i;
        k = (ADSE_FRAME_CHAN * c + ADSE_FRAME_BEARING * b + room - 1) / room;
        if (k > worst_k) {
            worst = i;
            worst_b = b;
            worst_k = k;
        }
    }
    if (worst < 0) return 0;
    age = sc->link.latency_us + sc->link.jitter_us + (int64_t)worst_k * sc->params.broadcast_period_us;
    if (age <= sc->params.max_msg_age_us) return 0;
    snprintf(msg, n,
             "link: agent %d's message takes %d frames of %d B (%d channels, %d bearings); with a broadcast every "
             "%.3g ms and up to %.3g ms of latency its items are up to %.3g ms old, over max_msg_age_us %.3g ms: "
             "receivers drop them as stale (raise params.max_msg_age_us or link.frame_mtu, or broadcast faster)",
             worst, worst_k, sc->link.frame_mtu, c, worst_b, (double)sc->params.broadcast_period_us * 1e-3,
             (double)(sc->link.latency_us + sc->link.jitter_us) * 1e-3, (double)age * 1e-3,
             (double)sc->params.max_msg_age_us * 1e-3);
    return 1;
}
