/* localize.c - agent i's row of the bearing localization filter (6), explicit Euler with sub-steps. */
#include <math.h>
#include "adse/localize.h"

/* Unit direction *b of r and its floored inverse length *inv_d (d_min); false when
 * the two estimates coincide (|r| <= ADSE_LOC_COINCIDENT_M: no direction). */
static bool edge_dir(adse_vec3_t r, adse_real_t d_min, adse_vec3_t *b, adse_real_t *inv_d)
{
    const adse_real_t n = adse_v3_norm(r);
    if (!(n > ADSE_LOC_COINCIDENT_M)) return false;
    *b = adse_v3_scale(r, ADSE_R(1.0) / n);
    *inv_d = ADSE_R(1.0) / (n > d_min ? n : d_min);
    return true;
}

/* The gain of a term of stiffness k s in the loop delayed by tau = tick_s +
 * age_s: at most ADSE_LOC_EXCHANGE_C / (tau s) (see the header); k without a
 * tick (adse_loc_rate) or for s <= 0. */
static adse_real_t exchange_gain(adse_real_t k, adse_real_t s, adse_real_t tick_s, adse_real_t age_s)
{
    const adse_real_t tau = tick_s + age_s;
    if (tick_s > ADSE_R(0.0) && s > ADSE_R(0.0) && tau * k * s > ADSE_LOC_EXCHANGE_C) {
        return ADSE_LOC_EXCHANGE_C / (tau * s);
    }
    return k;
}

/* Rate and stiffness of agent i at pose self. in_m_w[k] = R_k beta_ki_meas,
 * precomputed because the neighbours are held over the sub-steps. Returns the
 * number of edges skipped for coincident estimates. */
static int rate_core(adse_vec3_t *p_dot, adse_real_t *psi_dot, adse_real_t *rho, const adse_loc_params_t *prm,
                     adse_pose_t self, adse_vec3_t u_i, adse_real_t w_i, const adse_loc_bearing_t *out, int n_out,
                     const adse_loc_bearing_t *in, const adse_vec3_t *in_m_w, int n_in, const adse_loc_dist_t *dist,
                     int n_dist, adse_real_t tick_s)
{
    const adse_real_t c = ADSE_COS(self.psi), s = ADSE_SIN(self.psi);
    const adse_real_t k_L = prm->k_L, k_d = prm->k_d;
    adse_vec3_t pd = adse_v3_zero();
    adse_real_t yd = ADSE_R(0.0), stiff = ADSE_R(0.0);
    int skipped = 0, e;

    /* (6), out edges (i,j): d(beta_hat_ij . m)/dp_i = -(1/d) R_i P_ij m and
     * d/dpsi_i = -(S beta_hat_ij)^T m. Both are evaluated in the world frame:
     * with b = R_i beta_hat_ij and m_w = R_i m, R_i P_ij m = m_w - b (b . m_w)
     * and (S beta_hat)^T m = (S b)^T m_w, since Rz commutes with S. */
    for (e = 0; e < n_out; ++e) {
        adse_vec3_t b;
        adse_real_t inv_d;
        const adse_vec3_t m_w = adse_v3_rotz_cs(c, s, out[e].beta_meas);
        if (!edge_dir(adse_v3_sub(out[e].nbr.p, self.p), prm->d_min, &b, &inv_d)) {
            ++skipped;
            continue;
        }
        const adse_real_t k_e = exchange_gain(k_L, inv_d * inv_d + b.x * b.x + b.y * b.y, tick_s, out[e].age_s);
        pd = adse_v3_axpy(pd, -k_e * inv_d, adse_v3_project(b, m_w));
        yd += k_e * (b.y * m_w.x - b.x * m_w.y);
        stiff += k_e * (inv_d * inv_d + b.x * b.x + b.y * b.y);
    }
    /* (6), in edges (k,i): beta_hat_ki depends on p_i only (not on psi_i), with
     * d(beta_hat_ki . m)/dp_i = +(1/d) R_k P_ki m. */
    for (e = 0; e < n_in; ++e) {
        adse_vec3_t b;
        adse_real_t inv_d;
        if (!edge_dir(adse_v3_sub(self.p, in[e].nbr.p), prm->d_min, &b, &inv_d)) {
            ++skipped;
            continue;
        }
        const adse_real_t k_e = exchange_gain(k_L, inv_d * inv_d, tick_s, in[e].age_s);
        pd = adse_v3_axpy(pd, k_e * inv_d, adse_v3_project(b, in_m_w[e]));
        stiff += k_e * inv_d * inv_d;
    }
    /* (6), virtual distances: -grad_{p_i} (|p_ij|^2 - d^2)^2 / 4 = (|p_ij|^2 - d^2) p_ij
     * with p_ij = p_j - p_i. This is the descending sign; the paper's D_lk
     * printed with +I on the diagonal would ascend. The Hessian
     * (|p|^2 - d^2) I + 2 p p^T has largest eigenvalue 3|p|^2 - d^2. */
    for (e = 0; e < n_dist; ++e) {
        const adse_vec3_t r = adse_v3_sub(dist[e].p_nbr, self.p);
        const adse_real_t n2 = adse_v3_norm2(r), d2 = dist[e].d * dist[e].d;
        const adse_real_t h = ADSE_R(3.0) * n2 - d2;
        /* both ends of the edge apply this term, through a loop delayed by
         * tau (see the header): keep tau k_e h <= ADSE_LOC_EXCHANGE_C */
        const adse_real_t k_e = exchange_gain(k_d, h, tick_s, dist[e].age_s);
        pd = adse_v3_axpy(pd, k_e * (n2 - d2), r);
        if (h > ADSE_R(0.0)) stiff += k_e * h;
    }
    /* (6), feed-forward diag(Rz(psi_hat_i)) u: the estimate moves as model (1)
     * would move the true agent, so a bearing-congruent estimate stays one. */
    *p_dot = adse_v3_add(pd, adse_v3_rotz_cs(c, s, u_i));
    *psi_dot = yd + w_i;
    *rho = stiff;
    return skipped;
}

