/*
 * loop.c - the fixed-rate adse loop. Contract in loop.h, HAL in adse_hal.h.
 *
 * Why the shape: adse_agent_input_t carries up to ADSE_MAX_NEIGHBORS whole
 * messages (about 1.6 KiB) and the agent state is several KiB, so every big
 * object lives in the single static instance below and the tick's own stack
 * stays a few hundred bytes.
 */
#include "loop.h"

#include <string.h>
#include "adse_frame.h"
#include "adse_hal.h"
#include "adse_msg_lcm.h"
#include "adse_sensor.h"

#if ADSE_LOOP_AUTH
static const char radio_ad[] = ADSE_LOOP_RADIO_AD;
#define RADIO_AD_LEN (sizeof radio_ad - 1u)
#define FRAME_CAP (ADSE_MSG_WIRE_SIZE + ADSE_AUTH_OVERHEAD)
#else
#define FRAME_CAP ADSE_MSG_WIRE_SIZE
#endif
#if ADSE_LOOP_FRAME_MTU > 0 && (ADSE_LOOP_FRAME_MTU < ADSE_FRAME_HEADER + ADSE_FRAME_BEARING + 17 * ADSE_LOOP_AUTH ||  \
                                ADSE_LOOP_FRAME_MTU > FRAME_CAP)
#error                                                                                                                 \
    "ADSE_LOOP_FRAME_MTU must hold a frame's header, state and one bearing (and the signing envelope's 17 B), and fit the buffers"
#endif

typedef struct {
    adse_params_t prm;
    adse_agent_t agent;
    adse_agent_input_t in;
    adse_agent_output_t out;
    adse_msg_t rx_msg;
    adse_hal_state_t st;
    adse_hal_frame_t frame;
    uint8_t rx_buf[FRAME_CAP + 1]; /* one spare byte: a longer frame is detected, not truncated */
    uint8_t tx_buf[FRAME_CAP];
#if ADSE_LOOP_FRAME_MTU > 0
    adse_frame_tx_t tx; /* the frame scheduler (ADSE_LOOP_FRAME_MTU) */
#endif
    uint32_t hal_frames_dropped;
    adse_loop_counters_t cnt;
    adse_loop_report_t rep;
    bool ready;
#if ADSE_LOOP_AUTH
    bool signing;
    uint64_t seq_end; /* the first sequence of the next boot session: never signed in this one */
    adse_auth_signer_t sg;
    adse_auth_verifier_t ver;
#endif
} loop_t;

static loop_t L;

#if ADSE_LOOP_AUTH
/*
 * Signing on when the board holds a team key (adse_hal.h): a signer as
 * cfg->id, a verifier that knows the configured neighbours. A key without a
 * boot session is refused (ADSE_E_STATE): restarting at sequence 1 would make
 * every neighbour reject this board as a replay until it passed its old
 * sequence, and running unsigned on a keyed team would be dropped anyway.
 * The envelope's sender is one byte with a replay window per sender id
 * (codec/auth/adse_auth.h): a keyed team's ids, ours and the neighbours',
 * must be below ADSE_AUTH_MAX_SENDERS (16), else ADSE_E_PARAM. Unsigned
 * teams take any 16-bit id.
 */
static bool ids_fit_envelope(const adse_agent_config_t *cfg)
{
    int k;
    for (k = 0; k < cfg->n_nbrs; ++k)
        if (cfg->nbr[k].id >= ADSE_AUTH_MAX_SENDERS) return false;
    return cfg->id < ADSE_AUTH_MAX_SENDERS;
}

static adse_status_t auth_init(const adse_agent_config_t *cfg)
{
    uint8_t key[ADSE_AUTH_KEY_SIZE];
    uint16_t known = 0;
    uint32_t session = 0;
    int k;
    if (!adse_hal_team_key(key)) return ADSE_OK; /* no key: unsigned, as before */
    if (!adse_hal_boot_session(&session) || session == 0u || session > ADSE_HAL_SESSION_MAX) {
        memset(key, 0, sizeof key);
        return ADSE_E_STATE;
    }
    if (!ids_fit_envelope(cfg)) {
        memset(key, 0, sizeof key);
        return ADSE_E_PARAM;
    }
    for (k = 0; k < cfg->n_nbrs; ++k) known = (uint16_t)(known | (1u << cfg->nbr[k].id));
    L.seq_end = ((uint64_t)session + 1u) << ADSE_HAL_SESSION_SHIFT;
    L.signing = adse_auth_signer_init(&L.sg, key, 0, (uint8_t)cfg->id, (uint64_t)session << ADSE_HAL_SESSION_SHIFT) ==
                    ADSE_AUTH_OK &&
                adse_auth_verifier_init(&L.ver, key, 0, known, 0) == ADSE_AUTH_OK;
    memset(key, 0, sizeof key);
    return L.signing ? ADSE_OK : ADSE_E_PARAM;
}

