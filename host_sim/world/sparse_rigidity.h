/*
 * sparse_rigidity.h - infinitesimal bearing rigidity of a framework of any
 * size (scenario load, generators), by a sparse rank test.
 *
 * The world-frame bearing rigidity matrix B^W (3|E| x 4N: the blocks of
 * adse/rigidity.h, columns [p_1 .. p_N, psi_1 .. psi_N]) always has the five
 * trivial motions in its null space: three translations, the scaling about
 * the centroid and the rotation about z (every p_k rotated, every psi_k + 1).
 * The framework is infinitesimally bearing rigid (IBR) iff rank B^W = 4N - 5.
 *
 * Scale-invariant: positions are first normalized, q_k = (p_k - c) / s with
 * c the centroid and s the RMS distance to it, so B^W of a framework scaled or
 * translated is the same matrix; the rank tolerance is relative (tol_rel times
 * the largest column 2-norm of B^W).
 *
 * Method: SuiteSparse (Debian libsuitesparse-dev). The rank is SuiteSparseQR's
 * rank-revealing sparse QR of B^W (a column whose remaining 2-norm falls to the
 * tolerance is dead); when the rank is short, one non-trivial null-space vector
 * comes from inverse iteration with CHOLMOD's sparse Cholesky factor of
 * B^T B + sigma I (sigma = 1e-9 of its largest diagonal entry), orthogonal to
 * the trivial motions, and names the agents it moves most. Cost: the QR and the
 * factorization are sparse (fill depends on the graph; a 1000-agent 6-nearest
 * graph takes about 0.4 s on this 2-core machine: make bench-rigidity), memory O(fill).
 * Deterministic: the same input gives the same result.
 */
#ifndef HS_SPARSE_RIGIDITY_H
#define HS_SPARSE_RIGIDITY_H

#include <stddef.h>

/* A directed sensing edge between agents of any index: i measures the bearing of j. */
typedef struct {
    int i, j;
} hs_pair_t;

typedef enum {
    HS_RIG_RIGID = 0,  /* IBR: rank = 4N - 5 */
    HS_RIG_NOT_RIGID,  /* rank < 4N - 5: extra_dof and the movers say where */
    HS_RIG_COINCIDENT, /* agents agent_a < agent_b at one position (relative to s) */
    HS_RIG_BAD_INPUT,  /* n < 2, no edge, an edge out of range or i == j, a non-finite value */
    HS_RIG_FAILED      /* out of memory or a SuiteSparse failure: msg says which */
} hs_rig_status_t;

#define HS_RIG_MOVERS 3
/* Default tolerance: a dead column has a remaining norm below 1e-8 of the largest column norm. */
#define HS_RIG_TOL_DEFAULT 1e-8
/* Two agents closer than this (relative to the RMS distance to the centroid) coincide. */
#define HS_RIG_COINCIDE_REL 1e-9

/* Every field is set on every path (-1 / 0 where it does not apply). */
typedef struct {
    hs_rig_status_t status;
    int n_agents, n_edges;
    int rank;                          /* numerical rank of B^W; -1 when not computed */
    int rank_ibr;                      /* 4N - 5 */
    int extra_dof;                     /* rank_ibr - rank: degrees of freedom beyond the trivial five (0 when rigid) */
    int agent_a, agent_b;              /* the coincident pair, else -1 */
    int n_movers;                      /* agents named in mover[] */
    int mover[HS_RIG_MOVERS];          /* agents the non-trivial motion moves most, most first */
    double mover_share[HS_RIG_MOVERS]; /* their share of its squared norm, [0, 1] */
    double scale_m;                    /* s: RMS distance to the centroid [m]; 0 if not computed */
    char msg[320];                     /* one sentence for the user: what was found */
} hs_rig_result_t;

/*
 * Analyse the framework (p_w[n], psi_rad[n]) with the n_edges edges. tol_rel in
 * (0, 1e-2]; anything else is HS_RIG_BAD_INPUT. Returns 0 when rigid, -1
 * otherwise; *res is filled on every path. Reentrant; allocates and frees.
 */
int hs_rigidity_check(hs_rig_result_t *res, const double (*p_w)[3], const double *psi_rad, int n,
                      const hs_pair_t *edges, int n_edges, double tol_rel);

#endif /* HS_SPARSE_RIGIDITY_H */
