/*
 * scenario_json.h - inside the scenario parser (scenario.c, scenario_params.c,
 * builtins.c): typed, range-checked reads of a jansson document, each failure
 * a message naming the source, the field, the value and what was expected.
 * Every reader returns 0, or -1 after the first failure (later ones keep it).
 */
#ifndef HS_SCENARIO_JSON_H
#define HS_SCENARIO_JSON_H

#include <jansson.h>
#include <stdbool.h>
#include <stddef.h>
#include "scenario.h"

#define HS_DEG (3.14159265358979323846 / 180.0)

typedef struct {
    const char *source; /* the file, or the built-in's name */
    char *buf;          /* the message */
    size_t len;
    int failed;
} hs_json_ctx_t;

int hs_json_fail(hs_json_ctx_t *c, const char *field, const char *fmt, ...);
/* "an object", "a number", ... */
const char *hs_json_type_name(const json_t *v);
/* Keys allowed in obj (NULL-terminated); anything else is a typo worth reporting. */
int hs_json_check_keys(hs_json_ctx_t *c, json_t *obj, const char *where, const char *const *allowed);
/* obj[key] into *out when present (or required): a number in [lo, hi]; field names it in messages. */
int hs_json_get_num(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, double lo, double hi,
                    double *out, bool required);
int hs_json_get_int(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, long long lo, long long hi,
                    long long *out, bool required);
/* obj[key]: required, 3 finite numbers within +-1e4 m. */
int hs_json_get_vec3(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, double out[3]);
int hs_json_get_bool(hs_json_ctx_t *c, json_t *obj, const char *key, const char *field, bool *out);

/* root's "params" object (when present) over sc->params (scenario_params.c): keys,
 * types, ranges from lib's parameter table. */
int hs_scenario_parse_params(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root);
/* adse_params_check over the finished sc->params; the message names the row to blame. */
int hs_scenario_check_params(hs_json_ctx_t *c, const hs_scenario_t *sc);
/* The real-camera fields of "sensors" (outliers, detect_all, dropout, occlusions), and
 * root's "randomize" object (scenario_camera.c). */
int hs_scenario_parse_camera(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *sensors);
int hs_scenario_parse_randomize(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root);
/* "clocks": every agent's own clock, offset and drift drawn per seed (host_sim/world/clock.h). */
int hs_scenario_parse_clocks(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *root);
/* The "link" object (NULL: absent, the defaults) into sc->link (scenario_link.c); needs sc->tick_us
 * and sc->n_agents. */
int hs_scenario_parse_link(hs_json_ctx_t *c, hs_scenario_t *sc, json_t *link);
/* Rows a scenario sets through its own fields (n_agents, motion, tick_us), not in "params". */
bool hs_param_is_scenario_level(adse_param_id_t id);

/* Parse a loaded document (root may be NULL: je then says why) into sc and release it (scenario.c). */
int hs_scenario_parse_doc(hs_scenario_t *sc, json_t *root, const json_error_t *je, const char *source, char *err,
                          size_t errlen);

#endif /* HS_SCENARIO_JSON_H */
