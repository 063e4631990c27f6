/*
 * lcmpkt_world.c - the world side of the lcmpkt fuzz target (see
 * fuzz_lcmpkt.c for the contract): a world set up by hand with a tick in
 * flight (or none) is fed replies and statuses on its channels and others.
 */
#include <string.h>

#include "fuzz.h"
#include "fuzz_lcmpkt.h"
#include "lcm_conv.h"
#include "transport_int.h"
#include "adse_agent_status.h"

enum { OUTPUT, STATUS };

/* What the checks compare: the world's counters and flags before a packet. */
typedef struct {
    uint64_t rej[HS_NODE_N_REJECT];
    unsigned long long dup;
    bool have[ADSE_MAX_AGENTS], ready[ADSE_MAX_AGENTS], done[ADSE_MAX_AGENTS], mismatch[ADSE_MAX_AGENTS];
    uint64_t their_digest[ADSE_MAX_AGENTS];
    uint64_t agent_rej[ADSE_MAX_AGENTS][HS_NODE_N_REJECT];
} snap_t;

static hs_lcm_world_t W;
static adse_agent_output_t wout[ADSE_MAX_AGENTS], wout_b[ADSE_MAX_AGENTS];
static hs_rx_stats_t wst[ADSE_MAX_AGENTS], wst_b[ADSE_MAX_AGENTS];
static adse_status_t wstatus[ADSE_MAX_AGENTS], wstatus_b[ADSE_MAX_AGENTS];
static adse_tick_output O, dec;
static uint8_t pay[PKT_CAP], pkt[PKT_CAP + ADSE_AUTH_OVERHEAD], ea[PKT_CAP], eb[PKT_CAP];
static sealer_t z;

static void snap(snap_t *b)
{
    memcpy(b->rej, W.rej, sizeof b->rej);
    b->dup = W.n_dup_replies;
    memcpy(b->have, W.have, sizeof b->have);
    memcpy(b->ready, W.ready, sizeof b->ready);
    memcpy(b->done, W.done, sizeof b->done);
    memcpy(b->mismatch, W.mismatch, sizeof b->mismatch);
    memcpy(b->their_digest, W.their_digest, sizeof b->their_digest);
    memcpy(b->agent_rej, W.agent_rej, sizeof b->agent_rej);
    memcpy(wout_b, wout, sizeof wout);
    memcpy(wst_b, wst, sizeof wst);
    memcpy(wstatus_b, wstatus, sizeof wstatus);
}

/* A double: usually a small plausible real (fuzz_src.h), sometimes raw bits. */
static double dbl(src_t *s)
{
    uint8_t b[sizeof(double)];
    double d;
    if (u8(s) >= 8) return (double)real(s);
    (void)take(s, b, sizeof b);
    memcpy(&d, b, sizeof d);
    return d;
}

/* One field of the reply overwritten from the bytes. */
static void edit_output(src_t *s, adse_tick_output *L)
{
    const uint8_t what = u8(s);
    const int k = u8(s) % ADSE_MAX_NEIGHBORS;
    switch (what % 16) {
    case 0: L->run_id += (int8_t)u8(s); break;
    case 1: L->agent_id = (int8_t)u8(s); break;
    case 2: L->tick += (int8_t)u8(s); break;
    case 3: L->t_us += (int8_t)u8(s); break;
    case 4: L->status = (int16_t)u16(s); break;
    case 5: L->rx_delivered = (int16_t)u16(s); break;
    case 6: L->rx_rejected = (int16_t)u16(s); break;
    case 7: L->u_cmd_b[k % 3] = dbl(s); break;
    case 8: L->w_cmd = dbl(s); break;
    case 9: L->tel.pose[k % 4] = dbl(s); break;
    case 10: L->tel.nbr[k].chi_hat = dbl(s); break;
    case 11: L->tel.n_nbrs = (int8_t)u8(s); break;
    case 12: L->tel.nbr[k].id = (int8_t)u8(s); break;
    case 13: L->msg.sender = (int8_t)u8(s); break;
    case 14: L->msg.t_us += (int8_t)u8(s); break;
    default: L->msg.bearing[k][u8(s) % 3] = (float)dbl(s); break;
    }
}

