/*
 * agent_out.c - phase 8 of the tick (agent_tick.h): the message this agent
 * broadcasts and its telemetry.
 */
#include "agent_tick.h"

#include <string.h>

/* The global quantities of channel order c (internal) as named fields. */
static void globals_of(adse_agent_globals_t *g, const adse_real_t v[ADSE_CONS_CHANNELS])
{
    g->lambda_pow = v[CH_LAMBDA_POW];
    g->bary = adse_v3(v[CH_BARY_X], v[CH_BARY_Y], v[CH_BARY_Z]);
    g->grad_w = v[CH_GRAD_W];
    g->energy = v[CH_ENERGY];
}

static uint32_t sat_u32(uint64_t v) { return v > 0xFFFFFFFFull ? 0xFFFFFFFFu : (uint32_t)v; }

static void emit_nbr(const adse_agent_t *self, int k, adse_msg_t *m, adse_nbr_telemetry_t *nt)
{
    const adse_nbr_state_t *n = &self->nbr[k];
    if (n->have_bearing) {
        const int b = (int)m->n_bearings++;
        m->bearing_id[b] = self->cfg.nbr[k].id;
        m->bearing[b] = n->beta;
        m->bearing_rate[b] = n->beta_rate;
        m->chi_hat[b] = n->sfm_active ? n->sfm.chi_hat : ADSE_R(0.0);
    }
    nt->id = self->cfg.nbr[k].id;
    nt->owned = n->owner;
    nt->sfm_active = n->sfm_active;
    nt->chi_hat = n->sfm_active ? n->sfm.chi_hat : ADSE_R(0.0);
    nt->lambda = n->lambda;
    nt->energy = n->owner ? adse_energy_value(&n->energy) : ADSE_R(0.0);
    nt->psi_ij = n->psi_ij;
}

static void emit_telemetry(const adse_agent_t *self, const adse_params_t *prm, const adse_tick_t *t,
                           adse_agent_telemetry_t *tel)
{
    adse_real_t est[ADSE_CONS_CHANNELS];
    int c;
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) est[c] = self->cons[c].x;
    est[CH_LAMBDA_POW] = self->lambda_pow_avg; /* the channel runs in ln */
    globals_of(&tel->est, est);
    globals_of(&tel->share, t->cons_in);
    tel->u_F_b = t->mv.u_F;
    tel->w_F = t->mv.w_F;
    tel->n_bearings_gated = sat_u32(self->counters.n_bearings_gated);
    tel->n_bearings_unknown = sat_u32(self->counters.n_bearings_unknown);
    tel->n_nbrs = self->cfg.n_nbrs;
    tel->pose = t->pose_now;
    tel->p_dot = self->p_dot;
    tel->psi_dot = self->psi_dot;
    tel->lambda_bar = t->mv.lambda_bar;
    tel->energy = self->cons[CH_ENERGY].x * (adse_real_t)prm->n_agents;
    tel->k_E = self->motion.k_E;
    tel->w_lambda = self->motion.w_lambda;
}

void adse_agent_emit(const adse_agent_t *self, const adse_params_t *prm, const adse_tick_t *t, int64_t t_us,
                     adse_agent_output_t *out)
{
    adse_msg_t *m = &out->msg;
    int k, c;
    memset(out, 0, sizeof *out);
    out->u_cmd_b = self->motion.u_cmd_b;
    out->w_cmd = self->motion.w_cmd;
    m->sender = self->cfg.id;
    m->seq = self->seq;
    m->t_us = t_us;
    m->pose = t->pose_now;
    /* the motion, what a receiver extrapolates the estimate with (adse/agent.h, 'Latency'):
     * one rotation here instead of one per neighbour at every receiver */
    m->p_dot = adse_v3_rotz(t->pose_now.psi, t->u_i);
    m->psi_dot = t->w_i;
    m->u_b = t->u_i;
    m->w = t->w_i;
    for (k = 0; k < (int)self->cfg.n_nbrs; ++k) emit_nbr(self, k, m, &out->tel.nbr[k]);
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) m->cons[c] = self->cons[c];
    emit_telemetry(self, prm, t, &out->tel);
}
