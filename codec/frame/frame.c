/*
 * frame.c - adse_msg_t <-> radio frames (adse_frame.h): explicit little-endian
 * packing, IEEE binary16 by hand, the octahedral bearing and the scheduler.
 *
 * Every value is checked before *tx moves, so a refused message leaves the
 * scheduler byte-for-byte unchanged (buf then holds a partial frame). Only the
 * items a frame carries are checked: an item that does not fit this frame is
 * refused by the frame that carries it.
 */
#include "adse_frame.h"

#include <float.h>
#include <string.h>

#define NEVER INT64_MIN
#define PSI_SCALE 10430.378350470453f   /* 32768 / pi */
#define PSI_STEP 9.587379924285257e-05f /* pi / 32768 */
#define PSI_MAX_RAD 1.0e5f              /* |psi| below this wraps (mod 2 pi, in steps); beyond: E_FIELD */
#define OCT_SCALE ADSE_R(32767.0)
#define F16_LIMIT ADSE_R(65520.0) /* the first magnitude that rounds beyond the largest half (65504) */
#define N_CAND (ADSE_CONS_CHANNELS + ADSE_MAX_NEIGHBORS)
#define BYTE1_ALL 0x40u  /* byte 1 bit 6: the bearings are all the sender's */
#define BYTE1_RSVD 0x80u /* byte 1 bit 7: reserved, 0 */
#define CHAN_BITS 0x3Fu  /* byte 1 bits 0..5 */

/* ---------------------------------------------------------------- bytes */
static void put_u16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
}
static void put_u32(uint8_t *p, uint32_t v)
{
    put_u16(p, v & 0xFFFFu);
    put_u16(p + 2, v >> 16);
}
static uint32_t get_u16(const uint8_t *p) { return (uint32_t)p[0] | ((uint32_t)p[1] << 8); }
static uint32_t get_u32(const uint8_t *p) { return get_u16(p) | (get_u16(p + 2) << 16); }
static int32_t get_i16(const uint8_t *p)
{
    const uint32_t u = get_u16(p);
    return u >= 0x8000u ? (int32_t)u - 65536 : (int32_t)u;
}
static void put_i16(uint8_t *p, int32_t v) { put_u16(p, (uint32_t)v & 0xFFFFu); }

