/*
 * scenario_gen_int.h - inside the generators (scenario_gen.c, scenario_gen_graph.c).
 */
#ifndef HS_SCENARIO_GEN_INT_H
#define HS_SCENARIO_GEN_INT_H

#include "scenario_gen.h"

#define HS_GEN_GRAPHS "\"knn\", \"disk\", \"ring\", \"complete\", \"csv\""

/*
 * The numeric rows of the CSV file named by obj's "path" (relative: to the
 * directory of c->source): min_cols to max_cols numbers per row, separated by
 * commas; blank lines, lines starting with '#' and a first line that does not
 * start with a number (a header) are skipped. *vals (row-major, max_cols per
 * row, NaN where a row is shorter; the caller's to free) and *rows on success.
 */
int hs_gen_read_csv(hs_json_ctx_t *c, json_t *obj, const char *field, int min_cols, int max_cols, double **vals,
                    int *rows);
/* The number of rows hs_gen_read_csv would read (for a team sized by its positions file). */
int hs_gen_count_csv(hs_json_ctx_t *c, json_t *obj, const char *field, int *rows);
/* The graph of t's positions that graph (a "generate.graph" object) describes into t->edge. */
int hs_gen_graph(hs_json_ctx_t *c, json_t *graph, hs_gen_team_t *t);

#endif /* HS_SCENARIO_GEN_INT_H */
