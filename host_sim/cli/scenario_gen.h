/*
 * scenario_gen.h - seeded scenario generators: a scenario's "generate" object
 * (host_sim/README.md, "Generated teams") becomes its "agents" and "edges".
 *
 * Layouts: random in a box with a minimum separation, grid, circle, sphere,
 * positions from a CSV file. Graphs: k-nearest, disk radius, ring, complete,
 * an edge list from a CSV file. The team is built for any N on the host
 * (hs_gen_build); only the expansion into a scenario (hs_gen_expand) checks it
 * against this build's ADSE_MAX_AGENTS and ADSE_MAX_NEIGHBORS. Same document
 * and seed, same team, bit for bit.
 */
#ifndef HS_SCENARIO_GEN_H
#define HS_SCENARIO_GEN_H

#include <jansson.h>
#include <stdint.h>

#include "scenario_json.h"
#include "sparse_rigidity.h"

typedef struct {
    int n;
    double (*p)[3];  /* true positions [m], world frame */
    double *psi_rad; /* true yaws */
    int n_edges;
    hs_pair_t *edge;       /* directed sensing edges, sorted by (i, j), no repeats */
    double estimate_scale; /* p_hat0 = estimate_scale * p, psi_hat0 = psi */
} hs_gen_team_t;

/*
 * Build the team that gen (a "generate" object; field names in messages start
 * with "generate.") describes, drawing from seed unless gen gives its own.
 * Relative CSV paths are read from the directory of c->source. 0, or -1 with
 * the message in c (t then holds nothing to free).
 */
int hs_gen_build(hs_json_ctx_t *c, json_t *gen, uint64_t seed, hs_gen_team_t *t);
void hs_gen_free(hs_gen_team_t *t);

/* Largest number of distinct neighbours (sensed or sensing) of one agent, and that agent. */
int hs_gen_max_degree(const hs_gen_team_t *t, int *agent);

/*
 * root's "generate" object (if any) replaced by the "agents" and "edges" it
 * generates, after the checks against this build's limits; root without
 * "generate" is left alone. 0, or -1 with the message in c.
 */
int hs_gen_expand(hs_json_ctx_t *c, json_t *root);

#endif /* HS_SCENARIO_GEN_H */