/* Agent j's genuine reply to the tick in flight, a few fields edited. */
static size_t make_output(src_t *s, const fixture_t *fx, int si, int j)
{
    const int n_edits = u8(s) % 4;
    int k;
    O = fx->reply[si][j];
    O.tick = W.tick;
    for (k = 0; k < n_edits; ++k) edit_output(s, &O);
    return (size_t)adse_tick_output_encode(pay, 0, PKT_CAP, &O);
}

/* Agent j's status: READY with its digest unless the bytes say otherwise. */
static size_t make_status(src_t *s, const fixture_t *fx, int si, int j)
{
    adse_agent_status st;
    const uint8_t how = u8(s), state = u8(s);
    int k, n_rej;
    memset(&st, 0, sizeof st);
    st.run_id = (how & 0xf0) == 0xa0 ? RUN + 1 : RUN;
    st.agent_id = (int8_t)((how & 0xf0) == 0xb0 ? j + 1 : j);
    st.state = (int8_t)(state < 160   ? ADSE_AGENT_STATUS_READY
                        : state < 200 ? ADSE_AGENT_STATUS_DONE
                        : state < 240 ? ADSE_AGENT_STATUS_MISMATCH
                                      : (int8_t)state);
    st.cfg_digest = (int64_t)(fx->digest[si][j] ^ ((how & 0xf0) == 0xc0 ? 1u + u16(s) : 0u));
    st.last_tick = W.tick + (int8_t)u8(s);
    n_rej = u8(s) % 4;
    for (k = 0; k < n_rej; ++k) st.rejected[u8(s) % HS_NODE_N_REJECT] = (int16_t)u16(s);
    return (size_t)adse_agent_status_encode(pay, 0, PKT_CAP, &st);
}

/* The channel of the next packet: ADSE_OUT_<i> or ADSE_STATUS_<i>, i in [0, n], or an odd name. */
static const char *channel(src_t *s, int *kind, int *idx)
{
    static const char *const odd[] = {"ADSE_OUT_",   "ADSE_OUT_-1",  "ADSE_OUT_00", "ADSE_STATUS_99999999999999999999",
                                      "ADSE_OUT_1x", "ADSE_STATUS_", "ADSE_IN_0",   ""};
    static char ch[32];
    const uint8_t c = u8(s);
    *idx = (c >> 2) % (W.n + 1);
    if ((c & 3) == 3) {
        const uint8_t o = u8(s);
        *kind = (o & 8) != 0 ? STATUS : OUTPUT;
        return odd[o % 8];
    }
    *kind = (c & 3) == 2 ? STATUS : OUTPUT;
    snprintf(ch, sizeof ch, "%s%d", *kind == STATUS ? "ADSE_STATUS_" : "ADSE_OUT_", *idx);
    return ch;
}

/* The LCM bytes inside an accepted packet. */
static const uint8_t *payload(const uint8_t *p, size_t len, int sign, size_t *plen)
{
    *plen = sign ? len - ADSE_AUTH_OVERHEAD : len;
    return sign ? p + ADSE_AUTH_HDR_SIZE : p;
}

