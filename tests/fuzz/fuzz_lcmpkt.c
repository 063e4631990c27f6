/*
 * fuzz_lcmpkt.c - libFuzzer target: the LCM packet handlers at both ends of
 * the transport, signed runs and unsigned ones.
 *
 * The first bytes choose the side (agent or world), signed or unsigned (a
 * fixed 16-byte team key), a built-in scenario (paper-1..4) and an agent;
 * the rest is a sequence of packets. Each packet is raw bytes or STRUCTURED:
 * a genuine LCM type (adse_tick_input to the agent; adse_tick_output or
 * adse_agent_status to the world) with the right run, id and tick unless the
 * bytes say otherwise and its fields from the bytes (small plausible values or
 * raw IEEE bits, as fuzz_agent.c); then optionally a few bytes mutated; on a
 * signed run sealed with the key, or left unsigned, signed with another key
 * or key id or sender or channel, or the previous packet replayed; then
 * optionally mutated again. Bytes that are all zero make genuine packets.
 *
 * Agent side: hs_node_input (host_sim/lcm/node.h), what adse_agent runs for
 * every packet on ADSE_IN_<id>. Contract: IGNORED, RESENT and REFUSED leave
 * the agent byte-for-byte unchanged and the expected tick too; IGNORED counts
 * exactly one rejection, REFUSED one rejected-input, RESENT the cached reply
 * and one resend; STEPPED advances the tick by one and its reply encodes to
 * an adse_tick_output of that tick that the world would take (converts,
 * validates, its own message at the input's time).
 *
 * World side: hs_lcm_on_output_packet / hs_lcm_on_status_packet
 * (host_sim/lcm/transport_int.h) on a world with a tick in flight (or none).
 * Contract: a rejected packet counts exactly one t->rej[] and changes nothing
 * else; an accepted reply sets have[i] of its channel only and out[i] is what
 * the packet decodes to (hs_output_from_lcm); counts never go down, have[],
 * ready[], done[], mismatch[] never go from true to false.
 *
 * No sanitizer report at either end. ADSE_FUZZ_TRACE=1 prints every packet.
 */
#include <string.h>

#include "adse/msg.h"
#include "fuzz.h"
#include "fuzz_lcmpkt.h"
#include "lcm_conv.h"
#include "adse_tick_input.h"

static fixture_t fx;
static hs_node_t node;
static adse_tick_input L;
static adse_tick_output reply, dec;
static uint8_t pay[PKT_CAP], pkt[PKT_CAP + ADSE_AUTH_OVERHEAD], enc[PKT_CAP];
static hs_auth_t nauth;
static sealer_t z;

/* The bearings of n's next input: usually to the neighbours it senses, unit. */
static void bearings(src_t *s, const hs_node_t *n, adse_agent_input_t *in)
{
    adse_id_t sensed[ADSE_MAX_NEIGHBORS];
    int k, ns = 0;
    for (k = 0; k < (int)n->agent.cfg.n_nbrs; ++k)
        if ((n->agent.cfg.nbr[k].flags & ADSE_NBR_SENSES) != 0u) sensed[ns++] = n->agent.cfg.nbr[k].id;
    in->has_frame = (u8(s) & 1) == 0;
    in->frame_t_us = in->t_us - (int64_t)u8(s) * 1000;
    in->n_bearings = u8(s) % (ADSE_MAX_NEIGHBORS + 2);
    for (k = 0; k < ADSE_MAX_NEIGHBORS && k < in->n_bearings; ++k) {
        const uint8_t who = u8(s);
        in->bearing[k].id = who < 224 && ns > 0 ? sensed[who % ns] : (uint8_t)(who % (ADSE_MAX_AGENTS + 1));
        in->bearing[k].beta = unit(s);
    }
}

