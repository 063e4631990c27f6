/*
 * summary.c - summary.json and the result line (see summary.h).
 */
#include "summary.h"

#include <jansson.h>
#include <math.h>

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

/* The link model's counters (host_sim/README.md "summary.json"). */
static json_t *link_counts(const hs_link_counts_t *c, int n)
{
    json_t *o = json_object(), *held = json_array();
    int i;
#define COUNT(key, v) json_object_set_new(o, key, json_integer((json_int_t)(v)))
    COUNT("frames_offered", c->offered);
    COUNT("bytes_sent", c->bytes_sent);
    COUNT("frames_dropped_bandwidth", c->dropped_bw);
    COUNT("frames_silenced", c->silenced);
    COUNT("sent", c->sent);
    COUNT("lost", c->lost);
    COUNT("lost_outage", c->lost_outage);
    COUNT("duplicated", c->duplicated);
    COUNT("delivered", c->delivered);
    COUNT("reordered", c->reordered);
    COUNT("superseded", c->superseded);
    COUNT("outages", c->outages);
    COUNT("reboots", c->reboots);
#undef COUNT
    json_object_set_new(o, "max_delivered_age_s", json_real((double)c->max_age_us * 1e-6));
    for (i = 0; i < n; ++i) json_array_append_new(held, json_real((double)c->held_age_max_us[i] * 1e-6));
    json_object_set_new(o, "held_age_max_s", held);
    return o;
}

int hs_write_summary(FILE *f, const hs_scenario_t *sc, uint64_t seed, const hs_result_t *r)
{
    json_t *o = json_object(), *chi = json_object();
    int e, rc;
    json_object_set_new(o, "scenario", json_string(sc->name));
    json_object_set_new(o, "seed", json_integer((json_int_t)seed));
    json_object_set_new(o, "duration_s", json_real(r->sim_s));
    json_object_set_new(o, "t_conv_s", r->t_conv_s >= 0.0 ? json_real(r->t_conv_s) : json_null());
    json_object_set_new(o, "t_scale_1pct_s", r->t_scale_1pct_s >= 0.0 ? json_real(r->t_scale_1pct_s) : json_null());
    json_object_set_new(o, "lambda_bar_mean", num_or_null(r->lambda_bar_mean));
    json_object_set_new(o, "lambda_min_mean", num_or_null(r->lambda_min_mean));
    json_object_set_new(o, "e_L_final", num_or_null(r->e_L_final));
    json_object_set_new(o, "e_F_final", num_or_null(r->e_F_final));
    json_object_set_new(o, "k_E_final_max", json_real(r->k_E_final_max));
    json_object_set_new(o, "w_lambda_final_max", json_real(r->w_lambda_final_max));
    {
        json_t *ce = json_object();
        json_object_set_new(ce, "lambda_bar", num_or_null(r->cons_err_lambda_bar));
        json_object_set_new(ce, "E", num_or_null(r->cons_err_E));
        json_object_set_new(ce, "barycenter", num_or_null(r->cons_err_barycenter));
        json_object_set_new(ce, "grad_w", num_or_null(r->cons_err_grad_w));
        json_object_set_new(o, "consensus_err_final", ce);
    }
    json_object_set_new(o, "lambda6B_min", num_or_null(r->lambda6B_min));
    json_object_set_new(o, "scale_err_final", num_or_null(r->scale_err_final));
    json_object_set_new(o, "wall_s", json_real(r->wall_s));
    json_object_set_new(o, "rtf", json_real(r->rtf));
    for (e = 0; e < r->n_recip; ++e) json_object_set_new(chi, r->edge_name[e], json_real(r->chi_tilde_final[e]));
    json_object_set_new(o, "chi_tilde_final", chi);
    json_object_set_new(o, "frames", json_integer((json_int_t)r->n_frames));
    json_object_set_new(o, "msgs_sent", json_integer((json_int_t)r->n_msgs_sent));
    json_object_set_new(o, "msgs_lost", json_integer((json_int_t)r->n_msgs_lost));
    json_object_set_new(o, "msgs_duplicated", json_integer((json_int_t)r->n_msgs_duplicated));
    json_object_set_new(o, "msgs_rejected", json_integer((json_int_t)r->n_msgs_rejected));
    json_object_set_new(o, "msgs_delivered", json_integer((json_int_t)r->n_msgs_delivered));
    json_object_set_new(o, "msg_age_min_us", json_integer((json_int_t)r->msg_age_min_us));
    json_object_set_new(o, "msg_age_max_us", json_integer((json_int_t)r->msg_age_max_us));
    json_object_set_new(o, "warning_ticks", json_integer((json_int_t)r->n_warn_ticks));
    json_object_set_new(o, "stale_ticks", json_integer((json_int_t)r->n_stale_ticks));
    json_object_set_new(o, "outliers_injected", json_integer((json_int_t)r->n_outliers_injected));
    json_object_set_new(o, "bearings_gated", json_integer((json_int_t)r->n_bearings_gated));
    json_object_set_new(o, "bearings_unknown", json_integer((json_int_t)r->n_bearings_unknown));
    json_object_set_new(o, "link", link_counts(&r->link, sc->n_agents));
    rc = json_dumpf(o, f, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(9));
    json_decref(o);
    return rc;
}

void hs_print_result(FILE *f, const hs_scenario_t *sc, const hs_result_t *r, const char *out)
{
    char conv[32] = "never";
    if (r->t_conv_s >= 0.0) snprintf(conv, sizeof conv, "%.3f", r->t_conv_s);
    fprintf(f,
            "%s seed %llu: t_conv_s %s, lambda_bar_mean %.4g, e_L_final %.3g, scale_err_final %.3g, "
            "lambda6B_min %.3g, rtf %.0fx -> %s\n",
            sc->name, (unsigned long long)sc->seed, conv, r->lambda_bar_mean, r->e_L_final, r->scale_err_final,
            r->lambda6B_min, r->rtf, out);
}
