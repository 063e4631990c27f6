/*
 * builtins.c - the built-in scenarios (paper-1..4, hold): JSON documents
 * compiled in, read by the same parser as a scenario file (scenario.c).
 */
#include "scenario.h"

#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "scenario_json.h"

/*
 * The paper's Fig. 2a is not given numerically. Ours: 6 agents in a generic
 * 3D configuration (2-3 m apart), 14 directed edges of which 5 reciprocal
 * (0-1, 1-2, 2-3, 3-4, 4-5), bearing rigid (lambda_6^B > 0, checked at load).
 * Initial estimate: the true shape scaled by 1.7 about agent 0, perturbed by
 * up to 0.4 m and 15 deg, so that every |chi-tilde(0)| >= 0.1 1/m.
 */
static const char BASE_JSON[] =
    "{"
    "\"duration_s\": 20.0, \"seed\": 1, \"tick_us\": 2000, \"frame_us\": 20000, \"log_every\": 25,"
    "\"agents\": ["
    " {\"p\": [0.0, 0.0, 1.0],  \"psi_deg\": 0,    \"p_hat0\": [0.3, -0.2, 1.9],  \"psi_hat0_deg\": 10},"
    " {\"p\": [2.0, 0.4, 1.3],  \"psi_deg\": 35,   \"p_hat0\": [3.4, 1.1, 2.0],   \"psi_hat0_deg\": 25},"
    " {\"p\": [1.4, 2.2, 0.7],  \"psi_deg\": -60,  \"p_hat0\": [2.6, 3.9, 1.3],   \"psi_hat0_deg\": -45},"
    " {\"p\": [-0.9, 1.8, 1.6], \"psi_deg\": 100,  \"p_hat0\": [-1.7, 2.8, 2.9],  \"psi_hat0_deg\": 115},"
    " {\"p\": [-1.6, -0.6, 0.9],\"psi_deg\": 170,  \"p_hat0\": [-2.4, -1.3, 1.4], \"psi_hat0_deg\": 160},"
    " {\"p\": [0.6, -2.0, 1.5], \"psi_deg\": -130, \"p_hat0\": [1.3, -3.6, 2.4],  \"psi_hat0_deg\": -118}"
    "],"
    "\"edges\": [[0,1],[1,0],[1,2],[2,1],[2,3],[3,2],[3,4],[4,3],[4,5],[5,4],"
    "            [0,2],[3,0],[5,0],[1,5],[2,4],[5,3]],"
    "\"sensors\": {\"bearing_noise_deg\": 0.0, \"velocity_noise_mps\": 0.0, \"fov_half_angle_deg\": 0.0},"
    "\"link\": {\"latency_ticks\": 1, \"loss\": 0.0, \"duplicate\": 0.0},"
    "\"integrator\": {\"rtol\": 1e-6, \"atol\": 1e-8}"
    "}";

/*
 * The paper's Fig. 2b (desired bearing formation of Sect. V-B) is not given
 * numerically either. Ours, for the same 16 edges: the initial shape with
 * four agents moved by 0.3-0.42 m (0: +x +z, 1: +y -z, 3: +x, 4: -z, 5: +x +y;
 * 2 stays), yaws as at the start; bearing rigid (lambda_6^B = 0.031, checked
 * at load), e_F(0) = 0.70. A gentle primary task, as in the paper's case 3:
 * the formation motion alone does not excite the SfM observers enough.
 */
static const char FORMATION_JSON[] = "["
                                     " {\"p\": [0.3, 0.0, 1.3],   \"psi_deg\": 0},"
                                     " {\"p\": [2.0, 0.7, 1.0],   \"psi_deg\": 35},"
                                     " {\"p\": [1.4, 2.2, 0.7],   \"psi_deg\": -60},"
                                     " {\"p\": [-0.6, 1.8, 1.6],  \"psi_deg\": 100},"
                                     " {\"p\": [-1.6, -0.6, 0.6], \"psi_deg\": 170},"
                                     " {\"p\": [0.9, -1.7, 1.5],  \"psi_deg\": -130}"
                                     "]";

/*
 * field-1 (issue 12): paper-1's team under a real camera and a real radio at
 * once: 0.5 deg of bearing noise (stated to the agents), 5% outliers, every
 * robot in view detected, a 60 deg half-angle field of view (the agents yaw
 * toward their neighbours: adse/agent.h, 'Field of view'), a 50 Hz broadcast
 * with 20 +- 5 ms of latency (stated) and 30% loss, per-agent clocks (+-1 s,
 * +-200 ppm), and a randomised initial estimate. consensus_k_i 5 for the
 * 50 Hz broadcast (adse/consensus.h, 'Stability of held states'). The
 * broadcast is one 64-byte frame (codec/frame/adse_frame.h): the pose and
 * some of the items, 25.6 kbit/s per agent.
 * field-1-random: the same with paper-2's random motion, the comparison.
 */
