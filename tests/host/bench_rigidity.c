/*
 * bench_rigidity.c - make bench-rigidity: the time of the sparse bearing-rigidity test
 * (host_sim/world/sparse_rigidity.c) on generated teams, random in a box at a constant
 * density with a minimum separation, 6-nearest graphs (scenario_gen.c). Printed, not asserted.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adse_bench.h"
#include "scenario_gen.h"
#include "sparse_rigidity.h"

int main(void)
{
    static const int sizes[] = {6, 60, 600, 1000};
    size_t s;
    printf("== bench: sparse bearing-rigidity test (SuiteSparseQR rank), random layout, 6-nearest graph ==\n");
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        const int n = sizes[s];
        const double side = 3.0 * cbrt((double)n); /* about one agent per 27 m^3 */
        char doc[512], err[512];
        double t[5];
        hs_json_ctx_t c = {"bench", err, sizeof err, 0};
        hs_gen_team_t team;
        hs_rig_result_t r;
        json_t *g;
        int k;
        snprintf(doc, sizeof doc,
                 "{\"n_agents\": %d, \"seed\": 1, \"layout\": {\"kind\": \"random\", \"box_m\": [%g, %g, %g], "
                 "\"min_sep_m\": 1.0}, \"graph\": {\"kind\": \"knn\", \"k\": %d}}",
                 n, side, side, side, n > 6 ? 6 : 3);
        g = json_loads(doc, 0, NULL);
        if (g == NULL || hs_gen_build(&c, g, 1, &team) != 0) {
            fprintf(stderr, "bench_rigidity: %s\n", err);
            return 1;
        }
        json_decref(g);
        for (k = 0; k < 5; ++k) {
            const double t0 = adse_bench_now_s();
            (void)hs_rigidity_check(&r, (const double(*)[3])team.p, team.psi_rad, team.n, team.edge, team.n_edges,
                                    HS_RIG_TOL_DEFAULT);
            t[k] = adse_bench_now_s() - t0;
        }
        qsort(t, 5, sizeof t[0], adse_bench_by_double);
        printf("N = %4d, %5d edges: %s; %.2f ms (median of 5; min %.2f, max %.2f)\n", n, team.n_edges,
               r.status == HS_RIG_RIGID ? "rigid" : r.msg, 1e3 * t[2], 1e3 * t[0], 1e3 * t[4]);
        hs_gen_free(&team);
    }
    return 0;
}