/* One delivered wire message: a neighbour's genuine one a little old, one from the bytes, or raw bytes. */
static void rx_message(src_t *s, int si, const hs_node_t *n, int64_t t_us, uint8_t *w)
{
    const uint8_t how = u8(s);
    adse_msg_t m;
    memset(w, 0, ADSE_MSG_WIRE_SIZE);
    if (how < 128 && n->agent.cfg.n_nbrs > 0 &&
        adse_msg_decode(&m, fx.msg[si][n->agent.cfg.nbr[how % n->agent.cfg.n_nbrs].id], ADSE_MSG_WIRE_SIZE) ==
            ADSE_WIRE_OK) {
        m.t_us = t_us - (int64_t)u8(s) * 500;
        m.seq = (uint32_t)(t_us / 1000);
        (void)adse_msg_encode(w, ADSE_MSG_WIRE_SIZE, &m);
    } else if (how < 224) {
        message(s, &m, t_us);
        (void)adse_msg_encode(w, ADSE_MSG_WIRE_SIZE, &m);
    } else {
        take(s, w, ADSE_MSG_WIRE_SIZE);
    }
}

/* A structured tick input to n: the right run, id, next tick and time unless the bytes say otherwise. */
static int make_input(src_t *s, int si, int64_t t_last, uint8_t *out)
{
    static uint8_t rx[HS_RX_MAX][ADSE_MSG_WIRE_SIZE];
    uint16_t rx_len[HS_RX_MAX];
    const uint8_t how = u8(s), dt = u8(s);
    const int64_t tick_us = fx.sc[si].tick_us;
    adse_agent_input_t in;
    int64_t tick = node.next_tick;
    int k, n_rx;
    memset(&in, 0, sizeof in);
    if (how >= 192) tick += (how & 8) ? -1 - (int64_t)(how & 7) : 1 + (int64_t)(how & 7);
    in.t_us = dt < 224 ? t_last + tick_us : t_last + (int64_t)(int16_t)u16(s);
    if (node.next_tick == 0 && dt < 224) in.t_us = 0;
    in.u_b = vec(s);
    in.w = real(s);
    bearings(s, &node, &in);
    n_rx = u8(s) % (HS_RX_MAX + 2);
    for (k = 0; k < n_rx && k < HS_RX_MAX; ++k) {
        rx_message(s, si, &node, in.t_us, rx[k]);
        rx_len[k] = ADSE_MSG_WIRE_SIZE;
    }
    hs_input_to_lcm(&L, (how & 0xf0) == 0xa0 ? RUN + 1 : RUN, (how & 0xf0) == 0xb0 ? node.id + 1 : node.id, tick, &in,
                    (const uint8_t(*)[ADSE_MSG_WIRE_SIZE])rx, rx_len, n_rx < HS_RX_MAX ? n_rx : HS_RX_MAX);
    L.n_rx = (int8_t)n_rx;
    return adse_tick_input_encode(out, 0, PKT_CAP, &L);
}

/* The reply of a STEPPED node: an adse_tick_output of that tick, one the world takes. */
static void check_stepped_reply(const hs_node_t *n, int64_t tick, int64_t t_us)
{
    adse_agent_output_t o;
    const char *why = "";
    const int len = adse_tick_output_encode(enc, 0, PKT_CAP, &reply);
    FUZZ_CHECK(len > 0 &&
                   hs_lcm_check(enc, (size_t)len, __adse_tick_output_get_hash(), HS_LCM_SIZE(adse_tick_output)) == 0,
               "stepped: the reply encodes to one whole adse_tick_output");
    FUZZ_CHECK(adse_tick_output_decode(enc, 0, len, &dec) == len, "stepped: the reply decodes");
    FUZZ_CHECK(dec.tick == tick && dec.t_us == t_us && dec.run_id == RUN && dec.agent_id == n->id && dec.status >= 0,
               "stepped: the reply is of that tick, run and agent, status not negative");
    FUZZ_CHECK(hs_output_from_lcm(&dec, n->n_agents, &o, &why) == 0, "stepped: the reply converts (finite, ids)");
    FUZZ_CHECK(adse_msg_validate(&o.msg, n->n_agents, n->prm.bearing_norm_tol) == ADSE_OK && o.msg.sender == n->id &&
                   o.msg.t_us == t_us,
               "stepped: its message validates, is its own, at the input's time");
}

/* Two replies encode to the same bytes (their padding aside). */
static int same_encoding(const adse_tick_output *a, const adse_tick_output *b)
{
    static uint8_t eb[PKT_CAP];
    const int la = adse_tick_output_encode(enc, 0, PKT_CAP, a), lb = adse_tick_output_encode(eb, 0, PKT_CAP, b);
    return la > 0 && la == lb && memcmp(enc, eb, (size_t)la) == 0;
}