static uint32_t f32_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}
static float f32_from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* A finite value as binary32 (the double build: also within float's range). */
static int put_f32(uint8_t *p, adse_real_t v)
{
    if (!(ADSE_FABS(v) <= (adse_real_t)FLT_MAX)) return -1;
    put_u32(p, f32_bits((float)v));
    return 0;
}
static adse_real_t get_f32(const uint8_t *p) { return (adse_real_t)f32_from_bits(get_u32(p)); }

/* ---------------------------------------------------------------- binary16 */
/*
 * float -> binary16, round to nearest, ties to even. Returns -1 for a
 * non-finite value or one that rounds beyond 65504. Normal halves: the 23-bit
 * mantissa rounded to 10 bits (a carry into the exponent is the right
 * result). Below 2^-14: the value in units of 2^-24, the implicit bit
 * included, rounded the same way (a carry to 0x400 is the smallest normal).
 */
static int f16_from_float(float f, uint16_t *out)
{
    const uint32_t x = f32_bits(f), sign = (x >> 16) & 0x8000u, ax = x & 0x7FFFFFFFu;
    uint32_t h, rem, half, shift, m;
    if (ax >= 0x7F800000u) return -1;
    if (ax >= 0x38800000u) { /* >= 2^-14 */
        h = (((ax >> 23) - 112u) << 10) | ((ax >> 13) & 0x3FFu);
        rem = ax & 0x1FFFu;
        half = 0x1000u;
    } else if (ax < 0x33000000u) { /* < 2^-25: 0 (2^-25 itself, a tie, too: below) */
        h = 0u;
        rem = 0u;
        half = 1u;
    } else {
        m = (ax & 0x7FFFFFu) | 0x800000u;
        shift = 126u - (ax >> 23); /* 14 .. 24 */
        h = m >> shift;
        rem = m & ((1u << shift) - 1u);
        half = 1u << (shift - 1u);
    }
    if (rem > half || (rem == half && (h & 1u) != 0u)) ++h;
    if (h >= 0x7C00u) return -1;
    *out = (uint16_t)(sign | h);
    return 0;
}

/* binary16 -> float, exact (inf and NaN too: a hostile frame's bits stay what they are). */
static float f16_to_float(uint32_t h)
{
    const uint32_t sign = (h & 0x8000u) << 16, e = (h >> 10) & 0x1Fu;
    uint32_t m = h & 0x3FFu, fe = 113u;
    if (e == 0x1Fu) return f32_from_bits(sign | 0x7F800000u | (m << 13));
    if (e != 0u) return f32_from_bits(sign | ((e + 112u) << 23) | (m << 13));
    if (m == 0u) return f32_from_bits(sign);
    while ((m & 0x400u) == 0u) { /* subnormal: normalise */
        m <<= 1;
        --fe;
    }
    return f32_from_bits(sign | (fe << 23) | ((m & 0x3FFu) << 13));
}

static int put_f16(uint8_t *p, adse_real_t v)
{
    uint16_t h;
    if (!(ADSE_FABS(v) < F16_LIMIT)) return -1; /* also keeps the double -> float cast in range */
    if (f16_from_float((float)v, &h) != 0) return -1;
    put_u16(p, h);
    return 0;
}
static adse_real_t get_f16(const uint8_t *p) { return (adse_real_t)f16_to_float(get_u16(p)); }

/* ---------------------------------------------------------------- psi */
/* q = psi * 32768 / pi rounded to nearest (ties to even), modulo 2^16 (2 pi). */
static int put_psi(uint8_t *p, adse_real_t psi)
{
    float x, fr;
    int32_t q;
    if (!(ADSE_FABS(psi) < (adse_real_t)PSI_MAX_RAD)) return -1;
    x = (float)psi * PSI_SCALE;
    q = (int32_t)x; /* toward zero; x - q is exact */
    fr = x - (float)q;
    if (fr > 0.5f || (fr == 0.5f && ((uint32_t)q & 1u) != 0u)) ++q;
    if (fr < -0.5f || (fr == -0.5f && ((uint32_t)q & 1u) != 0u)) --q;
    put_i16(p, q);
    return 0;
}
static adse_real_t get_psi(const uint8_t *p) { return (adse_real_t)((float)get_i16(p) * PSI_STEP); }

/* ---------------------------------------------------------------- the bearing */
static adse_real_t sgn(adse_real_t a) { return a < ADSE_R(0.0) ? ADSE_R(-1.0) : ADSE_R(1.0); } /* sign(0) = +1 */

/* (x, y) on the octahedron's square; the lower hemisphere folded out to the corners. */
static void oct_fold(adse_real_t *x, adse_real_t *y)
{
    const adse_real_t fx = (ADSE_R(1.0) - ADSE_FABS(*y)) * sgn(*x);
    *y = (ADSE_R(1.0) - ADSE_FABS(*x)) * sgn(*y);
    *x = fx;
}

/*
 * The unit vector of grid point (qx, qy): the decoder's bearing (never zero:
 * |x|+|y|+|z| >= 1). -32768, no grid point (the scale is 32767), is read as
 * -32767: every decoded bearing is one the encoder can choose, so a decoded
 * message encodes to the same bearings.
 */
static adse_vec3_t oct_decode(int32_t qx, int32_t qy)
{
    adse_real_t x = (adse_real_t)(qx < -32767 ? -32767 : qx) / OCT_SCALE;
    adse_real_t y = (adse_real_t)(qy < -32767 ? -32767 : qy) / OCT_SCALE;
    const adse_real_t z = ADSE_R(1.0) - ADSE_FABS(x) - ADSE_FABS(y);
    adse_vec3_t v;
    if (z < ADSE_R(0.0)) oct_fold(&x, &y);
    v = adse_v3(x, y, z);
    (void)adse_v3_normalize(&v, v, ADSE_R(0.0));
    return v;
}

static void grid_floor_ceil(adse_real_t f, int32_t g[2])
{
    int32_t t = (int32_t)f;
    if ((adse_real_t)t > f) --t;
    if (t < -32767) t = -32767;
    if (t > 32767) t = 32767;
    g[0] = t;
    g[1] = ((adse_real_t)t < f && t < 32767) ? t + 1 : t;
}

/*
 * The grid point whose decoded vector is nearest to b (largest dot product;
 * ties: the first of floor/ceil x, then floor/ceil y). Compared as the squared
 * distance to b normalised: the same order as the dot product for unit
 * vectors, but resolved in float (1 - cos of the grid's 3e-5 rad steps is
 * below float's epsilon, their squared distance is not). -1 for a zero or
 * non-finite b.
 */
static int oct_encode(int32_t q[2], adse_vec3_t *dec, adse_vec3_t b)
{
    adse_vec3_t u;
    adse_real_t l1, x, y, best = ADSE_R(0.0);
    int32_t gx[2], gy[2];
    int i, j, have = 0;
    if (!adse_v3_normalize(&u, b, ADSE_R(0.0))) return -1;
    l1 = ADSE_FABS(u.x) + ADSE_FABS(u.y) + ADSE_FABS(u.z);
    x = u.x / l1;
    y = u.y / l1;
    if (u.z < ADSE_R(0.0)) oct_fold(&x, &y);
    grid_floor_ceil(x * OCT_SCALE, gx);
    grid_floor_ceil(y * OCT_SCALE, gy);
    for (i = 0; i < 2; ++i)
        for (j = 0; j < 2; ++j) {
            const adse_vec3_t d = oct_decode(gx[i], gy[j]);
            const adse_real_t e = adse_v3_norm2(adse_v3_sub(d, u));
            if (!have || e < best) {
                have = 1;
                best = e;
                q[0] = gx[i];
                q[1] = gy[j];
                *dec = d;
            }
        }
    return 0;
}

/* e1 = cross(b, a) normalised (a: the axis of b's smallest |component|, x before y before z), e2 = b x e1. */
static void tangent_basis(adse_vec3_t b, adse_vec3_t *e1, adse_vec3_t *e2)
{
    const adse_real_t ax = ADSE_FABS(b.x), ay = ADSE_FABS(b.y), az = ADSE_FABS(b.z);
    const adse_real_t one = ADSE_R(1.0), zero = ADSE_R(0.0);
    const adse_vec3_t a = (ax <= ay && ax <= az) ? adse_v3(one, zero, zero)
                          : (ay <= az)           ? adse_v3(zero, one, zero)
                                                 : adse_v3(zero, zero, one);
    *e1 = a; /* never kept: |b x a| >= sqrt(2/3) for a unit b */
    (void)adse_v3_normalize(e1, adse_v3_cross(b, a), zero);
    *e2 = adse_v3_cross(b, *e1);
}

/* One bearing item (12 B): id, octahedral bearing, the rate in its tangent plane, chi_hat. */
static int put_bearing(uint8_t *p, const adse_msg_t *m, int k)
{
    int32_t q[2];
    adse_vec3_t b, e1, e2;
    const adse_vec3_t r = m->bearing_rate[k];
    if (oct_encode(q, &b, m->bearing[k]) != 0) return -1;
    tangent_basis(b, &e1, &e2);
    put_u16(p, (uint32_t)m->bearing_id[k] & 0xFFFFu);
    put_i16(p + 2, q[0]);
    put_i16(p + 4, q[1]);
    if (put_f16(p + 6, adse_v3_dot(r, e1)) != 0 || put_f16(p + 8, adse_v3_dot(r, e2)) != 0) return -1;
    if (!(m->chi_hat[k] >= ADSE_R(0.0))) return -1;
    return put_f16(p + 10, m->chi_hat[k]);
}

static void get_bearing(adse_msg_t *m, int k, const uint8_t *p)
{
    adse_vec3_t e1, e2;
    const adse_vec3_t b = oct_decode(get_i16(p + 2), get_i16(p + 4));
    tangent_basis(b, &e1, &e2);
    m->bearing_id[k] = (adse_id_t)get_u16(p); /* <= ADSE_ID_MAX: checked by the caller */
    m->bearing[k] = b;
    m->bearing_rate[k] = adse_v3_add(adse_v3_scale(e1, get_f16(p + 6)), adse_v3_scale(e2, get_f16(p + 8)));
    m->chi_hat[k] = get_f16(p + 10);
}

/* ---------------------------------------------------------------- header and state */
static int put_state(uint8_t *buf, const adse_msg_t *m)
{
    int bad = 0;
    put_u16(buf + 2, (uint32_t)m->sender & 0xFFFFu);
    put_u16(buf + 4, m->seq & 0xFFFFu);
    put_u32(buf + 6, (uint32_t)((uint64_t)m->t_us & 0xFFFFFFFFu));
    bad |= put_f32(buf + 10, m->pose.p.x) | put_f32(buf + 14, m->pose.p.y) | put_f32(buf + 18, m->pose.p.z);
    bad |= put_psi(buf + 22, m->pose.psi);
    bad |= put_f16(buf + 24, m->u_b.x) | put_f16(buf + 26, m->u_b.y) | put_f16(buf + 28, m->u_b.z);
    bad |= put_f16(buf + 30, m->w);
    return bad;
}

/* ref + the signed 32-bit difference (two's complement wrap of int64: no overflow trap), then >= 0. */
static int64_t unwrap_t(uint32_t t32, int64_t ref)
{
    const uint32_t du = t32 - (uint32_t)((uint64_t)ref & 0xFFFFFFFFu);
    const int64_t d = du >= 0x80000000u ? (int64_t)du - 4294967296LL : (int64_t)du;
    int64_t t;
    if (ref <= 0) return (int64_t)t32;
    t = (int64_t)((uint64_t)ref + (uint64_t)d);
    return t < 0 ? t + 4294967296LL : t;
}

static void get_state(adse_msg_t *m, const uint8_t *buf, int64_t ref_t_us)
{
    m->sender = (adse_id_t)get_u16(buf + 2); /* <= ADSE_ID_MAX: checked by the caller */
    m->seq = get_u16(buf + 4);
    m->t_us = unwrap_t(get_u32(buf + 6), ref_t_us);
    m->pose.p = adse_v3(get_f32(buf + 10), get_f32(buf + 14), get_f32(buf + 18));
    m->pose.psi = get_psi(buf + 22);
    m->u_b = adse_v3(get_f16(buf + 24), get_f16(buf + 26), get_f16(buf + 28));
    m->w = get_f16(buf + 30);
    m->p_dot = adse_v3_rotz(m->pose.psi, m->u_b);
    m->psi_dot = m->w;
}

/* ---------------------------------------------------------------- the scheduler */
static int bit(uint32_t v, int i) { return ((v >> i) & 1u) != 0u; }

static int64_t bear_last(const adse_frame_tx_t *tx, adse_id_t id)
{
    const int n = tx->n_bear > ADSE_MAX_NEIGHBORS ? ADSE_MAX_NEIGHBORS : (int)tx->n_bear;
    int i;
    for (i = 0; i < n; ++i)
        if (tx->bear_id[i] == id) return tx->bear_sent_us[i];
    return NEVER;
}

/* The items of this frame: every candidate (tag c < ADSE_CONS_CHANNELS: a channel, else bearing
 * tag - ADSE_CONS_CHANNELS), oldest first (a stable sort of candidates listed in the tie order),
 * taken while it still fits, at most ADSE_FRAME_BEAR_MAX bearings (the header's nibble). */
static void schedule(const adse_frame_tx_t *tx, const adse_msg_t *m, size_t room, uint8_t *chans,
                     uint8_t sent[ADSE_MAX_NEIGHBORS])
{
    int64_t last[N_CAND];
    int tag[N_CAND], n = 0, n_bear = 0, i, j, c, k;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c)
        if (bit(tx->chan_mask, c)) {
            last[n] = tx->chan_sent_us[c];
            tag[n++] = c;
        }
    for (k = 0; k < (int)m->n_bearings; ++k) {
        last[n] = bear_last(tx, m->bearing_id[k]);
        tag[n++] = ADSE_CONS_CHANNELS + k;
    }
    for (i = 1; i < n; ++i)
        for (j = i; j > 0 && last[j - 1] > last[j]; --j) {
            const int64_t tl = last[j];
            const int tt = tag[j];
            last[j] = last[j - 1];
            tag[j] = tag[j - 1];
            last[j - 1] = tl;
            tag[j - 1] = tt;
        }
    *chans = 0u;
    memset(sent, 0, ADSE_MAX_NEIGHBORS);
    for (i = 0; i < n; ++i) {
        const size_t size = tag[i] < ADSE_CONS_CHANNELS ? (size_t)ADSE_FRAME_CHAN : (size_t)ADSE_FRAME_BEARING;
        if (size > room || (tag[i] >= ADSE_CONS_CHANNELS && n_bear >= ADSE_FRAME_BEAR_MAX)) continue;
        room -= size;
        n_bear += tag[i] >= ADSE_CONS_CHANNELS;
        if (tag[i] < ADSE_CONS_CHANNELS) *chans = (uint8_t)(*chans | (1u << (unsigned)tag[i]));
        if (tag[i] >= ADSE_CONS_CHANNELS) sent[tag[i] - ADSE_CONS_CHANNELS] = 1u;
    }
}

