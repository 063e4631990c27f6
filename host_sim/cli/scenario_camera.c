/*
 * scenario_camera.c - the real-camera fields of a scenario's "sensors" object
 * and its "randomize" object (scenario_json.h; host_sim/README.md documents
 * both). Everything here is drawn from the run's seed: same seed, same bytes.
 */
#include <stdio.h>
#include <string.h>

#include "scenario_json.h"

#define HS_DEG (3.14159265358979323846 / 180.0)

static int parse_occlusion(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *o, size_t k)
{
    static const char *const keys[] = {"agent", "target", "from_s", "duration_s", NULL};
    char where[64], f[96];
    long long ll;
    double t0 = 0.0, dur = 0.0;
    snprintf(where, sizeof where, "sensors.occlusions[%zu]", k);
    if (!json_is_object(o)) return hs_json_fail(c, where, "is %s, expected an object", hs_json_type_name(o));
    if (hs_json_check_keys(c, o, where, keys)) return -1;
    snprintf(f, sizeof f, "%s.agent", where);
    if (hs_json_get_int(c, o, "agent", f, 0, sc->n_agents - 1, &ll, true)) return -1;
    sc->occlusion[k].agent = (int)ll;
    snprintf(f, sizeof f, "%s.target", where);
    if (hs_json_get_int(c, o, "target", f, 0, sc->n_agents - 1, &ll, true)) return -1;
    sc->occlusion[k].target = (int)ll;
    snprintf(f, sizeof f, "%s.from_s", where);
    if (hs_json_get_num(c, o, "from_s", f, 0.0, 1e6, &t0, true)) return -1;
    snprintf(f, sizeof f, "%s.duration_s", where);
    if (hs_json_get_num(c, o, "duration_s", f, 0.0, 1e6, &dur, true)) return -1;
    sc->occlusion[k].from_us = (int64_t)(t0 * 1e6 + 0.5);
    sc->occlusion[k].until_us = (int64_t)((t0 + dur) * 1e6 + 0.5);
    return 0;
}

int hs_scenario_parse_camera(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *sensors)
{
    json_t *occ = json_object_get(sensors, "occlusions");
    size_t k;
    if (hs_json_get_num(c, sensors, "outlier_fraction", "sensors.outlier_fraction", 0.0, 0.5, &sc->outlier_fraction,
                        false))
        return -1;
    if (hs_json_get_num(c, sensors, "frame_dropout", "sensors.frame_dropout", 0.0, 0.9, &sc->frame_dropout, false))
        return -1;
    if (hs_json_get_bool(c, sensors, "detect_all", "sensors.detect_all", &sc->detect_all)) return -1;
    if (occ == NULL) return 0;
    if (!json_is_array(occ))
        return hs_json_fail(c, "sensors.occlusions", "is %s, expected an array", hs_json_type_name(occ));
    if (json_array_size(occ) > HS_MAX_OCCLUSIONS) {
        return hs_json_fail(c, "sensors.occlusions", "has %zu entries, at most %d are supported", json_array_size(occ),
                            HS_MAX_OCCLUSIONS);
    }
    for (k = 0; k < json_array_size(occ); ++k) {
        if (parse_occlusion(c, sc, json_array_get(occ, k), k)) return -1;
    }
    sc->n_occlusions = (int)json_array_size(occ);
    return 0;
}

int hs_scenario_parse_randomize(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = {"p_hat0_sigma_m", "psi_hat0_sigma_deg", NULL};
    json_t *o = json_object_get(root, "randomize");
    double d = 0.0;
    if (o == NULL) return 0;
    if (!json_is_object(o)) return hs_json_fail(c, "randomize", "is %s, expected an object", hs_json_type_name(o));
    if (hs_json_check_keys(c, o, "randomize", keys)) return -1;
    if (hs_json_get_num(c, o, "p_hat0_sigma_m", "randomize.p_hat0_sigma_m", 0.0, 10.0, &sc->p_hat0_sigma_m, false))
        return -1;
    if (hs_json_get_num(c, o, "psi_hat0_sigma_deg", "randomize.psi_hat0_sigma_deg", 0.0, 180.0, &d, false)) return -1;
    sc->psi_hat0_sigma_rad = d * HS_DEG;
    return 0;
}

int hs_scenario_parse_clocks(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root)
{
    static const char *const keys[] = {"offset_s", "drift_ppm", NULL};
    json_t *o = json_object_get(root, "clocks");
    if (o == NULL) return 0;
    if (!json_is_object(o)) return hs_json_fail(c, "clocks", "is %s, expected an object", hs_json_type_name(o));
    if (hs_json_check_keys(c, o, "clocks", keys)) return -1;
    if (hs_json_get_num(c, o, "offset_s", "clocks.offset_s", 0.0, 1000.0, &sc->clock_offset_s, false)) return -1;
    return hs_json_get_num(c, o, "drift_ppm", "clocks.drift_ppm", 0.0, 1e4, &sc->clock_drift_ppm, false);
}
