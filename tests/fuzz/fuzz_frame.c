/*
 * fuzz_frame.c - libFuzzer target: a radio frame off the air (codec/frame
 * adse_frame_decode) with an arbitrary held time, and its validation.
 * Input: 8 bytes of the reference time (little-endian int64), then the frame.
 * Contract: any bytes decode or are refused without a sanitizer report; a
 * refusal leaves *m byte-for-byte untouched; a decoded message says what it
 * does not carry (zeroed slots and channels), keeps t32 as its time's low 32
 * bits, and validation is pure. A decoded message that validates encodes
 * again (MTU 255, a scheduler of the channels it carries) to a frame of the
 * same length that carries everything (bit 6 set), whose header, state,
 * channels, bearing ids and chi_hat are byte-identical (decoded values are on
 * the grid: psi, the halves, the floats re-encode exactly) and which decodes
 * to the same message: the same bearings (the octahedral choice is idempotent)
 * and the rates within 2^-11 (the tangent components are re-projected and
 * rounded again, so their bytes may move by an ulp).
 */
#include <math.h>
#include <string.h>

#include "adse/msg.h"
#include "adse_frame.h"
#include "fuzz.h"

static int64_t le_i64(const uint8_t *p)
{
    uint64_t u = 0;
    int i;
    for (i = 7; i >= 0; --i) u = (u << 8) | p[i];
    return (int64_t)u;
}

/* What a decoded message must look like whatever the bytes were. */
static void check_shape(const adse_msg_t *m, const uint8_t *f, size_t n)
{
    static const adse_consensus_t zero_c;
    int k, c;
    FUZZ_CHECK(m->n_bearings <= ADSE_MAX_NEIGHBORS && ((uint32_t)m->flags & ~(uint32_t)ADSE_MSG_PARTIAL) == 0u,
               "counts and flags");
    FUZZ_CHECK(((uint32_t)m->cons_absent & ~(uint32_t)ADSE_FRAME_ALL_CHANNELS) == 0u,
               "cons_absent names channels only");
    FUZZ_CHECK(adse_frame_sender(f, n) == (int32_t)m->sender, "adse_frame_sender agrees");
    FUZZ_CHECK(((uint64_t)m->t_us & 0xFFFFFFFFu) ==
                   ((uint32_t)f[6] | (uint32_t)f[7] << 8 | (uint32_t)f[8] << 16 | (uint32_t)f[9] << 24),
               "the unwrapped time keeps t32");
    for (k = m->n_bearings; k < ADSE_MAX_NEIGHBORS; ++k)
        FUZZ_CHECK(m->bearing_id[k] == 0u && m->chi_hat[k] == 0 && m->bearing[k].x == 0 && m->bearing_rate[k].y == 0,
                   "bearing slots beyond n_bearings are zero");
    for (k = 0; k < m->n_bearings; ++k)
        FUZZ_CHECK(fabs((double)adse_v3_norm(m->bearing[k]) - 1.0) <= 1e-6, "a decoded bearing is unit");
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c)
        if ((m->cons_absent >> c) & 1u)
            FUZZ_CHECK(memcmp(&m->cons[c], &zero_c, sizeof zero_c) == 0, "an absent channel is zero");
}