/* hs_node_input's contract for one packet (b: the node before it). */
static void check_node(const hs_node_t *n, const hs_node_t *b, hs_node_result_t r, int64_t t_us)
{
    const int which = one_more(n->rej, b->rej, HS_NODE_N_REJECT);
    if (r != HS_NODE_STEPPED) {
        FUZZ_CHECK(memcmp(&n->agent, &b->agent, sizeof b->agent) == 0,
                   "not stepped: the agent byte-for-byte unchanged");
        FUZZ_CHECK(n->next_tick == b->next_tick, "not stepped: the expected tick unchanged");
    }
    switch (r) {
    case HS_NODE_IGNORED:
        FUZZ_CHECK(which > 0 && which != HS_REJ_INPUT && n->n_resent == b->n_resent,
                   "ignored: exactly one rejection counted");
        break;
    case HS_NODE_RESENT:
        FUZZ_CHECK(which == 0 && b->have_reply && n->n_resent == b->n_resent + 1, "resent: one resend counted");
        FUZZ_CHECK(same_encoding(&reply, &b->reply), "resent: the cached reply");
        break;
    case HS_NODE_REFUSED:
        FUZZ_CHECK(which == HS_REJ_INPUT && n->n_resent == b->n_resent && reply.status < 0 &&
                       reply.tick == b->next_tick,
                   "refused: one rejected-input counted, the reply carries the status");
        break;
    case HS_NODE_STEPPED:
        FUZZ_CHECK(which == 0 && n->n_resent == b->n_resent && n->next_tick == b->next_tick + 1,
                   "stepped: the tick advances by one, nothing counted");
        check_stepped_reply(n, b->next_tick, t_us);
        break;
    default: FUZZ_CHECK(0, "a known result");
    }
}

static void agent_side(src_t *s, int si, int id, int sign, int trace)
{
    static hs_node_t b;
    int64_t t_last = 0;
    char err[256];
    int k;
    FUZZ_CHECK(hs_node_init(&node, &fx.sc[si], id, RUN, err, sizeof err) == 0, "a built-in agent's node initialises");
    hs_auth_init_offline(&nauth, sign ? fz_key : NULL, (uint16_t)(1u << HS_AUTH_WORLD));
    node.auth = &nauth;
    sealer_init(&z, nauth.key_id);
    for (k = 0; k < MAX_PKTS && s->n > 0; ++k) {
        const uint8_t kind = u8(s);
        size_t len = kind >= 224 ? take(s, pay, u16(s) % (PKT_CAP / 2)) : (size_t)make_input(s, si, t_last, pay);
        const uint8_t *p = pay;
        hs_node_result_t r;
        len = mutate(s, pay, len, PKT_CAP);
        if (sign) len = mutate(s, pkt, seal(s, &z, HS_AUTH_WORLD, node.in_ch, pay, len, pkt), sizeof pkt), p = pkt;
        memcpy(&b, &node, sizeof node);
        r = hs_node_input(&node, p, len, &reply);
        if (trace)
            fprintf(stderr, "agent %d packet %d: %s %zu bytes -> %s (next tick %lld, messages %d delivered)\n", id, k,
                    kind >= 224 ? "raw" : "input", len, node_result_name(r, node.rej, b.rej), (long long)node.next_tick,
                    r == HS_NODE_STEPPED ? (int)reply.rx_delivered : 0);
        check_node(&node, &b, r, node.in.t_us);
        if (r == HS_NODE_STEPPED) t_last = node.in.t_us;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    src_t s = {data, size};
    const uint8_t side = u8(&s);
    const int trace = getenv("ADSE_FUZZ_TRACE") != NULL;
    int si, id;
    if (!fx.loaded) fixture_load(&fx);
    si = u8(&s) % 4;
    id = u8(&s) % fx.sc[si].n_agents;
    if ((side & 1) == 0)
        agent_side(&s, si, id, (side & 2) != 0, trace);
    else
        world_side(&fx, &s, si, (side & 2) != 0, (side & 4) != 0, trace);
    return 0;
}
