/*
 * summary.h - a run's results as summary.json and as the one line host_sim
 * run prints (keys: host_sim/README.md).
 */
#ifndef HS_SUMMARY_H
#define HS_SUMMARY_H

#include <stdint.h>
#include <stdio.h>
#include "scenario.h"
#include "world.h"

/* summary.json to f (the caller closes it): 0, or -1 when a write failed. */
int hs_write_summary(FILE *f, const hs_scenario_t *sc, uint64_t seed, const hs_result_t *r);

/* "NAME seed N: t_conv_s ..., rtf ...x -> OUT" */
void hs_print_result(FILE *f, const hs_scenario_t *sc, const hs_result_t *r, const char *out);

#endif /* HS_SUMMARY_H */