/* m2 (the re-encoded frame decoded) against m. */
static void check_again(const adse_msg_t *m, const adse_msg_t *m2)
{
    int k;
    FUZZ_CHECK(m2->sender == m->sender && m2->seq == m->seq && m2->n_bearings == m->n_bearings, "ids and counts");
    FUZZ_CHECK(m->t_us <= 0 || m2->t_us == m->t_us, "the time, held");
    FUZZ_CHECK(memcmp(&m2->pose, &m->pose, sizeof m->pose) == 0 && memcmp(&m2->u_b, &m->u_b, sizeof m->u_b) == 0 &&
                   memcmp(&m2->w, &m->w, sizeof m->w) == 0 && memcmp(&m2->p_dot, &m->p_dot, sizeof m->p_dot) == 0 &&
                   memcmp(&m2->cons, &m->cons, sizeof m->cons) == 0,
               "pose, velocity and consensus states exactly");
    FUZZ_CHECK(m2->cons_absent == m->cons_absent && m2->flags == 0u, "the same channels, all bearings");
    for (k = 0; k < m->n_bearings; ++k) {
        const adse_vec3_t d = adse_v3_sub(m2->bearing_rate[k], m->bearing_rate[k]);
        const double rn = (double)adse_v3_norm(m->bearing_rate[k]);
        FUZZ_CHECK(m2->bearing_id[k] == m->bearing_id[k] &&
                       memcmp(&m2->chi_hat[k], &m->chi_hat[k], sizeof m->chi_hat[k]) == 0,
                   "bearing ids and chi_hat exactly");
        FUZZ_CHECK(m2->bearing[k].x == m->bearing[k].x && m2->bearing[k].y == m->bearing[k].y &&
                       m2->bearing[k].z == m->bearing[k].z,
                   "the same bearing (the octahedral choice is idempotent)");
        FUZZ_CHECK((double)adse_v3_norm(d) <= rn * (1.0 / 2048.0 + 1e-6) + 1.0 / 16777216.0,
                   "the bearing rate within 2^-11");
    }
}

/* The re-encoded frame e against the input frame f (n bytes). */
static void check_bytes(const uint8_t *e, const uint8_t *f, int n_chan, int n_b)
{
    const size_t items = (size_t)ADSE_FRAME_HEADER + (size_t)ADSE_FRAME_CHAN * (size_t)n_chan;
    int k;
    FUZZ_CHECK(e[0] == f[0] && e[1] == (uint8_t)(f[1] | 0x40u), "version, counts, channels; bit 6 set");
    FUZZ_CHECK(memcmp(e + 2, f + 2, items - 2u) == 0, "header, state and channels byte-identical");
    for (k = 0; k < n_b; ++k) {
        const size_t o = items + (size_t)ADSE_FRAME_BEARING * (size_t)k;
        FUZZ_CHECK(memcmp(e + o, f + o, 2) == 0 && memcmp(e + o + 10, f + o + 10, 2) == 0,
                   "bearing id and chi_hat byte-identical");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t enc[255];
    adse_msg_t m, m2, before;
    adse_frame_tx_t tx;
    const uint8_t *f;
    int64_t ref;
    size_t n;
    int len, k;
    adse_status_t st;
    if (size < 8u) return 0;
    ref = le_i64(data);
    f = data + 8;
    n = size - 8u;
    memset(&m, 0x5A, sizeof m);
    before = m;
    if (adse_frame_decode(&m, f, n, ref) != ADSE_FRAME_OK) {
        FUZZ_CHECK(memcmp(&m, &before, sizeof m) == 0, "a refused frame leaves *m untouched");
        return 0;
    }
    check_shape(&m, f, n);
    st = adse_msg_validate(&m, ADSE_MAX_AGENTS, (adse_real_t)1e-3);
    for (k = 0; k < 2; ++k)
        FUZZ_CHECK(adse_msg_validate(&m, ADSE_MAX_AGENTS, (adse_real_t)1e-3) == st, "validation is pure");
    FUZZ_CHECK(st <= 0, "validation returns OK or an error");
    if (st != ADSE_OK) return 0;
    adse_frame_tx_init(&tx, (uint8_t)~m.cons_absent);
    len = adse_frame_encode(&tx, enc, sizeof enc, &m);
    FUZZ_CHECK(len == (int)n, "a valid decoded message encodes to a frame of the same length");
    check_bytes(enc, f, ADSE_CONS_CHANNELS - __builtin_popcount(m.cons_absent), m.n_bearings);
    FUZZ_CHECK(adse_frame_decode(&m2, enc, (size_t)len, m.t_us) == ADSE_FRAME_OK, "the re-encoded frame decodes");
    check_again(&m, &m2);
    return 0;
}
