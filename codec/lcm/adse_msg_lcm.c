/*
 * adse_msg_lcm.c - adse_msg_t <-> adse.agent_msg (lcm-gen) conversion.
 */
#include "adse_msg_lcm.h"

#include "adse_agent_msg.h"

/* The generated arrays are sized by the build's maxima (mk/codec.mk): keep them equal. */
typedef char
    check_nbr_size[(sizeof(((adse_agent_msg *)0)->bearing_id) / sizeof(int16_t) == ADSE_MAX_NEIGHBORS) ? 1 : -1];
typedef char check_cons_size[(sizeof(((adse_agent_msg *)0)->cons_x) / sizeof(float) == ADSE_CONS_CHANNELS) ? 1 : -1];

/* An id's 16 bits in LCM's int16_t (LCM has no unsigned types): the bit
 * pattern, read back by id_of; 0xFFFF (above ADSE_ID_MAX) is refused. */
static int16_t wire_id(adse_id_t id) { return (int16_t)(id > 0x7FFFu ? (int32_t)id - 0x10000 : (int32_t)id); }
static adse_id_t id_of(int16_t w) { return (adse_id_t)(w < 0 ? (int32_t)w + 0x10000 : (int32_t)w); }

static void to_wire(adse_agent_msg *w, const adse_msg_t *m)
{
    int k, c;
    /* Every field is assigned below (the encoder reads fields, never padding): no memset. */
    w->sender = wire_id(m->sender);
    w->seq = (int32_t)m->seq;
    w->t_us = m->t_us;
    w->pose[0] = (float)m->pose.p.x;
    w->pose[1] = (float)m->pose.p.y;
    w->pose[2] = (float)m->pose.p.z;
    w->pose[3] = (float)m->pose.psi;
    w->pose_rate[0] = (float)m->p_dot.x;
    w->pose_rate[1] = (float)m->p_dot.y;
    w->pose_rate[2] = (float)m->p_dot.z;
    w->pose_rate[3] = (float)m->psi_dot;
    w->vel[0] = (float)m->u_b.x;
    w->vel[1] = (float)m->u_b.y;
    w->vel[2] = (float)m->u_b.z;
    w->vel[3] = (float)m->w;
    w->n_bearings = (int8_t)m->n_bearings;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        w->bearing_id[k] = wire_id(m->bearing_id[k]);
        w->bearing[k][0] = (float)m->bearing[k].x;
        w->bearing[k][1] = (float)m->bearing[k].y;
        w->bearing[k][2] = (float)m->bearing[k].z;
        w->bearing_rate[k][0] = (float)m->bearing_rate[k].x;
        w->bearing_rate[k][1] = (float)m->bearing_rate[k].y;
        w->bearing_rate[k][2] = (float)m->bearing_rate[k].z;
        w->chi_hat[k] = (float)m->chi_hat[k];
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        w->cons_x[c] = (float)m->cons[c].x;
        w->cons_z[c] = (float)m->cons[c].z;
    }
}

static adse_vec3_t v3f(const float *a) { return adse_v3((adse_real_t)a[0], (adse_real_t)a[1], (adse_real_t)a[2]); }

int adse_msg_encode(uint8_t *buf, size_t cap, const adse_msg_t *m)
{
    adse_agent_msg w;
    int n;
    if (buf == NULL || m == NULL || cap < (size_t)ADSE_MSG_WIRE_SIZE) return ADSE_WIRE_E_SIZE;
    to_wire(&w, m);
    n = adse_agent_msg_encode(buf, 0, ADSE_MSG_WIRE_SIZE, &w);
    return n == ADSE_MSG_WIRE_SIZE ? n : ADSE_WIRE_E_SIZE;
}

uint64_t adse_msg_fingerprint(void) { return (uint64_t)__adse_agent_msg_get_hash(); }

/*
 * Cost: the wire struct w lives on the stack (about ADSE_MSG_WIRE_SIZE B) and the generated decoder
 * fills it element by element; everything after that is one pass straight
 * into *m (no intermediate adse_msg_t, no memset, no struct copy: at 500 Hz
 * with several neighbours those copies cost as much as the checks). All
 * field checks run before the first write, so *m is untouched on failure.
 * The fingerprint is decoded and compared here (to tell a foreign type from
 * a truncated packet); the generated __adse_agent_msg_decode_array then
 * decodes the body, which is what adse_agent_msg_decode does after the same
 * comparison.
 */
adse_wire_status_t adse_msg_decode(adse_msg_t *m, const uint8_t *buf, size_t len)
{
    adse_agent_msg w;
    int k, c, neg;
    int64_t hash = 0;
    if (buf == NULL || m == NULL || len != (size_t)ADSE_MSG_WIRE_SIZE) return ADSE_WIRE_E_SIZE;
    if (__int64_t_decode_array(buf, 0, 8, &hash, 1) != 8) return ADSE_WIRE_E_SIZE;
    if ((uint64_t)hash != adse_msg_fingerprint()) return ADSE_WIRE_E_FINGERPRINT;
    if (__adse_agent_msg_decode_array(buf, 8, (int)len - 8, &w, 1) != ADSE_MSG_WIRE_SIZE - 8) return ADSE_WIRE_E_SIZE;
    neg = (id_of(w.sender) > ADSE_ID_MAX) | (w.n_bearings < 0) | (w.seq < 0);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) neg |= id_of(w.bearing_id[k]) > ADSE_ID_MAX;
    if (neg) return ADSE_WIRE_E_FIELD;
    m->sender = id_of(w.sender);
    m->seq = (uint32_t)w.seq;
    m->t_us = w.t_us;
    m->pose.p = v3f(w.pose);
    m->pose.psi = (adse_real_t)w.pose[3];
    m->p_dot = v3f(w.pose_rate);
    m->psi_dot = (adse_real_t)w.pose_rate[3];
    m->u_b = v3f(w.vel);
    m->w = (adse_real_t)w.vel[3];
    m->n_bearings = (uint8_t)w.n_bearings;
    m->cons_absent = 0u; /* the whole message: every item carried */
    m->flags = 0u;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        m->bearing_id[k] = id_of(w.bearing_id[k]);
        m->bearing[k] = v3f(w.bearing[k]);
        m->bearing_rate[k] = v3f(w.bearing_rate[k]);
        m->chi_hat[k] = (adse_real_t)w.chi_hat[k];
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        m->cons[c].x = (adse_real_t)w.cons_x[c];
        m->cons[c].z = (adse_real_t)w.cons_z[c];
    }
    return ADSE_WIRE_OK;
}
