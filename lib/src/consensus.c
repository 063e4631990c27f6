/* consensus.c - PI dynamic average consensus (Freeman, Yang, Lynch, CDC 2006; design.md [31]). */
#include <math.h>
#include <stdbool.h>
#include "adse/consensus.h"

adse_status_t adse_consensus_params_check(const adse_consensus_params_t *prm, adse_real_t dt_s, int max_degree)
{
    adse_real_t mu_max, damp;

    ADSE_ASSERT(prm != NULL);
    if (prm == NULL) return ADSE_E_PARAM;
    if (!isfinite(dt_s) || !(dt_s > ADSE_R(0.0))) return ADSE_E_DT;
    /* gamma > 0 is what pulls the average of x onto the average of r; gamma = 0
     * would leave the average of x frozen at its initial value. */
    if (!isfinite(prm->gamma) || !(prm->gamma > ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!isfinite(prm->k_p) || !(prm->k_p >= ADSE_R(0.0))) return ADSE_E_PARAM;
    if (!isfinite(prm->k_i) || !(prm->k_i >= ADSE_R(0.0))) return ADSE_E_PARAM;
    if (max_degree < 0) return ADSE_E_PARAM;

    /* Laplacian eigenvalues lie in [0, 2 max_degree] (Gershgorin). Per mode mu,
     * Euler maps s to 1 + dt s; with z^2 + (a dt - 2) z + (1 - a dt + b dt^2),
     * a = gamma + k_p mu, b = k_i^2 mu^2, Jury asks |1 - a dt + b dt^2| < 1 and
     * 4 - 2 a dt + b dt^2 > 0. dt b < a is a convex quadratic in mu, negative at
     * mu = 0, so checking it at mu_max covers the whole range; a dt < 2 at
     * mu_max bounds the rest (and the mu = 0 mode, 1 - gamma dt). */
    mu_max = ADSE_R(2.0) * (adse_real_t)max_degree;
    damp = prm->gamma + prm->k_p * mu_max;
    if (!(dt_s * damp < ADSE_R(2.0))) return ADSE_E_PARAM;
    if (!(dt_s * prm->k_i * prm->k_i * mu_max * mu_max < damp)) return ADSE_E_PARAM;
    return ADSE_OK;
}

/* c^k and sum_{n<k} c^n by doubling, without the cancellation of (1 - c^k) / (1 - c). */
static void geometric(adse_real_t c, int k, adse_real_t *ck, adse_real_t *sum)
{
    adse_real_t p = c, sp = ADSE_R(1.0); /* c^m, sum_{n<m} c^n for m = 2^j */
    adse_real_t r = ADSE_R(1.0), sr = ADSE_R(0.0);
    for (; k > 0; k >>= 1) {
        if ((k & 1) != 0) {
            sr += r * sp;
            r *= p;
        }
        sp *= ADSE_R(1.0) + p;
        p *= p;
    }
    *ck = r;
    *sum = sr;
}

/* One (d, mu) mode over one hold (consensus.h, 'Held states'): the 2x2 map
 * [[p11, p12], [-q, 1]] of (x, z) from one broadcast to the next, and Jury's
 * test on it, written so that the slow modes (mu -> 0, eigenvalues -> 1)
 * do not cancel: with S = sum_{n<K} c^n, 1 - p11 = dt S (gamma + k_p mu),
 * p12 = dt S k_i mu, q = K dt k_i mu; det < 1 is 1 - p11 > p12 q, and
 * P(1) = p12 q >= 0 holds by the signs. */
static bool hold_mode_stable(const adse_consensus_params_t *prm, adse_real_t dt_s, int hold, adse_real_t d,
                             adse_real_t mu)
{
    adse_real_t ck, sum;
    geometric(ADSE_R(1.0) - dt_s * (prm->gamma + prm->k_p * d), hold, &ck, &sum);
    {
        const adse_real_t one_m_p11 = dt_s * sum * (prm->gamma + prm->k_p * mu);
        const adse_real_t p12q = dt_s * sum * prm->k_i * mu * (adse_real_t)hold * dt_s * prm->k_i * mu;
        const adse_real_t p11 = ADSE_R(1.0) - one_m_p11, det = p11 + p12q;
        return one_m_p11 > p12q && det > ADSE_R(-1.0) && ADSE_R(2.0) + p11 + det > ADSE_R(0.0);
    }
}

adse_status_t adse_consensus_hold_check(const adse_consensus_params_t *prm, adse_real_t dt_s, int hold_ticks,
                                        int max_degree)
{
    int d, k;
    const adse_status_t st = adse_consensus_params_check(prm, dt_s, max_degree);
    if (st != ADSE_OK) return st;
    if (hold_ticks < 1 || hold_ticks > ADSE_CONSENSUS_HOLD_MAX) return ADSE_E_PARAM;
    for (d = 1; d <= max_degree; ++d) {
        for (k = 1; k <= ADSE_CONSENSUS_HOLD_GRID; ++k) {
            const adse_real_t mu = ADSE_R(2.0) * (adse_real_t)d * (adse_real_t)k /
                                   (adse_real_t)ADSE_CONSENSUS_HOLD_GRID;
            if (!hold_mode_stable(prm, dt_s, hold_ticks, (adse_real_t)d, mu)) return ADSE_E_PARAM;
        }
    }
    return ADSE_OK;
}

void adse_consensus_init(adse_consensus_t *c, adse_real_t x0)
{
    ADSE_ASSERT(c != NULL);
    c->x = x0;
    c->z = ADSE_R(0.0);
}

void adse_consensus_step(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t r,
                         const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s)
{
    const adse_consensus_t now = *c;
    adse_consensus_step_held(c, prm, r, nbrs, n_nbrs, dt_s, &now);
}

/* [31] on one channel, the input term gamma * pull given: Laplacian rows sum_j
 * (x - x_j), and the integral ones on our broadcast state `sent`. */
static void pi_step(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t pull,
                    const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s, const adse_consensus_t *sent)
{
    adse_real_t sx = ADSE_R(0.0), sx_sent = ADSE_R(0.0), sz_sent = ADSE_R(0.0), x_dot, z_dot;
    int j;
    for (j = 0; j < n_nbrs; ++j) {
        sx += c->x - nbrs[j].x;
        sx_sent += sent->x - nbrs[j].x;
        sz_sent += sent->z - nbrs[j].z;
    }
    /* Both rates from the old (x, z): plain Euler. */
    x_dot = prm->gamma * pull - prm->k_p * sx + prm->k_i * sz_sent;
    z_dot = -prm->k_i * sx_sent;
    c->x += dt_s * x_dot;
    c->z += dt_s * z_dot;
}

void adse_consensus_step_held(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t r,
                              const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s, const adse_consensus_t *sent)
{
    ADSE_ASSERT(c != NULL && prm != NULL && sent != NULL);
    ADSE_ASSERT(n_nbrs >= 0 && (n_nbrs == 0 || nbrs != NULL));
    /* [31] PI estimator: x' = gamma (r - x) - k_p L x + k_i L z, z' = -k_i L x.
     * Symmetric L makes sum_i z_i invariant, hence avg(x)' = gamma (avg r - avg x)
     * whatever the initial x, z. */
    pi_step(c, prm, r - c->x, nbrs, n_nbrs, dt_s, sent);
}

adse_real_t adse_consensus_log_value(const adse_consensus_t *c)
{
    adse_real_t y;
    ADSE_ASSERT(c != NULL);
    y = c->x;
    if (y > ADSE_CONSENSUS_LOG_MAX) y = ADSE_CONSENSUS_LOG_MAX;
    if (y < -ADSE_CONSENSUS_LOG_MAX) y = -ADSE_CONSENSUS_LOG_MAX;
    return ADSE_EXP(y);
}

void adse_consensus_init_log(adse_consensus_t *c, adse_real_t r, adse_real_t *value)
{
    ADSE_ASSERT(c != NULL && value != NULL);
    c->x = r > ADSE_R(0.0) ? ADSE_LOG(r) : ADSE_R(0.0);
    c->z = ADSE_R(0.0);
    *value = adse_consensus_log_value(c);
}

int adse_consensus_log_substeps(adse_real_t gamma_dt, adse_real_t ratio)
{
    const adse_real_t x = gamma_dt * ratio / ADSE_CONSENSUS_LOG_SLOPE;
    adse_real_t n;
    if (!(x > ADSE_R(1.0))) return 1; /* the usual case, without the floor */
    n = ADSE_FLOOR(x);
    if (n < x) n += ADSE_R(1.0); /* the least n with x / n <= 1 */
    return n > (adse_real_t)ADSE_CONSENSUS_LOG_SUBSTEPS_MAX ? ADSE_CONSENSUS_LOG_SUBSTEPS_MAX : (int)n;
}

/* r e^{-y} clipped to ratio_max, compared before the division (no overflow); 0 for r <= 0 */
static adse_real_t clipped_ratio(adse_real_t r, adse_real_t value, adse_real_t ratio_max)
{
    if (!(r > ADSE_R(0.0))) return ADSE_R(0.0);
    return r >= ratio_max * value ? ratio_max : r / value;
}

void adse_consensus_step_log_held(adse_consensus_t *c, const adse_consensus_params_t *prm, adse_real_t r,
                                  const adse_consensus_t *nbrs, int n_nbrs, adse_real_t dt_s,
                                  const adse_consensus_t *sent, adse_real_t ratio_max, adse_real_t *value)
{
    adse_real_t ratio, h;
    int n, s;
    ADSE_ASSERT(c != NULL && prm != NULL && sent != NULL && value != NULL && ratio_max > ADSE_R(1.0));
    ADSE_ASSERT(n_nbrs >= 0 && (n_nbrs == 0 || nbrs != NULL));
    /* n sub-steps with the neighbours held, each of input slope <= 1, each taking
     * the ratio anew ('Log channel', 'Team size'); n = 1 in the usual case */
    ratio = clipped_ratio(r, *value, ratio_max);
    n = adse_consensus_log_substeps(prm->gamma * dt_s, ratio);
    h = dt_s / (adse_real_t)n;
    for (s = 0; s < n; ++s) {
        if (s > 0) ratio = clipped_ratio(r, adse_consensus_log_value(c), ratio_max);
        pi_step(c, prm, ratio - ADSE_R(1.0), nbrs, n_nbrs, h, sent);
    }
    *value = adse_consensus_log_value(c);
}
