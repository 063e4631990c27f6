/*
 * sparse_rigidity.c - the sparse bearing-rigidity test (see sparse_rigidity.h).
 */
#include "sparse_rigidity.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <SuiteSparseQR_C.h>
#include <cholmod.h>

typedef SuiteSparse_long ss_long;

#define N_TRIVIAL 5
#define INVIT_SWEEPS 40

static void result_init(hs_rig_result_t *r, int n, int n_edges)
{
    int k;
    memset(r, 0, sizeof *r);
    r->status = HS_RIG_FAILED;
    r->n_agents = n;
    r->n_edges = n_edges;
    r->rank = -1;
    r->rank_ibr = n >= 2 ? 4 * n - 5 : 0;
    r->agent_a = r->agent_b = -1;
    for (k = 0; k < HS_RIG_MOVERS; ++k) r->mover[k] = -1;
}

static int fail(hs_rig_result_t *r, hs_rig_status_t st, const char *what)
{
    r->status = st;
    snprintf(r->msg, sizeof r->msg, "%s", what);
    return -1;
}

static int check_input(hs_rig_result_t *r, const double (*p)[3], const double *psi, int n, const hs_pair_t *e,
                       int n_edges, double tol_rel)
{
    int k;
    if (n < 2 || n_edges < 1 || p == NULL || psi == NULL || e == NULL)
        return fail(r, HS_RIG_BAD_INPUT, "expected at least 2 agents and 1 edge");
    if (!(tol_rel > 0.0 && tol_rel <= 1e-2)) return fail(r, HS_RIG_BAD_INPUT, "tolerance outside (0, 1e-2]");
    for (k = 0; k < n; ++k) {
        if (!isfinite(p[k][0]) || !isfinite(p[k][1]) || !isfinite(p[k][2]) || !isfinite(psi[k])) {
            r->agent_a = k;
            snprintf(r->msg, sizeof r->msg, "agent %d has a non-finite position or yaw", k);
            r->status = HS_RIG_BAD_INPUT;
            return -1;
        }
    }
    for (k = 0; k < n_edges; ++k) {
        if (e[k].i < 0 || e[k].j < 0 || e[k].i >= n || e[k].j >= n || e[k].i == e[k].j) {
            snprintf(r->msg, sizeof r->msg, "edge %d (%d, %d) does not name two different agents in [0, %d]", k, e[k].i,
                     e[k].j, n - 1);
            r->status = HS_RIG_BAD_INPUT;
            return -1;
        }
    }
    return 0;
}

/* q_k = (p_k - c) / s; returns s (0 when every agent is at the centroid). */
static double normalize(double *q, const double (*p)[3], int n)
{
    double c[3] = {0.0, 0.0, 0.0}, s2 = 0.0;
    int k, a;
    for (k = 0; k < n; ++k)
        for (a = 0; a < 3; ++a) c[a] += p[k][a] / n;
    for (k = 0; k < n; ++k)
        for (a = 0; a < 3; ++a) {
            q[3 * k + a] = p[k][a] - c[a];
            s2 += q[3 * k + a] * q[3 * k + a];
        }
    s2 = sqrt(s2 / n);
    if (s2 > 0.0)
        for (k = 0; k < 3 * n; ++k) q[k] /= s2;
    return s2;
}

typedef struct {
    double x;
    int k;
} keyed_t;

static int by_x(const void *a, const void *b)
{
    const keyed_t *u = a, *w = b;
    if (u->x != w->x) return u->x < w->x ? -1 : 1;
    return u->k < w->k ? -1 : (u->k > w->k);
}

