/*
 * json_out.h - JSON for people: `host_sim show` prints scenario documents with
 * the shortest decimal that reads back as the same number (0.1, not
 * 0.10000000000000001), short arrays and objects on one line.
 */
#ifndef HS_JSON_OUT_H
#define HS_JSON_OUT_H

#include <jansson.h>
#include <stdio.h>

/* The shortest %.Ng (N = 1..17) of v that strtod reads back as v, with ".0" added to an integral value;
 * float_prec: round-trip through float instead of double (a float parameter's shortest form). */
void hs_json_shortest(double v, int float_prec, char *buf, size_t len);

/* v, indented by two spaces per level, one line per member where the inline form is long; newline at the end.
 * 0, or -1 when out of memory. */
int hs_json_print(FILE *f, json_t *v);

#endif /* HS_JSON_OUT_H */