static void check_counts(const adse_loc_params_t *prm, const adse_loc_bearing_t *out, int n_out,
                         const adse_loc_bearing_t *in, int n_in, const adse_loc_dist_t *dist, int n_dist)
{
    ADSE_ASSERT(prm != NULL);
    ADSE_ASSERT(n_out >= 0 && n_out <= ADSE_MAX_NEIGHBORS && (n_out == 0 || out != NULL));
    ADSE_ASSERT(n_in >= 0 && n_in <= ADSE_MAX_NEIGHBORS && (n_in == 0 || in != NULL));
    ADSE_ASSERT(n_dist >= 0 && n_dist <= ADSE_MAX_NEIGHBORS && (n_dist == 0 || dist != NULL));
    (void)prm;
    (void)out;
    (void)in;
    (void)dist;
    (void)n_out;
    (void)n_in;
    (void)n_dist;
}

/* R_k beta_ki for the in edges; n_in <= ADSE_MAX_NEIGHBORS (asserted). */
static void in_world(adse_vec3_t *in_m_w, const adse_loc_bearing_t *in, int n_in)
{
    int e;
    for (e = 0; e < n_in && e < ADSE_MAX_NEIGHBORS; ++e) in_m_w[e] = adse_v3_rotz(in[e].nbr.psi, in[e].beta_meas);
}