static const char FIELD_JSON[] =
    "{"
    "\"sensors\": {\"bearing_noise_deg\": 0.5, \"velocity_noise_mps\": 0.0, \"fov_half_angle_deg\": 60.0,"
    "            \"outlier_fraction\": 0.05, \"detect_all\": true},"
    "\"link\": {\"latency_s\": 0.02, \"jitter_s\": 0.005, \"loss\": 0.3, \"frame_mtu\": 64},"
    "\"clocks\": {\"offset_s\": 1.0, \"drift_ppm\": 200.0},"
    "\"randomize\": {\"p_hat0_sigma_m\": 0.1, \"psi_hat0_sigma_deg\": 3.0},"
    "\"params\": {\"broadcast_period_us\": 20000, \"link_latency_us\": 20000, \"consensus_k_i\": 5.0,"
    "           \"consensus_k_i_outer\": 5.0}"
    "}";

typedef struct {
    const char *name;
    const char *motion;
    const char *description;
    double duration_s;      /* 0: the base's */
    const char *extra_json; /* NULL: the base; else an object whose sections replace the base's */
} builtin_t;

/*
 * paper-4 starts (15) at w_lambda(t0) = 0, the default: with the excitation and
 * the settling of E (adse/formation.h) the start does not matter (t_conv_s
 * 1.418 s from 0.6). The formation runs last 30 s: the gradient law's final
 * approach has rate ~ k_F lambda_6^B = 0.12 1/s.
 */
static const builtin_t BUILTINS[] = {
    {"paper-1", "active", "Sect. V-A case 1: unconstrained active scale estimation, law (12)", 0.0, NULL},
    {"paper-2", "random", "Sect. V-A case 2: random motion at the same constant speed norm", 0.0, NULL},
    {"paper-3", "formation", "Sect. V-B case 3: bearing formation control only", 30.0, NULL},
    {"paper-4", "formation-active", "Sect. V-B case 4: formation control + null-space active perception (13)-(16)",
     30.0, NULL},
    {"hold", "hold", "static team: localization from the initial estimate, no motion (no scale)", 0.0, NULL},
    {"field-1", "active",
     "paper-1's team with a real camera and radio: 0.5 deg noise, 5% outliers, 60 deg field of view, 50 Hz "
     "broadcast, 20 +- 5 ms, 30% loss, own clocks",
     0.0, FIELD_JSON},
    {"field-1-random", "random", "field-1 with paper-2's random motion (the comparison)", 0.0, FIELD_JSON},
};
#define N_BUILTINS (sizeof BUILTINS / sizeof BUILTINS[0])

static const char *const BUILTIN_NAMES[] = {"paper-1", "paper-2", "paper-3",        "paper-4",
                                            "hold",    "field-1", "field-1-random", NULL};

const char *const *hs_scenario_builtin_names(void) { return BUILTIN_NAMES; }

static const builtin_t *find_builtin(const char *name)
{
    size_t k;
    for (k = 0; k < N_BUILTINS; ++k) {
        if (strcmp(BUILTINS[k].name, name) == 0) return &BUILTINS[k];
    }
    return NULL;
}

const char *hs_scenario_builtin_description(const char *name)
{
    const builtin_t *b = find_builtin(name);
    return b ? b->description : NULL;
}

/* Built-in = base configuration + name, motion and description. */
static json_t *builtin_doc(const builtin_t *b)
{
    json_error_t je;
    json_t *root = json_loads(BASE_JSON, 0, &je);
    if (root == NULL) return NULL;
    json_object_set_new(root, "name", json_string(b->name));
    json_object_set_new(root, "description", json_string(b->description));
    json_object_set_new(root, "motion", json_string(b->motion));
    if (b->duration_s > 0.0) json_object_set_new(root, "duration_s", json_real(b->duration_s));
    if (strncmp(b->motion, "formation", 9) == 0) {
        json_t *f = json_loads(FORMATION_JSON, 0, &je);
        if (f == NULL) {
            json_decref(root);
            return NULL;
        }
        json_object_set_new(root, "formation", f);
    }
    if (b->extra_json != NULL) {
        json_t *f = json_loads(b->extra_json, 0, &je);
        if (f == NULL || json_object_update(root, f) != 0) {
            json_decref(f);
            json_decref(root);
            return NULL;
        }
        json_decref(f);
    }
    return root;
}

int hs_scenario_load_builtin(hs_scenario_t *sc, const char *name, char *err, size_t errlen)
{
    const builtin_t *b = find_builtin(name);
    json_error_t je;
    if (b == NULL) {
        snprintf(err, errlen,
                 "scenario '%s': unknown built-in scenario (expected one of: paper-1, paper-2, paper-3, paper-4, hold, "
                 "field-1, field-1-random; "
                 "see 'host_sim list', or pass a JSON file with --scenario-file)",
                 name);
        return -1;
    }
    memset(&je, 0, sizeof je);
    snprintf(je.text, sizeof je.text, "internal error: the built-in base JSON does not parse");
    return hs_scenario_parse_doc(sc, builtin_doc(b), &je, name, err, errlen);
}

json_t *hs_scenario_builtin_doc(const char *name)
{
    const builtin_t *b = find_builtin(name);
    return b ? builtin_doc(b) : NULL;
}