/* An accepted reply on ADSE_OUT_<i>: out[i], st[i], status[i] are what the packet decodes to. */
static void check_accepted_output(int i, const uint8_t *p, size_t len, int sign)
{
    adse_agent_output_t e;
    adse_tick_output A, B;
    const char *why = "";
    size_t plen;
    const uint8_t *d = payload(p, len, sign, &plen);
    FUZZ_CHECK(adse_tick_output_decode(d, 0, (int)plen, &dec) == (int)plen, "accepted reply: it decodes");
    FUZZ_CHECK(dec.run_id == RUN && dec.agent_id == i && dec.tick == W.tick && dec.status >= 0,
               "accepted reply: this run's, its channel's agent, the tick in flight");
    FUZZ_CHECK(hs_output_from_lcm(&dec, W.n, &e, &why) == 0, "accepted reply: hs_output_from_lcm takes it");
    memset(&A, 0, sizeof A);
    memset(&B, 0, sizeof B);
    hs_output_to_lcm(&A, &wout[i]);
    hs_output_to_lcm(&B, &e);
    FUZZ_CHECK(adse_tick_output_encode(ea, 0, PKT_CAP, &A) == adse_tick_output_encode(eb, 0, PKT_CAP, &B) &&
                   memcmp(ea, eb, (size_t)adse_tick_output_encode(eb, 0, PKT_CAP, &B)) == 0,
               "accepted reply: out[i] is what the packet decodes to");
    FUZZ_CHECK(wstatus[i] == (adse_status_t)dec.status && wst[i].n_delivered == (unsigned long long)dec.rx_delivered &&
                   wst[i].n_rejected == (unsigned long long)dec.rx_rejected && wst[i].age_min_us == dec.rx_age_min_us &&
                   wst[i].age_max_us == dec.rx_age_max_us,
               "accepted reply: status[i] and st[i] are the packet's");
}

/* The contract of hs_lcm_on_output_packet for one packet (b: before it). */
static void check_output(const snap_t *b, const char *ch, const uint8_t *p, size_t len, int sign)
{
    const int which = one_more(W.rej, b->rej, HS_NODE_N_REJECT), i = hs_chan_index(ch, "ADSE_OUT_", W.n);
    int k, newly = -1;
    FUZZ_CHECK(which >= 0, "reply: at most one rejection counted (none as 'ok'), counts never go down");
    FUZZ_CHECK(W.n_dup_replies == b->dup || (which == 0 && W.n_dup_replies == b->dup + 1),
               "reply: a duplicate counted once, only when not rejected");
    for (k = 0; k < ADSE_MAX_AGENTS; ++k) {
        FUZZ_CHECK(!b->have[k] || W.have[k], "reply: have[] never goes from true to false");
        if (!b->have[k] && W.have[k]) {
            FUZZ_CHECK(newly < 0 && k == i && which == 0 && W.n_dup_replies == b->dup,
                       "reply: an accepted one sets have[] of its channel only, nothing counted");
            newly = k;
        }
        if (k != newly)
            FUZZ_CHECK(memcmp(&wout[k], &wout_b[k], sizeof wout[k]) == 0 &&
                           memcmp(&wst[k], &wst_b[k], sizeof wst[k]) == 0 && wstatus[k] == wstatus_b[k],
                       "reply: only an accepted one changes out[], st[], status[], and only its agent's");
    }
    if (i < 0) FUZZ_CHECK(which == 0 && W.n_dup_replies == b->dup, "reply on a channel not this run's: left alone");
    if (newly >= 0) check_accepted_output(newly, p, len, sign);
}

/* The contract of hs_lcm_on_status_packet for one packet (b: before it). */
static void check_status(const snap_t *b, const char *ch, const uint8_t *p, size_t len, int sign)
{
    const int which = one_more(W.rej, b->rej, HS_NODE_N_REJECT), i = hs_chan_index(ch, "ADSE_STATUS_", W.n);
    int k;
    FUZZ_CHECK(which >= 0, "status: at most one rejection counted (none as 'ok'), counts never go down");
    FUZZ_CHECK(memcmp(b->have, W.have, sizeof b->have) == 0 && b->dup == W.n_dup_replies &&
                   memcmp(wout, wout_b, sizeof wout) == 0,
               "status: no reply state changes");
    for (k = 0; k < ADSE_MAX_AGENTS; ++k)
        FUZZ_CHECK((!b->ready[k] || W.ready[k]) && (!b->done[k] || W.done[k]) && (!b->mismatch[k] || W.mismatch[k]),
                   "status: ready[], done[], mismatch[] never go from true to false");
    if (which > 0 || i < 0) {
        FUZZ_CHECK(memcmp(b->ready, W.ready, sizeof b->ready) == 0 && memcmp(b->done, W.done, sizeof b->done) == 0 &&
                       memcmp(b->mismatch, W.mismatch, sizeof b->mismatch) == 0 &&
                       memcmp(b->their_digest, W.their_digest, sizeof b->their_digest) == 0 &&
                       memcmp(b->agent_rej, W.agent_rej, sizeof b->agent_rej) == 0,
                   "status rejected or not this run's: nothing changes");
    } else {
        adse_agent_status st;
        size_t plen;
        const uint8_t *d = payload(p, len, sign, &plen);
        FUZZ_CHECK(adse_agent_status_decode(d, 0, (int)plen, &st) == (int)plen && st.run_id == RUN &&
                       st.agent_id == i && W.their_digest[i] == (uint64_t)st.cfg_digest,
                   "status accepted: it decodes, this run's, its channel's agent, its digest noted");
    }
}