adse_status_t adse_loc_params_check(const adse_loc_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    if (prm == NULL) return ADSE_E_PARAM;
    if (!isfinite(prm->k_L) || !(prm->k_L >= ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!isfinite(prm->k_d) || !(prm->k_d >= ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!isfinite(prm->d_min) || !(prm->d_min > ADSE_R(0.0))) return ADSE_E_PARAM;
    if (prm->max_substeps < 1) return ADSE_E_PARAM;
    return ADSE_OK;
}

void adse_loc_rate(adse_vec3_t *p_dot, adse_real_t *psi_dot, const adse_loc_params_t *prm, adse_pose_t self,
                   adse_vec3_t u_i, adse_real_t w_i, const adse_loc_bearing_t *out, int n_out,
                   const adse_loc_bearing_t *in, int n_in, const adse_loc_dist_t *dist, int n_dist)
{
    adse_vec3_t in_m_w[ADSE_MAX_NEIGHBORS];
    adse_real_t rho;

    ADSE_ASSERT(p_dot != NULL && psi_dot != NULL);
    check_counts(prm, out, n_out, in, n_in, dist, n_dist);
    if (n_in > ADSE_MAX_NEIGHBORS) n_in = ADSE_MAX_NEIGHBORS; /* only when assertions are off */
    in_world(in_m_w, in, n_in);
    (void)rate_core(p_dot, psi_dot, &rho, prm, self, u_i, w_i, out, n_out, in, in_m_w, n_in, dist, n_dist, ADSE_R(0.0));
}

adse_status_t adse_loc_step(adse_pose_t *self, adse_loc_rate_t *rate, const adse_loc_params_t *prm, adse_vec3_t u_i,
                            adse_real_t w_i, const adse_loc_bearing_t *out, int n_out, const adse_loc_bearing_t *in,
                            int n_in, const adse_loc_dist_t *dist, int n_dist, adse_real_t dt_s)
{
    adse_vec3_t in_m_w[ADSE_MAX_NEIGHBORS], p_dot;
    adse_real_t psi_dot, rho, steps, h;
    adse_pose_t q;
    adse_status_t st = ADSE_OK;
    int n, k, skipped;

    ADSE_ASSERT(self != NULL);
    check_counts(prm, out, n_out, in, n_in, dist, n_dist);
    if (adse_loc_params_check(prm) != ADSE_OK) return ADSE_E_PARAM;
    if (!isfinite(dt_s) || !(dt_s > ADSE_R(0.0))) return ADSE_E_DT;
    if (!adse_v3_isfinite(u_i) || !isfinite(w_i)) return ADSE_E_VEL_NONFINITE;
    if (n_in > ADSE_MAX_NEIGHBORS) n_in = ADSE_MAX_NEIGHBORS; /* only when assertions are off */

    in_world(in_m_w, in, n_in);
    q = *self;
    skipped = rate_core(&p_dot, &psi_dot, &rho, prm, q, u_i, w_i, out, n_out, in, in_m_w, n_in, dist, n_dist, dt_s);
    if (rate != NULL) {
        rate->p_dot = p_dot;
        rate->psi_dot = psi_dot;
    }

    /* Euler is stable on a mode lambda while h lambda < 2; rho bounds lambda
     * (sum of per-edge bounds, Weyl), so h = dt/n with n = ceil(dt rho / c). The
     * comparison is written so that a huge or NaN rho lands on the cap. */
    steps = dt_s * rho / ADSE_LOC_SUBSTEP_C;
    if (!(steps <= (adse_real_t)prm->max_substeps)) {
        n = prm->max_substeps;
        st = ADSE_W_CLAMPED;
    } else {
        n = (int)steps;
        if ((adse_real_t)n < steps) ++n;
        if (n < 1) n = 1;
    }
    h = dt_s / (adse_real_t)n;

    /* Sub-steps with the neighbours held: agent i integrates its own row only,
     * which is all the information it has within one tick. */
    for (k = 0; k < n; ++k) {
        if (k > 0)
            skipped += rate_core(&p_dot, &psi_dot, &rho, prm, q, u_i, w_i, out, n_out, in, in_m_w, n_in, dist, n_dist,
                                 dt_s);
        q.p = adse_v3_axpy(q.p, h, p_dot);
        q.psi = adse_wrap_pi(q.psi + h * psi_dot);
    }
    if (rate != NULL) rate->substeps = n;

    if (!adse_v3_isfinite(q.p) || !isfinite(q.psi)) return ADSE_W_DEGENERATE;
    *self = q;
    if (skipped > 0) st = ADSE_W_DEGENERATE;
    return st;
}
