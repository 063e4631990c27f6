/*
 * lcm_conv.c - C structs <-> LCM transport types (see lcm_conv.h).
 *
 * Telemetry and output fields are listed once, below; every conversion, the
 * finiteness check and the CSV columns are generated from these lists.
 * X(csv column, field of the C struct, field of the LCM struct)
 */
#include "lcm_conv.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "adse_agent_msg.h"

/* clang-format off */
#define OUT_REALS(X)                  \
    X(u_cmd_x, u_cmd_b.x, u_cmd_b[0]) \
    X(u_cmd_y, u_cmd_b.y, u_cmd_b[1]) \
    X(u_cmd_z, u_cmd_b.z, u_cmd_b[2]) \
    X(w_cmd, w_cmd, w_cmd)

/* an adse_agent_globals_t g of the telemetry (est, share); g is a member name, which
 * cannot be parenthesized */
/* NOLINTBEGIN(bugprone-macro-parentheses) */
#define GLOBALS_REALS(X, g)                          \
    X(g##_lambda_pow, g.lambda_pow, g##_lambda_pow) \
    X(g##_bary_x, g.bary.x, g##_bary[0])            \
    X(g##_bary_y, g.bary.y, g##_bary[1])            \
    X(g##_bary_z, g.bary.z, g##_bary[2])            \
    X(g##_grad_w, g.grad_w, g##_grad_w)             \
    X(g##_energy, g.energy, g##_energy)
/* NOLINTEND(bugprone-macro-parentheses) */

#define TEL_REALS(X)                                        \
    X(pose_x, pose.p.x, pose[0])                            \
    X(pose_y, pose.p.y, pose[1])                            \
    X(pose_z, pose.p.z, pose[2])                            \
    X(pose_psi, pose.psi, pose[3])                          \
    X(p_dot_x, p_dot.x, p_dot[0])                           \
    X(p_dot_y, p_dot.y, p_dot[1])                           \
    X(p_dot_z, p_dot.z, p_dot[2])                           \
    X(psi_dot, psi_dot, psi_dot)                            \
    X(lambda_bar, lambda_bar, lambda_bar)                   \
    X(energy, energy, energy)                               \
    GLOBALS_REALS(X, est)                                   \
    GLOBALS_REALS(X, share)                                 \
    X(u_F_x, u_F_b.x, u_F_b[0])                             \
    X(u_F_y, u_F_b.y, u_F_b[1])                             \
    X(u_F_z, u_F_b.z, u_F_b[2])                             \
    X(w_F, w_F, w_F)                                        \
    X(k_E, k_E, k_E)                                        \
    X(w_lambda, w_lambda, w_lambda)
/* clang-format on */

/* the telemetry's counters (uint32_t <-> int64_t) */
#define TEL_COUNTS(X)                                                                                                  \
    X(n_bearings_gated, n_bearings_gated, n_bearings_gated)                                                            \
    X(n_bearings_unknown, n_bearings_unknown, n_bearings_unknown)

/* per neighbour slot (adse_nbr_telemetry_t <-> adse.nbr_telemetry) */
#define NBR_REALS(X)                                                                                                   \
    X(chi_hat, chi_hat, chi_hat) X(lambda, lambda, lambda_ij) X(energy, energy, energy) X(psi_ij, psi_ij, psi_ij)
#define NBR_FLAGS(X) X(owned, owned, owned) X(sfm_active, sfm_active, sfm_active)

#define COUNT(name, c, l) +1 /* NOLINT(bugprone-macro-parentheses): a term of a sum */
/*
 * Size guards: a field added to the C structs and not to the lists above
 * stops the build here. (One uint8 count / id + flags pad to one real; the
 * output's last field, send, is copied by hand.)
 */
typedef char check_tel_fields[(sizeof(adse_agent_telemetry_t) == (0 TEL_REALS(COUNT) + 1) * sizeof(adse_real_t) +
                                                                     (0 TEL_COUNTS(COUNT)) * sizeof(uint32_t) +
                                                                     ADSE_MAX_NEIGHBORS * sizeof(adse_nbr_telemetry_t))
                                  ? 1
                                  : -1];
typedef char
    check_nbr_fields[(sizeof(adse_nbr_telemetry_t) == (0 NBR_REALS(COUNT) + 1) * sizeof(adse_real_t)) ? 1 : -1];
typedef char check_out_fields
    [(offsetof(adse_agent_output_t, msg) == (0 OUT_REALS(COUNT)) * sizeof(adse_real_t) &&
      offsetof(adse_agent_output_t, tel) == offsetof(adse_agent_output_t, msg) + sizeof(adse_msg_t) &&
      sizeof(adse_agent_output_t) - (offsetof(adse_agent_output_t, tel) + sizeof(adse_agent_telemetry_t)) < 8)
         ? 1
         : -1];
/* The generated arrays are sized by the build's maxima (mk/codec.mk): keep them equal. */
typedef char check_lcm_nbr[(sizeof(((adse_agent_telemetry *)0)->nbr) / sizeof(adse_nbr_telemetry) == ADSE_MAX_NEIGHBORS)
                               ? 1
                               : -1];
typedef char
    check_lcm_bearing[(sizeof(((adse_tick_input *)0)->bearing_id) / sizeof(int16_t) == ADSE_MAX_NEIGHBORS) ? 1 : -1];
typedef char check_lcm_rx[(sizeof(((adse_tick_input *)0)->rx) == (size_t)HS_RX_MAX * ADSE_MSG_WIRE_SIZE) ? 1 : -1];

void hs_input_to_lcm(adse_tick_input *L, int64_t run_id, int agent_id, int64_t tick, const adse_agent_input_t *in,
                     const uint8_t (*rx)[ADSE_MSG_WIRE_SIZE], const uint16_t *rx_len, int n_rx)
{
    int k;
    memset(L, 0, sizeof *L);
    L->run_id = run_id;
    L->agent_id = (int8_t)agent_id;
    L->tick = tick;
    L->t_us = in->t_us;
    L->u_b[0] = (double)in->u_b.x;
    L->u_b[1] = (double)in->u_b.y;
    L->u_b[2] = (double)in->u_b.z;
    L->w = (double)in->w;
    L->has_frame = in->has_frame ? 1 : 0;
    L->frame_t_us = in->frame_t_us;
    L->n_bearings = (int8_t)in->n_bearings;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        L->bearing_id[k] = (int16_t)in->bearing[k].id; /* < n_agents <= ADSE_MAX_AGENTS */
        L->bearing[k][0] = (double)in->bearing[k].beta.x;
        L->bearing[k][1] = (double)in->bearing[k].beta.y;
        L->bearing[k][2] = (double)in->bearing[k].beta.z;
    }
    L->n_rx = (int8_t)n_rx;
    for (k = 0; k < n_rx; ++k) {
        L->rx_len[k] = (int16_t)rx_len[k];
        memcpy(L->rx[k], rx[k], rx_len[k]);
    }
}

int hs_input_from_lcm(const adse_tick_input *L, int n_agents, adse_agent_input_t *in, const char **why)
{
    adse_agent_input_t r = *in; /* keeps the message slots: hs_rx_filter fills them */
    int k;
    if (L->n_bearings < 0 || L->n_bearings > ADSE_MAX_NEIGHBORS) {
        *why = "n_bearings out of [0, ADSE_MAX_NEIGHBORS]";
        return -1;
    }
    if (L->n_rx < 0 || L->n_rx > HS_RX_MAX) {
        *why = "n_rx out of [0, HS_RX_MAX]";
        return -1;
    }
    for (k = 0; k < L->n_rx; ++k) {
        if (L->rx_len[k] < 1 || L->rx_len[k] > ADSE_MSG_WIRE_SIZE) {
            *why = "rx_len out of [1, ADSE_MSG_WIRE_SIZE]";
            return -1;
        }
    }
    for (k = 0; k < L->n_bearings; ++k) {
        if (L->bearing_id[k] < 0 || L->bearing_id[k] >= n_agents) {
            *why = "bearing_id out of range";
            return -1;
        }
    }
    r.t_us = L->t_us;
    r.u_b = adse_v3((adse_real_t)L->u_b[0], (adse_real_t)L->u_b[1], (adse_real_t)L->u_b[2]);
    r.w = (adse_real_t)L->w;
    r.has_frame = L->has_frame != 0;
    r.frame_t_us = L->frame_t_us;
    r.n_bearings = (uint8_t)L->n_bearings;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        r.bearing[k].id = (adse_id_t)(L->bearing_id[k] < 0 ? 0 : L->bearing_id[k]); /* checked above for k < n */
        r.bearing[k].beta = adse_v3((adse_real_t)L->bearing[k][0], (adse_real_t)L->bearing[k][1],
                                    (adse_real_t)L->bearing[k][2]);
    }
    *in = r;
    return 0;
}

void hs_output_to_lcm(adse_tick_output *L, const adse_agent_output_t *out)
{
    const adse_agent_telemetry_t *t = &out->tel;
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
    int k;
    memset(L->u_cmd_b, 0, sizeof L->u_cmd_b);
    memset(&L->msg, 0, sizeof L->msg);
    memset(&L->tel, 0, sizeof L->tel);
#define TO(name, c, l) L->l = (double)out->c;
    OUT_REALS(TO)
#undef TO
    L->send = out->send ? 1 : 0;
#define TO(name, c, l) L->tel.l = (double)t->c;
    TEL_REALS(TO)
#undef TO
#define TO(name, c, l) L->tel.l = (int64_t)t->c;
    TEL_COUNTS(TO)
#undef TO
    L->tel.n_nbrs = (int8_t)t->n_nbrs;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        L->tel.nbr[k].id = (int8_t)t->nbr[k].id;
#define TO(name, c, l) L->tel.nbr[k].l = (double)t->nbr[k].c;
        NBR_REALS(TO)
#undef TO
#define TO(name, c, l) L->tel.nbr[k].l = t->nbr[k].c ? 1 : 0;
        NBR_FLAGS(TO)
#undef TO
    }
    /* the message through its own codec: same bytes as on the in-process bus */
    if (adse_msg_encode(bytes, sizeof bytes, &out->msg) == ADSE_MSG_WIRE_SIZE)
        (void)adse_agent_msg_decode(bytes, 0, ADSE_MSG_WIRE_SIZE, &L->msg);
}

/* double -> adse_real_t; the first value not finite (in double or in adse_real_t) names itself in *bad */
static adse_real_t rd(double v, const char **bad, const char *what)
{
    const adse_real_t r = (adse_real_t)v;
    if ((!isfinite(v) || !isfinite(r)) && *bad == NULL) *bad = what;
    return r;
}

int hs_output_finite(const adse_agent_output_t *out, const char **why)
{
    const adse_agent_telemetry_t *t = &out->tel;
    int k;
    *why = NULL;
#define FIN(name, c, l)                                                                                                \
    if (*why == NULL && !isfinite(out->c)) *why = #name " is not finite";
    OUT_REALS(FIN)
#undef FIN
#define FIN(name, c, l)                                                                                                \
    if (*why == NULL && !isfinite(t->c)) *why = "tel." #name " is not finite";
    TEL_REALS(FIN)
#undef FIN
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
#define FIN(name, c, l)                                                                                                \
    if (*why == NULL && !isfinite(t->nbr[k].c)) *why = "tel.nbr[]." #name " is not finite";
        NBR_REALS(FIN)
#undef FIN
    }
    return *why == NULL ? 0 : -1;
}

int hs_output_from_lcm(const adse_tick_output *L, int n_agents, adse_agent_output_t *out, const char **why)
{
    adse_agent_output_t r;
    adse_agent_telemetry_t *t = &r.tel;
    uint8_t bytes[ADSE_MSG_WIRE_SIZE];
    const char *bad = NULL;
    int k;
    memset(&r, 0, sizeof r);
#define FROM(name, c, l) r.c = rd(L->l, &bad, #name " is not finite");
    OUT_REALS(FROM)
#undef FROM
    r.send = L->send != 0;
#define FROM(name, c, l) t->c = rd(L->tel.l, &bad, "tel." #name " is not finite");
    TEL_REALS(FROM)
#undef FROM
#define FROM(name, c, l)                                                                                               \
    if (L->tel.l < 0 || L->tel.l > (int64_t)UINT32_MAX) {                                                              \
        *why = "tel." #name " out of [0, 2^32)";                                                                       \
        return -1;                                                                                                     \
    }                                                                                                                  \
    t->c = (uint32_t)L->tel.l;
    TEL_COUNTS(FROM)
#undef FROM
    if (L->tel.n_nbrs < 0 || L->tel.n_nbrs > ADSE_MAX_NEIGHBORS) {
        *why = "tel.n_nbrs out of [0, ADSE_MAX_NEIGHBORS]";
        return -1;
    }
    t->n_nbrs = (uint8_t)L->tel.n_nbrs;
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        if (L->tel.nbr[k].id < 0 || L->tel.nbr[k].id >= n_agents) {
            *why = "tel.nbr[].id out of range";
            return -1;
        }
        t->nbr[k].id = (adse_id_t)L->tel.nbr[k].id;
#define FROM(name, c, l) t->nbr[k].c = rd(L->tel.nbr[k].l, &bad, "tel.nbr[]." #name " is not finite");
        NBR_REALS(FROM)
#undef FROM
#define FROM(name, c, l) t->nbr[k].c = L->tel.nbr[k].l != 0;
        NBR_FLAGS(FROM)
#undef FROM
    }
    if (bad != NULL) {
        *why = bad;
        return -1;
    }
    if (adse_agent_msg_encode(bytes, 0, ADSE_MSG_WIRE_SIZE, &L->msg) != ADSE_MSG_WIRE_SIZE ||
        adse_msg_decode(&r.msg, bytes, sizeof bytes) != ADSE_WIRE_OK) {
        *why = "msg does not decode (negative id or count)";
        return -1;
    }
    *out = r;
    return 0;
}

void hs_output_csv_header(FILE *f)
{
    int k;
#define HDR(name, c, l) fprintf(f, "," #name);
    OUT_REALS(HDR)
    TEL_REALS(HDR)
    TEL_COUNTS(HDR)
#undef HDR
    fprintf(f, ",n_nbrs");
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        fprintf(f, ",nbr%d_id", k);
#define HDR(name, c, l) fprintf(f, ",nbr%d_" #name, k);
        NBR_FLAGS(HDR)
        NBR_REALS(HDR)
#undef HDR
    }
}

void hs_output_csv_row(FILE *f, const adse_agent_output_t *out)
{
    const adse_agent_telemetry_t *t = &out->tel;
    int k;
#define VAL(name, c, l) fprintf(f, ",%.9g", (double)out->c);
    OUT_REALS(VAL)
#undef VAL
#define VAL(name, c, l) fprintf(f, ",%.9g", (double)t->c);
    TEL_REALS(VAL)
#undef VAL
#define VAL(name, c, l) fprintf(f, ",%lu", (unsigned long)t->c);
    TEL_COUNTS(VAL)
#undef VAL
    fprintf(f, ",%d", (int)t->n_nbrs);
    for (k = 0; k < ADSE_MAX_NEIGHBORS; ++k) {
        fprintf(f, ",%d", (int)t->nbr[k].id);
#define VAL(name, c, l) fprintf(f, ",%d", t->nbr[k].c ? 1 : 0);
        NBR_FLAGS(VAL)
#undef VAL
#define VAL(name, c, l) fprintf(f, ",%.9g", (double)t->nbr[k].c);
        NBR_REALS(VAL)
#undef VAL
    }
}