/* After a frame: the channels sent now, the bearing table rebuilt from the message's ids. */
static void tx_commit(adse_frame_tx_t *tx, const adse_msg_t *m, uint8_t chans, const uint8_t *sent)
{
    adse_id_t id[ADSE_MAX_NEIGHBORS];
    int64_t t[ADSE_MAX_NEIGHBORS];
    int c, k;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c)
        if (bit(chans, c)) tx->chan_sent_us[c] = m->t_us;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        const int here = k < (int)m->n_bearings;
        id[k] = here ? m->bearing_id[k] : 0u;
        t[k] = !here ? NEVER : sent[k] ? m->t_us : bear_last(tx, m->bearing_id[k]);
    }
    memcpy(tx->bear_id, id, sizeof id);
    memcpy(tx->bear_sent_us, t, sizeof t);
    tx->n_bear = m->n_bearings;
}

/* ---------------------------------------------------------------- API */
void adse_frame_tx_init(adse_frame_tx_t *tx, uint8_t chan_mask)
{
    int i;
    if (tx == NULL) return;
    memset(tx, 0, sizeof *tx);
    tx->chan_mask = (uint8_t)(chan_mask & ADSE_FRAME_ALL_CHANNELS);
    for (i = 0; i < ADSE_CONS_CHANNELS; ++i) tx->chan_sent_us[i] = NEVER;
    for (i = 0; i < ADSE_MAX_NEIGHBORS; ++i) tx->bear_sent_us[i] = NEVER;
}