/* Verify rx_buf[0..*n): 0 with *p, *n the payload, or -1 (the rejection counted by reason). */
static int auth_open(const uint8_t **p, size_t *n)
{
    if (!L.signing) return 0;
    switch (adse_auth_verify(&L.ver, radio_ad, RADIO_AD_LEN, L.rx_buf, *n, p, n, NULL)) {
    case ADSE_AUTH_OK: return 0;
    case ADSE_AUTH_E_UNSIGNED: L.cnt.n_rx_unsigned++; break;
    case ADSE_AUTH_E_TAG: L.cnt.n_rx_bad_tag++; break;
    case ADSE_AUTH_E_REPLAY: L.cnt.n_rx_replayed++; break;
    default: L.cnt.n_rx_unknown++; break; /* unknown key id or sender */
    }
    return -1;
}

/* The encoded message or frame (enc bytes, < 0: failed) in tx_buf, signed when signing: the frame's length, or 0. */
static size_t auth_seal(int enc)
{
    size_t n = 0;
    if (enc <= 0) return 0;
    if (!L.signing) return (size_t)enc;
    if (L.sg.seq + 1u >= L.seq_end) return 0; /* this session's sequences are used up: reboot */
    if (adse_auth_sign(&L.sg, radio_ad, RADIO_AD_LEN, L.tx_buf + ADSE_AUTH_HDR_SIZE, (size_t)enc, L.tx_buf,
                       sizeof L.tx_buf, &n) != ADSE_AUTH_OK)
        return 0;
    return n;
}
#define TX_PAYLOAD (L.signing ? L.tx_buf + ADSE_AUTH_HDR_SIZE : L.tx_buf)
#define SIGNING L.signing
#define SENDER_OK(m, p) (!L.signing || (m)->sender == L.rx_buf[2]) /* the envelope's sender byte */
#else
static adse_status_t auth_init(const adse_agent_config_t *cfg)
{
    (void)cfg;
    return ADSE_OK;
}
static int auth_open(const uint8_t **p, size_t *n)
{
    (void)p;
    (void)n;
    return 0;
}
static size_t auth_seal(int enc) { return enc > 0 ? (size_t)enc : 0u; }
#define TX_PAYLOAD L.tx_buf
#define SIGNING false
#define SENDER_OK(m, p) true
#endif

adse_status_t adse_loop_init(const adse_params_t *prm, const adse_agent_config_t *cfg)
{
    adse_status_t s;
    memset(&L, 0, sizeof L);
    if (prm == NULL || cfg == NULL) return ADSE_E_PARAM;
    L.prm = *prm;
    s = adse_agent_init(&L.agent, &L.prm, cfg);
    if (s == ADSE_OK) s = auth_init(cfg);
#if ADSE_LOOP_FRAME_MTU > 0
    adse_frame_tx_init(&L.tx, adse_agent_cons_channels(&L.prm));
#endif
    L.ready = (s == ADSE_OK);
    L.rep.status = ADSE_E_STATE;
    L.rep.out = &L.out;
    return s;
}

/* A whole message (by its length) or a frame, its time unwrapped against the sender's held one. */
static int decode(adse_msg_t *m, const uint8_t *p, size_t n)
{
    int32_t from;
    if (n == ADSE_MSG_WIRE_SIZE) return adse_msg_decode(m, p, n) == ADSE_WIRE_OK ? 0 : -1;
    from = adse_frame_sender(p, n);
    if (from < 0 || from > UINT8_MAX) return -1;
    return adse_frame_decode(m, p, n, adse_agent_held_t_us(&L.agent, (uint8_t)from)) == ADSE_FRAME_OK ? 0 : -1;
}

/* The tick's broadcast: the whole message, or its next frame (ADSE_LOOP_FRAME_MTU). */
static int encode(void)
{
#if ADSE_LOOP_FRAME_MTU > 0
    const size_t mtu = (size_t)ADSE_LOOP_FRAME_MTU - (SIGNING ? (size_t)ADSE_AUTH_OVERHEAD : 0u);
    return adse_frame_encode(&L.tx, TX_PAYLOAD, mtu, &L.out.msg);
#else
    return adse_msg_encode(TX_PAYLOAD, ADSE_MSG_WIRE_SIZE, &L.out.msg);
#endif
}

/*
 * Decode, screen and de-duplicate every frame waiting in the radio. A frame is
 * decoded straight into the next free slot of the step's input (no copy of the
 * ~300 B message per frame); only when every slot is taken (then the frame can
 * only supersede one: adse_agent_offer_msg) does it go to the scratch L.rx_msg.
 */
