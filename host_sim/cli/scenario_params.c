/*
 * scenario_params.c - the "params" object of a scenario: the agent
 * parameters (adse_params_t) a scenario may override (see scenario_json.h).
 */
#include "scenario_json.h"

int hs_scenario_parse_params(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = { "k_L", "k_d", "alpha", "h", "p", "k_nu", "nu_star", "k_lambda",
                                        "consensus_gamma", "consensus_gamma_outer", "consensus_k_p", "consensus_k_i",
                                        "predict_bearings",
                                        "random_turn", "lambda_floor", "chi_min", "chi_max", "k_F", "u_F_max", "k_w", "gamma",
                                        "k_lambda_w", "w_lambda_max", "w_lambda0", "E_lo", "E_hi", NULL };
    json_t *o = json_object_get(root, "params");
    adse_params_t *p = &sc->params;
    double d;
    if (o == NULL) return 0;
    if (!json_is_object(o)) return hs_json_fail(c, "params", "is %s, expected an object", hs_json_type_name(o));
    if (hs_json_check_keys(c, o, "params", keys)) return -1;
#define NUM(key, lo, hi, dst) \
    do { d = (double)(dst); if (hs_json_get_num(c, o, key, "params." key, lo, hi, &d, false)) return -1; dst = (adse_real_t)d; } while (0)
    NUM("k_L", 0.0, 1e4, p->loc.k_L);
    NUM("k_d", 0.0, 1e3, p->loc.k_d);
    NUM("alpha", 1e-6, 1e4, p->sfm.alpha);
    NUM("h", 1e-6, 1e4, p->sfm.h);
    NUM("p", -50.0, -0.1, p->p);
    NUM("k_nu", 0.0, 1e3, p->active.k_nu);
    NUM("nu_star", 1e-4, 100.0, p->active.nu_star);
    NUM("k_lambda", 0.0, 1e3, p->active.k_lambda);
    NUM("consensus_gamma", 1e-3, 1e3, p->cons.gamma);
    NUM("consensus_gamma_outer", 1e-3, 1e3, p->cons_outer.gamma);
    NUM("consensus_k_p", 0.0, 1e3, p->cons.k_p);
    NUM("consensus_k_i", 0.0, 1e3, p->cons.k_i);
    /* k_p and k_i are shared by both consensus gain sets */
    p->cons_outer.k_p = p->cons.k_p;
    p->cons_outer.k_i = p->cons.k_i;
    NUM("random_turn", 0.0, 100.0, p->random_turn);
    NUM("lambda_floor", 1e-12, 1.0, p->lambda_floor);
    NUM("chi_min", 1e-6, 100.0, p->sfm.chi_min);
    NUM("chi_max", 1e-6, 1e3, p->sfm.chi_max);
    NUM("k_F", 1e-6, 1e3, p->k_F);
    NUM("u_F_max", 1e-3, 100.0, p->u_F_max);
    NUM("k_w", 1e-6, 1e3, p->nullspace.k_w);
    NUM("gamma", 1e-9, 1e3, p->nullspace.gamma);
    NUM("k_lambda_w", 1e-9, 1e3, p->nullspace.k_lambda);
    NUM("w_lambda_max", 1e-6, 100.0, p->nullspace.w_max);
    NUM("w_lambda0", -100.0, 100.0, p->nullspace.w0);
    NUM("E_lo", 0.0, 1e3, p->E_lo);
    NUM("E_hi", 1e-12, 1e3, p->E_hi);
#undef NUM
    if (!(p->E_hi > p->E_lo)) {
        return hs_json_fail(c, "params.E_hi", "value %g is not above E_lo = %g (k_E of (16) maps [E_lo, E_hi] to [0, 1])",
                    (double)p->E_hi, (double)p->E_lo);
    }
    if (hs_json_get_bool(c, o, "predict_bearings", "params.predict_bearings", &p->predict_bearings)) return -1;
    return 0;
}

