/*
 * agent_global.c - phase 5 of the tick (agent_tick.h): dynamic average
 * consensus [31] on the global quantities of Fig. 1. First the channels whose
 * inputs are known now (lambda^p, barycenter, E); from their estimates
 * lambda-bar (11), the gradient of (12) and this agent's share of (14); then
 * the channel of (14).
 */
#include "agent_tick.h"

/* One consensus channel: our input, the states of the neighbours whose
 * messages are fresh (t->fresh, from the pass). The first tick starts the
 * estimate at our own input ([31] is robust to any start). lambda^p runs in
 * ln (adse/consensus.h, 'Log channel'). */
static void channel_step(adse_agent_t *self, const adse_params_t *prm, const adse_consensus_params_t *cp, int c,
                         const adse_tick_t *t)
{
    adse_consensus_t nbr[ADSE_MAX_NEIGHBORS];
    int k, n = 0;
    const bool log_ch = c == CH_LAMBDA_POW;
    if (!self->started) {
        if (log_ch)
            adse_consensus_init_log(&self->cons[c], t->cons_in[c], &self->lambda_pow_avg);
        else
            adse_consensus_init(&self->cons[c], t->cons_in[c]);
        self->cons_sent[c] = self->cons[c];
    }
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        if ((t->fresh & (1u << k)) != 0u && (t->cons_skip[k] & (1u << c)) == 0u) nbr[n++] = self->nbr[k].msg.cons[c];
    }
    /* the integral terms on what the neighbours hold of us (adse/agent.h, 'Broadcast') */
    if (log_ch) {
        adse_consensus_step_log_held(&self->cons[c], cp, t->cons_in[c], nbr, n, t->mv.dt_s, &self->cons_sent[c],
                                     ADSE_R(2.0) * (adse_real_t)prm->n_agents, &self->lambda_pow_avg);
    } else {
        adse_consensus_step_held(&self->cons[c], cp, t->cons_in[c], nbr, n, t->mv.dt_s, &self->cons_sent[c]);
    }
}

/* N times the average of the owners' sums is sum_edges lambda^p. The average
 * is at least our own share, which keeps a transient undershoot of the
 * estimate from making lambda-bar undefined. */
static adse_real_t lambda_bar_of(const adse_agent_t *self, const adse_params_t *prm, const adse_tick_t *t)
{
    adse_real_t avg = self->lambda_pow_avg;
    const adse_real_t own = t->lambda_pow_sum / (adse_real_t)prm->n_agents;
    if (!(avg > own)) avg = own;
    return adse_observ_lambda_bar(avg * (adse_real_t)prm->n_agents, prm->p);
}

/* (d lambda-bar / d u_i)^T over all our reciprocal edges, our frame: for (12), (14). */
static adse_vec3_t gradient(adse_agent_t *self, const adse_params_t *prm, const adse_tick_t *t)
{
    adse_vec3_t grad = adse_v3_zero();
    int k;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) {
        const adse_nbr_state_t *n = &self->nbr[k];
        bool capped = false;
        if (!n->reciprocal || !n->psi_valid) continue;
        grad = adse_v3_add(
            grad, adse_observ_grad_edge(n->beta, t->u_ij[k], t->mv.lambda_bar, prm->p, prm->lambda_floor, &capped));
        if (capped) self->counters.n_grad_capped++;
    }
    return grad;
}

/* The network sums the motion mode reads: the estimates of E (a sum of
 * non-negative shares: at least ours) and of the sum (14). */
static void network_sums(const adse_agent_t *self, const adse_params_t *prm, adse_tick_t *t)
{
    const adse_real_t n_ag = (adse_real_t)prm->n_agents;
    adse_real_t e_avg = self->cons[CH_ENERGY].x;
    if (!(e_avg > t->energy_sum / n_ag)) e_avg = t->energy_sum / n_ag;
    t->mv.grad_w_sum = self->cons[CH_GRAD_W].x * n_ag;
    t->mv.energy_sum = e_avg * n_ag;
}

void adse_agent_global(adse_agent_t *self, const adse_params_t *prm, adse_tick_t *t)
{
    int c;
    t->cons_in[CH_LAMBDA_POW] = t->lambda_pow_sum;
    t->cons_in[CH_BARY_X] = self->pose.p.x;
    t->cons_in[CH_BARY_Y] = self->pose.p.y;
    t->cons_in[CH_BARY_Z] = self->pose.p.z;
    t->cons_in[CH_GRAD_W] = ADSE_R(0.0);
    t->cons_in[CH_ENERGY] = t->energy_sum;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        if (c != CH_GRAD_W) channel_step(self, prm, c == CH_ENERGY ? &prm->cons_outer : &prm->cons, c, t);
    }
    t->mv.lambda_bar = lambda_bar_of(self, prm, t);
    t->mv.grad = adse_v3_zero();
    if ((t->uses & ADSE_MOTION_USES_GRAD) != 0u) t->mv.grad = gradient(self, prm, t);
    t->mv.r_i = adse_v3_zero();
    if ((t->uses & ADSE_MOTION_USES_NULLSPACE) != 0u) {
        /* (13)-(14): our share of d lambda-bar / d w_lambda along the rotation
         * about the estimated barycenter (all in the shared estimate frame) */
        const adse_vec3_t p_bar = adse_v3(self->cons[CH_BARY_X].x, self->cons[CH_BARY_Y].x, self->cons[CH_BARY_Z].x);
        t->mv.r_i = adse_nullspace_dir(self->pose.psi, self->pose.p, p_bar);
        t->cons_in[CH_GRAD_W] = adse_v3_dot(t->mv.grad, t->mv.r_i);
    }
    channel_step(self, prm, &prm->cons_outer, CH_GRAD_W, t);
    network_sums(self, prm, t);
}

uint8_t adse_agent_cons_channels(const adse_params_t *prm)
{
    ADSE_ASSERT(prm != NULL);
    if ((adse_motion_uses(prm->motion) & ADSE_MOTION_USES_NULLSPACE) != 0u)
        return (uint8_t)((1u << ADSE_CONS_CHANNELS) - 1u);
    return (uint8_t)(1u << CH_LAMBDA_POW);
}