static void receive(int64_t now_us)
{
    int k;
    L.in.n_msgs = 0;
    for (k = 0; k < ADSE_LOOP_MAX_RX; ++k) {
        const int got = adse_hal_radio_recv(L.rx_buf, sizeof L.rx_buf);
        adse_msg_t *m = L.in.n_msgs < ADSE_MAX_NEIGHBORS ? &L.in.msg[L.in.n_msgs] : &L.rx_msg;
        const uint8_t *p = L.rx_buf;
        size_t n = got > 0 ? (size_t)got : 0u;
        adse_status_t st;
        if (got == 0) break;
        L.cnt.n_rx++;
        if (got > 0 && auth_open(&p, &n) != 0) continue;
        if (got < 0 || !(n == ADSE_MSG_WIRE_SIZE || (n >= ADSE_FRAME_HEADER && n <= ADSE_FRAME_MAX))) {
            L.cnt.n_rx_size++;
            continue;
        }
        if (decode(m, p, n) != 0) {
            L.cnt.n_rx_decode++;
            continue;
        }
        if (!SENDER_OK(m, p)) { /* a team member signing as one id and speaking as another */
            L.cnt.n_rx_unknown++;
            continue;
        }
        /* lib's intake rule: one message per sender, the newest */
        st = adse_agent_offer_msg(&L.agent, &L.prm, &L.in, m, now_us);
        if (st == ADSE_E_DUPLICATE)
            L.cnt.n_rx_superseded++;
        else if (st != ADSE_OK)
            L.cnt.n_rx_invalid++;
    }
}

/* The new camera frame de-rotated into the step's input, or no frame (none arrived, or refused). */
static void camera(void)
{
    if (adse_hal_camera_poll(&L.frame, &L.hal_frames_dropped)) {
        L.cnt.n_frames_dropped = L.hal_frames_dropped;
        if (adse_sensor_frame_to_input(&L.in, &L.frame) == ADSE_SENSOR_OK) return;
        L.cnt.n_frame_bad++;
    }
    L.in.has_frame = false;
    L.in.n_bearings = 0;
}

static void command(const float u[3], float w)
{
    L.rep.u_cmd_y[0] = u[0];
    L.rep.u_cmd_y[1] = u[1];
    L.rep.u_cmd_y[2] = u[2];
    L.rep.w_cmd = w;
    adse_hal_setpoint(L.rep.u_cmd_y, w);
}

adse_status_t adse_loop_tick(void)
{
    static const float hover[3] = {0.0f, 0.0f, 0.0f};
    const int64_t now_us = adse_hal_time_us();
    adse_status_t s;
    size_t n_tx;
    float u[3];

    L.cnt.n_ticks++;
    L.rep.t_us = now_us;
    if (!L.ready) {
        L.rep.status = ADSE_E_STATE;
        command(hover, 0.0f);
        return ADSE_E_STATE;
    }
    receive(now_us);
    camera();
    if (!adse_hal_state_read(&L.st) || adse_sensor_state_to_input(&L.in, &L.st) != ADSE_SENSOR_OK) {
        L.cnt.n_state_invalid++;
        L.rep.status = ADSE_E_STATE;
        command(hover, 0.0f);
        return ADSE_E_STATE;
    }
    L.in.t_us = now_us;

    s = adse_agent_step(&L.agent, &L.prm, &L.in, &L.out);
    L.rep.status = s;
    if (s < 0) {
        /* Rejected input: the agent is unchanged and *out unspecified. Hover, send nothing. */
        L.cnt.n_steps_rejected++;
        command(hover, 0.0f);
        return s;
    }
    if (s == ADSE_OK)
        L.cnt.n_steps_ok++;
    else
        L.cnt.n_steps_warn++;
    u[0] = (float)L.out.u_cmd_b.x;
    u[1] = (float)L.out.u_cmd_b.y;
    u[2] = (float)L.out.u_cmd_b.z;
    command(u, (float)L.out.w_cmd);
    if (!L.out.send) return s; /* not a broadcast tick (adse/agent.h, 'Broadcast') */
    n_tx = auth_seal(encode());
    if (n_tx == 0 || adse_hal_radio_send(L.tx_buf, n_tx) != 0) L.cnt.n_tx_fail++;
    return s;
}

const adse_loop_report_t *adse_loop_report(void) { return &L.rep; }
const adse_loop_counters_t *adse_loop_counters(void) { return &L.cnt; }
const adse_agent_t *adse_loop_agent(void) { return &L.agent; }
#if ADSE_LOOP_AUTH
bool adse_loop_signing(void) { return L.signing; }
#else
bool adse_loop_signing(void) { return false; }
#endif