static double dist(const double *q, int i, int j)
{
    const double dx = q[3 * j] - q[3 * i], dy = q[3 * j + 1] - q[3 * i + 1], dz = q[3 * j + 2] - q[3 * i + 2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Some pair closer than HS_RIG_COINCIDE_REL (the lowest (a, b) of those): sorted by x, a sweep. O(N log N). */
static int coincident(const double *q, int n, int *a_out, int *b_out)
{
    keyed_t *ord = malloc((size_t)n * sizeof *ord);
    int k, m, found = 0;
    if (ord == NULL) return -1;
    for (k = 0; k < n; ++k) {
        ord[k].x = q[3 * k];
        ord[k].k = k;
    }
    qsort(ord, (size_t)n, sizeof *ord, by_x);
    for (k = 0; k < n; ++k) {
        for (m = k + 1; m < n && ord[m].x - ord[k].x <= HS_RIG_COINCIDE_REL; ++m) {
            const int a = ord[k].k < ord[m].k ? ord[k].k : ord[m].k, b = ord[k].k < ord[m].k ? ord[m].k : ord[k].k;
            if (dist(q, a, b) <= HS_RIG_COINCIDE_REL && (!found || a < *a_out || (a == *a_out && b < *b_out))) {
                *a_out = a;
                *b_out = b;
                found = 1;
            }
        }
    }
    free(ord);
    return found;
}

/* B^W at q (3 rows per edge, 21 entries) as a CHOLMOD sparse matrix; NULL when out of memory. */
static cholmod_sparse *build_b(const double *q, const double *psi, int n, const hs_pair_t *e, int n_edges,
                               cholmod_common *cc)
{
    cholmod_triplet *t = cholmod_l_allocate_triplet(((size_t)3 * (size_t)n_edges), ((size_t)4 * (size_t)n),
                                                    ((size_t)21 * (size_t)n_edges), 0, CHOLMOD_REAL, cc);
    cholmod_sparse *b;
    ss_long *ti, *tj;
    double *tx;
    int k, r, c;
    if (t == NULL) return NULL;
    ti = t->i;
    tj = t->j;
    tx = t->x;
    for (k = 0; k < n_edges; ++k) {
        const int i = e[k].i, j = e[k].j;
        const double cs = cos(psi[i]), sn = sin(psi[i]), d = dist(q, i, j);
        /* R_i^T = Rz(-psi_i); beta = R_i^T bw; d beta / d p_j = (R_i^T - beta bw^T) / d; d / d psi_i = -S beta */
        const double rt[3][3] = {{cs, sn, 0.0}, {-sn, cs, 0.0}, {0.0, 0.0, 1.0}};
        double bw[3], beta[3];
        for (r = 0; r < 3; ++r) bw[r] = (q[3 * j + r] - q[3 * i + r]) / d;
        for (r = 0; r < 3; ++r) beta[r] = rt[r][0] * bw[0] + rt[r][1] * bw[1] + rt[r][2] * bw[2];
        for (r = 0; r < 3; ++r) {
            for (c = 0; c < 3; ++c) {
                const double m = (rt[r][c] - beta[r] * bw[c]) / d;
                ti[t->nnz] = 3 * k + r, tj[t->nnz] = 3 * i + c, tx[t->nnz++] = -m;
                ti[t->nnz] = 3 * k + r, tj[t->nnz] = 3 * j + c, tx[t->nnz++] = m;
            }
        }
        ti[t->nnz] = 3 * k, tj[t->nnz] = 3 * n + i, tx[t->nnz++] = beta[1];
        ti[t->nnz] = 3 * k + 1, tj[t->nnz] = 3 * n + i, tx[t->nnz++] = -beta[0];
        ti[t->nnz] = 3 * k + 2, tj[t->nnz] = 3 * n + i, tx[t->nnz++] = 0.0;
    }
    b = cholmod_l_triplet_to_sparse(t, (size_t)t->nnz, cc);
    cholmod_l_free_triplet(&t, cc);
    return b;
}

/* The largest column 2-norm of a CSC matrix. */
static double max_col_norm(const cholmod_sparse *a)
{
    const ss_long *cp = a->p;
    const double *x = a->x;
    double best = 0.0;
    size_t c;
    ss_long k;
    for (c = 0; c < a->ncol; ++c) {
        double s = 0.0;
        for (k = cp[c]; k < cp[c + 1]; ++k) s += x[k] * x[k];
        if (s > best) best = s;
    }
    return sqrt(best);
}

/* Orthonormal basis (columns of t, 4N x 5, column-major) of the trivial motions at q. */
static void trivial_basis(double *t, const double *q, int n)
{
    const size_t len = ((size_t)4 * (size_t)n);
    int v, w, k, pass;
    memset(t, 0, N_TRIVIAL * len * sizeof *t);
    for (k = 0; k < n; ++k) {
        t[0 * len + ((size_t)3 * (size_t)k)] = 1.0;                              /* translation x */
        t[1 * len + ((size_t)3 * (size_t)k + (size_t)1)] = 1.0;                  /* translation y */
        t[2 * len + ((size_t)3 * (size_t)k + (size_t)2)] = 1.0;                  /* translation z */
        memcpy(&t[3 * len + ((size_t)3 * (size_t)k)], &q[3 * k], 3 * sizeof *q); /* scaling about the centroid */
        t[4 * len + ((size_t)3 * (size_t)k)] = -q[3 * k + 1];                    /* rotation about z */
        t[4 * len + ((size_t)3 * (size_t)k + (size_t)1)] = q[3 * k];
        t[4 * len + ((size_t)3 * (size_t)n + (size_t)k)] = 1.0;
    }
    for (v = 0; v < N_TRIVIAL; ++v) {
        double *a = &t[(size_t)v * len], nrm = 0.0;
        for (pass = 0; pass < 2; ++pass) {
            for (w = 0; w < v; ++w) {
                const double *b = &t[(size_t)w * len];
                double dot = 0.0;
                size_t i;
                for (i = 0; i < len; ++i) dot += a[i] * b[i];
                for (i = 0; i < len; ++i) a[i] -= dot * b[i];
            }
        }
        for (k = 0; k < 4 * n; ++k) nrm += a[k] * a[k];
        nrm = sqrt(nrm);
        for (k = 0; k < 4 * n && nrm > 0.0; ++k) a[k] /= nrm;
    }
}

/* x <- x minus its trivial part, then x / |x|; returns |x| before the scaling. */
static double deflate(double *x, const double *t, int n)
{
    const size_t len = ((size_t)4 * (size_t)n);
    double nrm = 0.0;
    size_t i;
    int v;
    for (v = 0; v < N_TRIVIAL; ++v) {
        const double *b = &t[(size_t)v * len];
        double dot = 0.0;
        for (i = 0; i < len; ++i) dot += x[i] * b[i];
        for (i = 0; i < len; ++i) x[i] -= dot * b[i];
    }
    for (i = 0; i < len; ++i) nrm += x[i] * x[i];
    nrm = sqrt(nrm);
    for (i = 0; i < len && nrm > 0.0; ++i) x[i] /= nrm;
    return nrm;
}

/* K = B^T B + sigma I (upper triangle stored), sigma = 1e-9 of its largest diagonal entry. */
static cholmod_sparse *normal_matrix(cholmod_sparse *b, cholmod_common *cc)
{
    cholmod_sparse *bt = cholmod_l_transpose(b, 2, cc), *k = NULL, *eye = NULL, *ks = NULL, *out = NULL;
    double alpha[2] = {1.0, 0.0}, beta[2] = {0.0, 0.0}, dmax = 0.0;
    size_t c;
    if (bt != NULL) k = cholmod_l_aat(bt, NULL, 0, 1, cc);
    if (k != NULL) eye = cholmod_l_speye(k->nrow, k->ncol, CHOLMOD_REAL, cc);
    if (eye != NULL) {
        const ss_long *cp = k->p, *ri = k->i;
        const double *x = k->x;
        ss_long m;
        for (c = 0; c < k->ncol; ++c)
            for (m = cp[c]; m < cp[c + 1]; ++m)
                if ((size_t)ri[m] == c && x[m] > dmax) dmax = x[m];
        beta[0] = 1e-9 * dmax;
        ks = cholmod_l_add(k, eye, alpha, beta, 1, 1, cc);
    }
    if (ks != NULL) out = cholmod_l_copy(ks, 1, 1, cc);
    cholmod_l_free_sparse(&bt, cc);
    cholmod_l_free_sparse(&k, cc);
    cholmod_l_free_sparse(&eye, cc);
    cholmod_l_free_sparse(&ks, cc);
    return out;
}

/* A unit non-trivial null-space vector of B into v (4N) by inverse iteration; -1 on a CHOLMOD failure. */
static int null_vector(double *v, cholmod_sparse *b, const double *t, int n, cholmod_common *cc)
{
    cholmod_sparse *k = normal_matrix(b, cc);
    cholmod_factor *l = NULL;
    cholmod_dense *x = NULL;
    uint64_t s = 0x9e3779b97f4a7c15u;
    int it, i, rc = -1;
    if (k != NULL) l = cholmod_l_analyze(k, cc);
    if (l != NULL && cholmod_l_factorize(k, l, cc)) x = cholmod_l_zeros(k->nrow, 1, CHOLMOD_REAL, cc);
    if (x != NULL) {
        double *xv = x->x;
        for (i = 0; i < 4 * n; ++i) { /* a fixed pseudo-random start: same input, same vector */
            s = s * 6364136223846793005u + 1442695040888963407u;
            xv[i] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
        }
        (void)deflate(xv, t, n);
        for (it = 0; it < INVIT_SWEEPS; ++it) {
            cholmod_dense *y = cholmod_l_solve(CHOLMOD_A, l, x, cc);
            if (y == NULL) break;
            memcpy(xv, y->x, ((size_t)4 * (size_t)n) * sizeof *xv);
            cholmod_l_free_dense(&y, cc);
            if (!(deflate(xv, t, n) > 0.0)) break;
        }
        if (it == INVIT_SWEEPS) {
            memcpy(v, xv, ((size_t)4 * (size_t)n) * sizeof *v);
            rc = 0;
        }
    }
    cholmod_l_free_dense(&x, cc);
    cholmod_l_free_factor(&l, cc);
    cholmod_l_free_sparse(&k, cc);
    return rc;
}

/* The agents v moves most: share of |v|^2 (position and yaw entries) per agent, top HS_RIG_MOVERS. */
static void movers(hs_rig_result_t *r, const double *v, int n)
{
    int k, m;
    r->n_movers = 0;
    for (k = 0; k < n; ++k) {
        const double w = v[3 * k] * v[3 * k] + v[3 * k + 1] * v[3 * k + 1] + v[3 * k + 2] * v[3 * k + 2] +
                         v[3 * n + k] * v[3 * n + k];
        for (m = r->n_movers; m > 0 && w > r->mover_share[m - 1]; --m) {
            if (m < HS_RIG_MOVERS) {
                r->mover[m] = r->mover[m - 1];
                r->mover_share[m] = r->mover_share[m - 1];
            }
        }
        if (m < HS_RIG_MOVERS) {
            r->mover[m] = k;
            r->mover_share[m] = w;
            if (r->n_movers < HS_RIG_MOVERS) r->n_movers++;
        }
    }
}

static void not_rigid_msg(hs_rig_result_t *r)
{
    size_t len;
    int k;
    len = (size_t)snprintf(r->msg, sizeof r->msg,
                           "not infinitesimally bearing rigid: rank %d of B^W, expected 4N - 5 = %d: %d degree%s of "
                           "freedom beyond the 5 trivial ones (translation, scale, rotation about z)",
                           r->rank, r->rank_ibr, r->extra_dof, r->extra_dof == 1 ? "" : "s");
    for (k = 0; k < r->n_movers && len < sizeof r->msg; ++k) {
        len += (size_t)snprintf(r->msg + len, sizeof r->msg - len, "%s agent %d (%.0f%%)",
                                k == 0 ? "; a non-trivial motion moves most" : ",", r->mover[k],
                                100.0 * r->mover_share[k]);
    }
}

/* Rank of B (and, when short, the movers). */
static int rank_test(hs_rig_result_t *r, const double *q, const double *psi, int n, const hs_pair_t *e, int n_edges,
                     double tol_rel)
{
    cholmod_common cc;
    cholmod_sparse *b;
    double *work = NULL;
    ss_long rank;
    cholmod_l_start(&cc);
    cc.print = 0;
    b = build_b(q, psi, n, e, n_edges, &cc);
    if (b == NULL) {
        cholmod_l_finish(&cc);
        return fail(r, HS_RIG_FAILED, "out of memory for the rigidity matrix");
    }
    rank = SuiteSparseQR_C(SPQR_ORDERING_DEFAULT, tol_rel * max_col_norm(b), 0, 0, b, NULL, NULL, NULL, NULL, NULL,
                           NULL, NULL, NULL, NULL, &cc);
    if (rank < 0) {
        cholmod_l_free_sparse(&b, &cc);
        cholmod_l_finish(&cc);
        return fail(r, HS_RIG_FAILED, "SuiteSparseQR failed on the rigidity matrix");
    }
    r->rank = (int)rank;
    r->extra_dof = r->rank_ibr - r->rank;
    if (r->extra_dof <= 0) {
        r->extra_dof = 0;
        r->status = HS_RIG_RIGID;
        snprintf(r->msg, sizeof r->msg, "infinitesimally bearing rigid (rank %d = 4N - 5)", r->rank);
    } else {
        r->status = HS_RIG_NOT_RIGID;
        work = malloc((size_t)(N_TRIVIAL + 1) * ((size_t)4 * (size_t)n) * sizeof *work);
        if (work != NULL) {
            trivial_basis(work, q, n);
            if (null_vector(work + (size_t)N_TRIVIAL * ((size_t)4 * (size_t)n), b, work, n, &cc) == 0)
                movers(r, work + (size_t)N_TRIVIAL * ((size_t)4 * (size_t)n), n);
        }
        free(work);
        not_rigid_msg(r);
    }
    cholmod_l_free_sparse(&b, &cc);
    cholmod_l_finish(&cc);
    return r->status == HS_RIG_RIGID ? 0 : -1;
}

int hs_rigidity_check(hs_rig_result_t *res, const double (*p_w)[3], const double *psi_rad, int n,
                      const hs_pair_t *edges, int n_edges, double tol_rel)
{
    double *q;
    int a = -1, b = -1, found, rc;
    result_init(res, n, n_edges);
    if (check_input(res, p_w, psi_rad, n, edges, n_edges, tol_rel)) return -1;
    q = malloc(((size_t)3 * (size_t)n) * sizeof *q);
    if (q == NULL) return fail(res, HS_RIG_FAILED, "out of memory for the rigidity check");
    res->scale_m = normalize(q, p_w, n);
    found = res->scale_m > 0.0 ? coincident(q, n, &a, &b) : 1;
    if (found != 0) {
        free(q);
        if (found < 0) return fail(res, HS_RIG_FAILED, "out of memory for the rigidity check");
        res->agent_a = a >= 0 ? a : 0;
        res->agent_b = b >= 0 ? b : 1;
        res->status = HS_RIG_COINCIDENT;
        snprintf(res->msg, sizeof res->msg,
                 "agents %d and %d coincide (closer than %g of the team's RMS distance to its centroid, %g m): "
                 "their bearing is undefined",
                 res->agent_a, res->agent_b, HS_RIG_COINCIDE_REL, res->scale_m);
        return -1;
    }
    rc = rank_test(res, q, psi_rad, n, edges, n_edges, tol_rel);
    free(q);
    return rc;
}