int adse_frame_encode(adse_frame_tx_t *tx, uint8_t *buf, size_t mtu, const adse_msg_t *m)
{
    uint8_t chans, sent[ADSE_MAX_NEIGHBORS], n_b = 0u;
    size_t off = (size_t)ADSE_FRAME_HEADER;
    int c, k;
    if (tx == NULL || buf == NULL || m == NULL || mtu < (size_t)ADSE_FRAME_HEADER) return ADSE_FRAME_E_ARG;
    if (m->n_bearings > ADSE_MAX_NEIGHBORS) return ADSE_FRAME_E_FIELD;
    if (mtu > (size_t)ADSE_FRAME_MAX) mtu = (size_t)ADSE_FRAME_MAX;
    schedule(tx, m, mtu - (size_t)ADSE_FRAME_HEADER, &chans, sent);
    if (put_state(buf, m) != 0) return ADSE_FRAME_E_FIELD;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        if (!bit(chans, c)) continue;
        if ((put_f32(buf + off, m->cons[c].x) | put_f32(buf + off + 4, m->cons[c].z)) != 0) return ADSE_FRAME_E_FIELD;
        off += (size_t)ADSE_FRAME_CHAN;
    }
    for (k = 0; k < (int)m->n_bearings; ++k) {
        if (!sent[k]) continue;
        if (put_bearing(buf + off, m, k) != 0) return ADSE_FRAME_E_FIELD;
        off += (size_t)ADSE_FRAME_BEARING;
        ++n_b;
    }
    buf[0] = (uint8_t)((ADSE_FRAME_VERSION << 4) | n_b);
    buf[1] = (uint8_t)(chans | (n_b == m->n_bearings ? BYTE1_ALL : 0u));
    tx_commit(tx, m, chans, sent);
    return (int)off;
}