static void world_trace(int k, const char *ch, int raw, size_t len, const snap_t *b)
{
    const int r = one_more(W.rej, b->rej, HS_NODE_N_REJECT);
    int i, taken = -1;
    for (i = 0; i < ADSE_MAX_AGENTS; ++i)
        if (W.have[i] && !b->have[i]) taken = i;
    fprintf(stderr, "world packet %d on '%s': %s %zu bytes -> %s%s\n", k, ch, raw ? "raw" : "structured", len,
            r > 0                                             ? "rejected "
            : taken >= 0                                      ? "reply taken"
            : W.n_dup_replies > b->dup                        ? "duplicate reply"
            : memcmp(b->ready, W.ready, sizeof b->ready) != 0 ? "status taken (ready)"
                                                              : "taken or left alone",
            r > 0 ? hs_reject_name(r) : "");
}

static void world_init(const fixture_t *fx, src_t *s, int si, int sign, int idle)
{
    const hs_scenario_t *sc = &fx->sc[si];
    int i;
    memset(&W, 0, sizeof W);
    memset(wout, 0, sizeof wout);
    memset(wst, 0, sizeof wst);
    memset(wstatus, 0, sizeof wstatus);
    W.n = sc->n_agents;
    W.run_id = RUN;
    W.norm_tol = (double)sc->params.bearing_norm_tol;
    W.tick_us = sc->tick_us;
    W.tick = u8(s) % 4;
    W.last_tick = W.tick - 1;
    for (i = 0; i < W.n; ++i) {
        W.digest[i] = fx->digest[si][i];
        W.t_in[i] = fx->reply[si][i].t_us;
    }
    if (!idle) {
        W.out = wout;
        W.st = wst;
        W.status = wstatus;
    }
    hs_auth_init_offline(&W.auth, sign ? fz_key : NULL, (uint16_t)((1u << W.n) - 1u));
    sealer_init(&z, W.auth.key_id);
}

void world_side(const fixture_t *fx, src_t *s, int si, int sign, int idle, int trace)
{
    snap_t b;
    int k;
    world_init(fx, s, si, sign, idle);
    for (k = 0; k < MAX_PKTS && s->n > 0; ++k) {
        int kind, i;
        const char *ch = channel(s, &kind, &i);
        const uint8_t body = u8(s);
        const int j = i % W.n, raw = body >= 224;
        size_t len = raw              ? take(s, pay, u16(s) % (PKT_CAP / 2))
                     : kind == STATUS ? make_status(s, fx, si, j)
                                      : make_output(s, fx, si, j);
        const uint8_t *p = pay;
        len = mutate(s, pay, len, PKT_CAP);
        if (sign) len = mutate(s, pkt, seal(s, &z, j, ch, pay, len, pkt), sizeof pkt), p = pkt;
        snap(&b);
        if (kind == STATUS)
            hs_lcm_on_status_packet(&W, ch, p, len);
        else
            hs_lcm_on_output_packet(&W, ch, p, len);
        if (trace) world_trace(k, ch, raw, len, &b);
        if (kind == STATUS)
            check_status(&b, ch, p, len, sign);
        else
            check_output(&b, ch, p, len, sign);
    }
}