int32_t adse_frame_sender(const uint8_t *buf, size_t len)
{
    if (buf == NULL || len < 4u) return -1;
    return (int32_t)get_u16(buf + 2);
}

static int popcount(uint32_t v)
{
    int n = 0;
    for (; v != 0u; v &= v - 1u) ++n;
    return n;
}

adse_frame_status_t adse_frame_decode(adse_msg_t *m, const uint8_t *buf, size_t len, int64_t ref_t_us)
{
    adse_msg_t d;
    const uint8_t *items;
    uint32_t mask;
    int n_b, c, k;
    size_t off = (size_t)ADSE_FRAME_HEADER;
    if (m == NULL || buf == NULL) return ADSE_FRAME_E_ARG;
    if (len < (size_t)ADSE_FRAME_HEADER) return ADSE_FRAME_E_SIZE;
    if ((buf[0] >> 4) != ADSE_FRAME_VERSION) return ADSE_FRAME_E_VERSION;
    mask = buf[1] & CHAN_BITS;
    n_b = buf[0] & 0x0F;
    if ((buf[1] & BYTE1_RSVD) != 0u || (mask & ~(uint32_t)ADSE_FRAME_ALL_CHANNELS) != 0u || n_b > ADSE_FRAME_BEAR_MAX)
        return ADSE_FRAME_E_FIELD;
    if (len != off + (size_t)(ADSE_FRAME_CHAN * popcount(mask) + ADSE_FRAME_BEARING * n_b)) return ADSE_FRAME_E_SIZE;
    if (get_u16(buf + 2) > ADSE_ID_MAX) return ADSE_FRAME_E_FIELD;
    items = buf + off + (size_t)(ADSE_FRAME_CHAN * popcount(mask));
    for (k = 0; k < n_b; ++k)
        if (get_u16(items + (size_t)(ADSE_FRAME_BEARING * k)) > ADSE_ID_MAX) return ADSE_FRAME_E_FIELD;
    memset(&d, 0, sizeof d);
    get_state(&d, buf, ref_t_us);
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        if (!bit(mask, c)) continue;
        d.cons[c].x = get_f32(buf + off);
        d.cons[c].z = get_f32(buf + off + 4);
        off += (size_t)ADSE_FRAME_CHAN;
    }
    for (k = 0; k < n_b; ++k) get_bearing(&d, k, items + (size_t)(ADSE_FRAME_BEARING * k));
    d.n_bearings = (uint8_t)n_b;
    d.cons_absent = (uint8_t)(~mask & ADSE_FRAME_ALL_CHANNELS);
    d.flags = (uint8_t)((buf[1] & BYTE1_ALL) != 0u ? 0u : ADSE_MSG_PARTIAL);
    *m = d;
    return ADSE_FRAME_OK;
}
