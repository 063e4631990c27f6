/*
 * test_localize.c - agent i's row of the localization filter (6) (adse/localize.h).
 *
 *  - the bearing part of adse_loc_rate is k_L times the gradient of
 *    sum_edges beta_hat . beta_meas (central finite differences, in double,
 *    of a bearing function written here from (2), independent of lib);
 *  - the distance part is -k_d grad (|p_ij|^2 - d^2)^2 / 4 and descends;
 *  - the whole team of 6 agents, synchronous updates at dt = 2 ms, k_L = 100:
 *    static (nominal and short distances) and moving with feed-forward.
 */
#include "adse_test.h"
#include "adse/params.h"
#include "adse/localize.h"
#include "team.h"

#define NA 6
#define NE 12
#define DT ADSE_R(0.002)

/* ------------------------------------------------------------ the framework */
typedef struct {
    int i, j;
} edge_t;
/* Directed edges; (0,1), (2,3), (4,5) reciprocal, every agent has out edges
 * (its yaw is observable) and 12 edges give 24 >= 4N - 5 = 19 constraints. */
static const edge_t EDGES[NE] = {
    {0, 1}, {1, 0}, {2, 3}, {3, 2}, {4, 5}, {5, 4}, {1, 2}, {3, 4}, {5, 0}, {0, 2}, {2, 4}, {3, 5},
};
/* Generic 3D positions [m] (pairwise distances 0.9 .. 2.9 m) and yaws [rad]. */
static const double P0[NA][3] = {
    {0.0, 0.0, 0.0}, {1.6, 0.3, 0.4}, {0.9, 1.5, -0.3}, {-0.7, 1.2, 0.6}, {-1.1, -0.4, -0.2}, {0.4, -1.3, 0.5},
};
static const double PSI0[NA] = {0.3, -1.2, 2.0, 0.7, -2.6, 1.4};

typedef struct {
    double p[NA][3];
    double psi[NA];
} truth_t;

static truth_t truth_scaled(double s)
{
    truth_t t;
    int i, k;
    for (i = 0; i < NA; ++i) {
        for (k = 0; k < 3; ++k) t.p[i][k] = s * P0[i][k];
        t.psi[i] = PSI0[i];
    }
    return t;
}

/* (2) in double (tests/support/team.h): Rz(psi)^T (pj - pi) / |pj - pi|. */
static adse_vec3_t true_bearing(const truth_t *t, int i, int j)
{
    double b[3];
    adse_team_bearing(b, t->p[i], t->psi[i], t->p[j]);
    return adse_team_v3(b);
}

static double true_dist(const truth_t *t, int i, int j) { return adse_team_dist(t->p[i], t->p[j]); }

static bool has_edge(int i, int j)
{
    int e;
    for (e = 0; e < NE; ++e)
        if (EDGES[e].i == i && EDGES[e].j == j) return true;
    return false;
}

static double est_dist(const adse_pose_t *q, int i, int j)
{
    const adse_vec3_t r = adse_v3_sub(q[j].p, q[i].p);
    return sqrt((double)r.x * (double)r.x + (double)r.y * (double)r.y + (double)r.z * (double)r.z);
}

/* e_L = |beta_G(q_hat) - beta_G(q)| over the directed edges. */
static double bearing_error(const adse_pose_t *q, const truth_t *t)
{
    double s = 0.0;
    int e, k;
    for (e = 0; e < NE; ++e) {
        const int i = EDGES[e].i, j = EDGES[e].j;
        double pi[3], pj[3], bh[3], b[3];
        pi[0] = (double)q[i].p.x;
        pi[1] = (double)q[i].p.y;
        pi[2] = (double)q[i].p.z;
        pj[0] = (double)q[j].p.x;
        pj[1] = (double)q[j].p.y;
        pj[2] = (double)q[j].p.z;
        adse_team_bearing(bh, pi, (double)q[i].psi, pj);
        adse_team_bearing(b, t->p[i], t->psi[i], t->p[j]);
        for (k = 0; k < 3; ++k) s += (bh[k] - b[k]) * (bh[k] - b[k]);
    }
    return sqrt(s);
}

/* Max relative error of all 15 estimated inter-agent distances (scale_err of design.md 6). */
static double scale_error(const adse_pose_t *q, const truth_t *t)
{
    double m = 0.0;
    int i, j;
    for (i = 0; i < NA; ++i)
        for (j = i + 1; j < NA; ++j) m = fmax(m, fabs(est_dist(q, i, j) / true_dist(t, i, j) - 1.0));
    return m;
}

/* Max error of the relative yaws psi_j - psi_i (BC fixes them, not the absolute yaw). */
static double yaw_error(const adse_pose_t *q, const truth_t *t)
{
    double m = 0.0, e;
    int i;
    for (i = 1; i < NA; ++i) {
        e = ((double)q[i].psi - (double)q[0].psi) - (t->psi[i] - t->psi[0]);
        e = atan2(sin(e), cos(e));
        m = fmax(m, fabs(e));
    }
    return m;
}

/*
 * One synchronous team step: every agent's inputs come from the previous
 * estimates (held neighbours), true bearings of t, exact distances on the
 * reciprocal edges. u, w: the agents' own velocities (may be NULL = 0).
 * Returns the largest sub-step count used; *n_clamped counts ADSE_W_CLAMPED.
 */
static int team_step(adse_pose_t *q, const truth_t *t, const adse_vec3_t *u, const adse_real_t *w,
                     const adse_loc_params_t *prm, adse_real_t dt, int *n_clamped)
{
    adse_pose_t old[NA];
    int i, e, max_sub = 0;
    for (i = 0; i < NA; ++i) old[i] = q[i];
    for (i = 0; i < NA; ++i) {
        adse_loc_bearing_t out[ADSE_MAX_NEIGHBORS], in[ADSE_MAX_NEIGHBORS];
        adse_loc_dist_t dist[ADSE_MAX_NEIGHBORS];
        adse_loc_rate_t rate;
        adse_status_t st;
        int n_out = 0, n_in = 0, n_dist = 0;
        for (e = 0; e < NE; ++e) {
            const int a = EDGES[e].i, b = EDGES[e].j;
            if (a == i) {
                out[n_out].nbr = old[b];
                out[n_out].beta_meas = true_bearing(t, i, b);
                out[n_out].age_s = ADSE_R(0.0);
                ++n_out;
                if (has_edge(b, a)) {
                    dist[n_dist].p_nbr = old[b].p;
                    dist[n_dist].d = (adse_real_t)true_dist(t, a, b);
                    dist[n_dist].age_s = ADSE_R(0.0);
                    ++n_dist;
                }
            }
            if (b == i) {
                in[n_in].nbr = old[a];
                in[n_in].beta_meas = true_bearing(t, a, i);
                in[n_in].age_s = ADSE_R(0.0);
                ++n_in;
            }
        }
        st = adse_loc_step(&q[i], &rate, prm, u ? u[i] : adse_v3_zero(), w ? w[i] : ADSE_R(0.0), out, n_out, in, n_in,
                           dist, n_dist, dt);
        assert_true(st == ADSE_OK || st == ADSE_W_CLAMPED);
        if (st == ADSE_W_CLAMPED) ++*n_clamped;
        if (rate.substeps > max_sub) max_sub = rate.substeps;
    }
    return max_sub;
}

/* The paper's k_L, k_d (the table's defaults), with room for the close pairs and
 * long ticks these tests stress: d_min 0.05 m, up to 64 sub-steps. */
static adse_loc_params_t paper_params(void)
{
    adse_loc_params_t p = adse_loc_params_paper();
    p.d_min = ADSE_R(0.05);
    p.max_substeps = 64;
    return p;
}

/* Wrong start: scale s_est times the truth, rotated by 0.5 rad about z and
 * shifted (gauge freedom, must not matter), shape perturbed by up to
 * +-shape (relative to the scale of the truth), yaws by up to +-0.3 rad. */
static void wrong_start(adse_pose_t *q, const truth_t *t, double s_est, double shape, adse_test_rng_t *rng)
{
    const double c = cos(0.5), s = sin(0.5);
    const double size = true_dist(t, 0, 1);
    int i;
    for (i = 0; i < NA; ++i) {
        const double x = t->p[i][0] + shape * size * adse_test_rng_range(rng, -1.0, 1.0);
        const double y = t->p[i][1] + shape * size * adse_test_rng_range(rng, -1.0, 1.0);
        const double z = t->p[i][2] + shape * size * adse_test_rng_range(rng, -1.0, 1.0);
        q[i].p = adse_v3((adse_real_t)(s_est * (c * x - s * y) + 0.3), (adse_real_t)(s_est * (s * x + c * y) - 0.2),
                         (adse_real_t)(s_est * z + 0.1));
        q[i].psi = (adse_real_t)(t->psi[i] + 0.5 + adse_test_rng_range(rng, -0.3, 0.3));
    }
}

/* ------------------------------------------------------------ gradients */

/* f = sum_out beta_hat_ij . m_ij + sum_in beta_hat_ki . m_ki, as a function of (p_i, psi_i). */
static double align_obj(const double x[4], const adse_loc_bearing_t *out, int n_out, const adse_loc_bearing_t *in,
                        int n_in)
{
    double f = 0.0, b[3], pn[3];
    int e;
    for (e = 0; e < n_out; ++e) {
        pn[0] = (double)out[e].nbr.p.x;
        pn[1] = (double)out[e].nbr.p.y;
        pn[2] = (double)out[e].nbr.p.z;
        adse_team_bearing(b, x, x[3], pn);
        f += b[0] * (double)out[e].beta_meas.x + b[1] * (double)out[e].beta_meas.y + b[2] * (double)out[e].beta_meas.z;
    }
    for (e = 0; e < n_in; ++e) {
        pn[0] = (double)in[e].nbr.p.x;
        pn[1] = (double)in[e].nbr.p.y;
        pn[2] = (double)in[e].nbr.p.z;
        adse_team_bearing(b, pn, (double)in[e].nbr.psi, x);
        f += b[0] * (double)in[e].beta_meas.x + b[1] * (double)in[e].beta_meas.y + b[2] * (double)in[e].beta_meas.z;
    }
    return f;
}

static void test_bearing_term_is_gradient(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("loc_bearing_fd", 101u);
    adse_loc_params_t prm = paper_params();
    int trial;
    (void)state;
    prm.k_d = ADSE_R(0.0);
    for (trial = 0; trial < 20; ++trial) {
        adse_loc_bearing_t out[3], in[2];
        adse_pose_t self;
        adse_vec3_t p_dot;
        adse_real_t psi_dot;
        double x[4], g[4], h = 1e-6, gn = 0.0;
        int e, k;
        self.p = adse_v3((adse_real_t)adse_test_rng_range(&rng, -1, 1), (adse_real_t)adse_test_rng_range(&rng, -1, 1),
                         (adse_real_t)adse_test_rng_range(&rng, -1, 1));
        self.psi = (adse_real_t)adse_test_rng_range(&rng, -3.1, 3.1);
        /* neighbours 0.5 .. 2.3 m away (above d_min), arbitrary measured bearings:
         * the gradient identity does not need consistent measurements. */
        for (e = 0; e < 3; ++e) {
            out[e].nbr.p = adse_v3_axpy(self.p, (adse_real_t)adse_test_rng_range(&rng, 0.5, 2.3),
                                        adse_test_rng_unit(&rng));
            out[e].nbr.psi = (adse_real_t)adse_test_rng_range(&rng, -3.1, 3.1);
            out[e].beta_meas = adse_test_rng_unit(&rng);
            out[e].age_s = ADSE_R(0.0);
        }
        for (e = 0; e < 2; ++e) {
            in[e].nbr.p = adse_v3_axpy(self.p, (adse_real_t)adse_test_rng_range(&rng, 0.5, 2.3),
                                       adse_test_rng_unit(&rng));
            in[e].nbr.psi = (adse_real_t)adse_test_rng_range(&rng, -3.1, 3.1);
            in[e].beta_meas = adse_test_rng_unit(&rng);
            in[e].age_s = ADSE_R(0.0);
        }
        adse_loc_rate(&p_dot, &psi_dot, &prm, self, adse_v3_zero(), ADSE_R(0.0), out, 3, in, 2, NULL, 0);
        x[0] = (double)self.p.x;
        x[1] = (double)self.p.y;
        x[2] = (double)self.p.z;
        x[3] = (double)self.psi;
        for (k = 0; k < 4; ++k) {
            double xp[4], xm[4];
            int m;
            for (m = 0; m < 4; ++m) xp[m] = xm[m] = x[m];
            xp[k] += h;
            xm[k] -= h;
            g[k] = (double)prm.k_L * (align_obj(xp, out, 3, in, 2) - align_obj(xm, out, 3, in, 2)) / (2.0 * h);
            gn += g[k] * g[k];
        }
        /* Truncation h^2 |f'''| ~ 1e-12 / d^3 and cancellation 1e-16/h ~ 1e-10,
         * times k_L = 100: ~1e-8 absolute in double; the float rate carries
         * ~1e-6 relative rounding on terms ~k_L/d ~ 200: 1e-3 absolute (worst
         * measured 1.5e-4). The gradient itself is O(100), so sign or factor
         * errors cannot pass. */
        assert_true(sqrt(gn) > 1.0);
        ADSE_ASSERT_NEAR(p_dot.x, g[0], ADSE_TEST_TOL(1e-3, 1e-6));
        ADSE_ASSERT_NEAR(p_dot.y, g[1], ADSE_TEST_TOL(1e-3, 1e-6));
        ADSE_ASSERT_NEAR(p_dot.z, g[2], ADSE_TEST_TOL(1e-3, 1e-6));
        ADSE_ASSERT_NEAR(psi_dot, g[3], ADSE_TEST_TOL(1e-3, 1e-6));
    }
}

/* V = sum (|p_j - p_i|^2 - d^2)^2 / 4 over the given virtual distances. */
static double dist_obj(const double x[3], const adse_loc_dist_t *dist, int n)
{
    double v = 0.0;
    int e;
    for (e = 0; e < n; ++e) {
        const double dx = (double)dist[e].p_nbr.x - x[0], dy = (double)dist[e].p_nbr.y - x[1],
                     dz = (double)dist[e].p_nbr.z - x[2];
        const double t = dx * dx + dy * dy + dz * dz - (double)dist[e].d * (double)dist[e].d;
        v += t * t / 4.0;
    }
    return v;
}

static void test_distance_term_descends(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("loc_dist_fd", 202u);
    adse_loc_params_t prm = paper_params();
    int trial;
    (void)state;
    prm.k_L = ADSE_R(0.0);
    prm.k_d = ADSE_R(2.0);
    for (trial = 0; trial < 20; ++trial) {
        adse_loc_dist_t dist[3];
        adse_pose_t self, q;
        adse_vec3_t p_dot;
        adse_real_t psi_dot;
        adse_loc_rate_t rate;
        double x[3], g[3], h = 1e-6, v0, v1;
        int e, k;
        self.p = adse_v3((adse_real_t)adse_test_rng_range(&rng, -1, 1), (adse_real_t)adse_test_rng_range(&rng, -1, 1),
                         (adse_real_t)adse_test_rng_range(&rng, -1, 1));
        self.psi = ADSE_R(0.4);
        for (e = 0; e < 3; ++e) {
            dist[e].p_nbr = adse_v3_axpy(self.p, (adse_real_t)adse_test_rng_range(&rng, 0.5, 2.0),
                                         adse_test_rng_unit(&rng));
            /* virtual distances both shorter and longer than the estimate */
            dist[e].d = (adse_real_t)adse_test_rng_range(&rng, 0.3, 2.5);
            dist[e].age_s = ADSE_R(0.0);
        }
        adse_loc_rate(&p_dot, &psi_dot, &prm, self, adse_v3_zero(), ADSE_R(0.0), NULL, 0, NULL, 0, dist, 3);
        x[0] = (double)self.p.x;
        x[1] = (double)self.p.y;
        x[2] = (double)self.p.z;
        for (k = 0; k < 3; ++k) {
            double xp[3], xm[3];
            int m;
            for (m = 0; m < 3; ++m) xp[m] = xm[m] = x[m];
            xp[k] += h;
            xm[k] -= h;
            g[k] = -(double)prm.k_d * (dist_obj(xp, dist, 3) - dist_obj(xm, dist, 3)) / (2.0 * h);
        }
        /* Terms ~ k_d |p|^3 <= 16: float rounding ~1e-5, FD in double ~1e-9. */
        ADSE_ASSERT_NEAR(p_dot.x, g[0], ADSE_TEST_TOL(1e-4, 1e-7));
        ADSE_ASSERT_NEAR(p_dot.y, g[1], ADSE_TEST_TOL(1e-4, 1e-7));
        ADSE_ASSERT_NEAR(p_dot.z, g[2], ADSE_TEST_TOL(1e-4, 1e-7));
        ADSE_ASSERT_NEAR(psi_dot, 0.0, 0.0);

        /* A small step descends V; the first-order decrease is dt |grad|^2 / k_d. */
        q = self;
        v0 = dist_obj(x, dist, 3);
        assert_int_equal(
            adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), NULL, 0, NULL, 0, dist, 3, ADSE_R(1e-3)),
            ADSE_OK);
        x[0] = (double)q.p.x;
        x[1] = (double)q.p.y;
        x[2] = (double)q.p.z;
        v1 = dist_obj(x, dist, 3);
        assert_true(v1 < v0);
    }
}

/* ------------------------------------------------------------ the team */

typedef struct {
    double t_conv_s; /* last time the thresholds were exceeded (-1: never met) */
    double e_L, scale, yaw;
    int max_sub, clamped;
    double e_L0, e_L_max; /* e_L at the start, largest e_L seen */
} run_result_t;

/* Runs the static team for n steps; convergence = e_L < 1e-3 and scale error < 1e-3. */
static run_result_t run_static(adse_pose_t *q, const truth_t *t, const adse_loc_params_t *prm, int n)
{
    run_result_t r;
    int k;
    r.t_conv_s = 0.0;
    r.max_sub = 0;
    r.clamped = 0;
    r.e_L0 = r.e_L_max = bearing_error(q, t);
    for (k = 1; k <= n; ++k) {
        int s = team_step(q, t, NULL, NULL, prm, DT, &r.clamped);
        double el = bearing_error(q, t);
        if (s > r.max_sub) r.max_sub = s;
        if (el > r.e_L_max || !isfinite(el)) r.e_L_max = isfinite(el) ? el : (double)INFINITY;
        if (!(el < 1e-3 && scale_error(q, t) < 1e-3)) r.t_conv_s = (double)k * (double)DT;
        if (getenv("ADSE_TEST_TRACE") && k % 1000 == 0)
            printf("  t %.1f e_L %.3g scale %.3g\n", (double)k * (double)DT, el, scale_error(q, t));
    }
    r.e_L = bearing_error(q, t);
    r.scale = scale_error(q, t);
    r.yaw = yaw_error(q, t);
    return r;
}

static void test_static_team_converges(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("loc_static", 303u);
    const truth_t t = truth_scaled(1.0);
    const adse_loc_params_t prm = paper_params();
    adse_pose_t q[NA];
    run_result_t r;
    double e0, s0;
    (void)state;
    wrong_start(q, &t, 1.6, 0.08, &rng);
    e0 = bearing_error(q, &t);
    s0 = scale_error(q, &t);
    r = run_static(q, &t, &prm, 15000); /* 30 s */
    printf("[ info     ] static: e_L %.3g -> %.3g, scale err %.3g -> %.3g, yaw err %.3g, t_conv %.3f s, "
           "max substeps %d\n",
           e0, r.e_L, s0, r.scale, r.yaw, r.t_conv_s, r.max_sub);
    /* The start is really wrong (60% scale error). */
    assert_true(s0 > 0.3);
    /* The exact solution is a fixed point. Double: the slowest mode decays at
     * 0.84/s (measured slope), e_L 1.4e-13 / scale 7e-13 / yaw 1.2e-12 at
     * 30 s: tolerance 1e-8 is hit by t = 19 s. Float stalls once a step's
     * increment h p_dot is below half an ulp of p: dp ~ ulp(1.6 m) / (2 h
     * 0.84/s) = 3.6e-5 m; measured e_L 5.1e-6, scale 2.3e-5, yaw 4.2e-5 rad
     * from t = 10 s on. Float tolerances sit 20x above that. */
    ADSE_ASSERT_NEAR(r.e_L, 0.0, ADSE_TEST_TOL(1e-4, 1e-8));
    ADSE_ASSERT_NEAR(r.scale, 0.0, ADSE_TEST_TOL(1e-3, 1e-8));
    ADSE_ASSERT_NEAR(r.yaw, 0.0, ADSE_TEST_TOL(1e-3, 1e-8));
    /* Converged (e_L and scale error < 1e-3 for good) within 10 s; measured 4.8 s. */
    ADSE_ASSERT_NEAR(r.t_conv_s, 0.0, 10.0);
}

/* Distances 0.18 .. 0.58 m: k_L dt / d^2 up to 6 per edge, while plain Euler needs < 2 per mode. */
static void test_short_distances_need_substeps(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("loc_short", 404u);
    const truth_t t = truth_scaled(0.2);
    adse_loc_params_t prm = paper_params();
    adse_pose_t q[NA], q0[NA];
    run_result_t plain, sub;
    int i;
    (void)state;
    /* k_d [1/(m^2 s)] scales as 1/length^2 for the same distance-term time
     * constants: 1/0.2^2 = 25 keeps the scale mode as fast as at nominal size,
     * so that this test isolates the bearing stiffness. */
    prm.k_d = ADSE_R(25.0);
    wrong_start(q0, &t, 1.3, 0.05, &rng);

    /* Plain Euler: one step per tick. */
    prm.max_substeps = 1;
    for (i = 0; i < NA; ++i) q[i] = q0[i];
    plain = run_static(q, &t, &prm, 15000);
    printf("[ info     ] short, plain Euler: e_L %.3g (max %.3g), scale err %.3g, clamped %d agent-steps\n", plain.e_L,
           plain.e_L_max, plain.scale, plain.clamped);

    prm.max_substeps = 64;
    for (i = 0; i < NA; ++i) q[i] = q0[i];
    sub = run_static(q, &t, &prm, 15000);
    printf("[ info     ] short, sub-stepped: e_L %.3g (max %.3g), scale err %.3g, yaw %.3g, t_conv %.3f s, "
           "max substeps %d, clamped %d\n",
           sub.e_L, sub.e_L_max, sub.scale, sub.yaw, sub.t_conv_s, sub.max_sub, sub.clamped);

    /* Plain Euler does not converge: measured e_L stuck at 0.52 (max 2.55) and
     * scale error 1.9 for the whole 30 s; the clamp is reported. 0.1 is far
     * above any converging run (1e-3 at t_conv) and far below the stall. */
    assert_true(!(plain.e_L < 0.1));
    assert_true(plain.clamped > 0);
    /* Sub-stepped: up to 8 sub-steps, never clamped, converged like the
     * nominal case (t_conv 4.9 s; double e_L 6e-14 at 30 s, slope as there);
     * with the exchange bound of the bearing terms (adse/localize.h) the edges
     * under ~0.9 m are slower: t_conv 10.9 s, double e_L 5.7e-8 at 30 s.
     * Float stalls as in the nominal test, with ulp(0.3 m) and 0.2 m
     * distances: measured e_L 3.3e-5, scale 1.6e-4, yaw 3.1e-4 rad. */
    assert_true(sub.max_sub > 1);
    assert_int_equal(sub.clamped, 0);
    /* bounded: e_L never rose above its start (measured max = start = 0.456) */
    ADSE_ASSERT_NEAR(sub.e_L_max, sub.e_L0, 1e-6);
    ADSE_ASSERT_NEAR(sub.e_L, 0.0, ADSE_TEST_TOL(1e-4, 1e-6));
    ADSE_ASSERT_NEAR(sub.scale, 0.0, ADSE_TEST_TOL(2e-3, 1e-6));
    ADSE_ASSERT_NEAR(sub.yaw, 0.0, ADSE_TEST_TOL(2e-3, 1e-6));
}

/* Agents move with model (1) and known u, w; the filter uses the feed-forward. */
static void test_moving_team_converges(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("loc_moving", 505u);
    truth_t t = truth_scaled(1.0);
    const adse_loc_params_t prm = paper_params();
    adse_pose_t q[NA];
    double t_conv = 0.0, e0;
    int k, i, clamped = 0;
    (void)state;
    wrong_start(q, &t, 0.7, 0.08, &rng);
    e0 = scale_error(q, &t);
    for (k = 1; k <= 15000; ++k) {
        const double tk = (double)(k - 1) * (double)DT;
        adse_vec3_t u[NA];
        adse_real_t w[NA];
        for (i = 0; i < NA; ++i) {
            /* world velocity: a common drift plus a zero-mean oscillation per
             * agent (displacements <= 0.2 m, the formation stays generic),
             * given to the agent in its yaw frame as model (1) wants */
            const double vx = 0.3 + 0.1 * sin((0.5 + 0.07 * i) * tk + i);
            const double vy = -0.1 + 0.1 * cos((0.6 + 0.05 * i) * tk + 2.0 * i);
            const double vz = 0.1 * sin((0.4 + 0.03 * i) * tk + 0.5 * i);
            const double c = cos(t.psi[i]), s = sin(t.psi[i]);
            u[i] = adse_v3((adse_real_t)(c * vx + s * vy), (adse_real_t)(-s * vx + c * vy), (adse_real_t)vz);
            w[i] = (adse_real_t)(0.3 * sin(0.4 * tk + i));
        }
        /* estimate from the bearings at t_k, then the truth moves by (1) (Euler, same tick) */
        (void)team_step(q, &t, u, w, &prm, DT, &clamped);
        for (i = 0; i < NA; ++i) {
            const double ud[3] = {(double)u[i].x, (double)u[i].y, (double)u[i].z};
            adse_team_flow_euler(t.p[i], &t.psi[i], ud, (double)w[i], (double)DT);
        }
        if (!(bearing_error(q, &t) < 1e-3 && scale_error(q, &t) < 1e-3)) t_conv = (double)k * (double)DT;
        if (getenv("ADSE_TEST_TRACE") && k % 1000 == 0)
            printf("  t %.1f e_L %.3g scale %.3g\n", (double)k * (double)DT, bearing_error(q, &t), scale_error(q, &t));
    }
    printf("[ info     ] moving: scale err %.3g -> %.3g, e_L %.3g, yaw %.3g, t_conv %.3f s, min distance %.3f m\n", e0,
           scale_error(q, &t), bearing_error(q, &t), yaw_error(q, &t), t_conv, true_dist(&t, 0, 1));
    assert_true(e0 > 0.2);
    /* Measurements at t_k and the feed-forward Rz(psi_hat) u (same Euler as
     * the truth) keep a BC estimate BC exactly, so the error decays as in the
     * static case: double measured e_L 7e-12, scale 2.4e-11 at 30 s. Float
     * does not stall here (positions keep moving) but wanders at the rounding
     * level: e_L 0.4 .. 1.2e-6, scale up to 7e-6, yaw 1.3e-6 over 16 .. 30 s. */
    ADSE_ASSERT_NEAR(bearing_error(q, &t), 0.0, ADSE_TEST_TOL(1e-4, 1e-8));
    ADSE_ASSERT_NEAR(scale_error(q, &t), 0.0, ADSE_TEST_TOL(1e-3, 1e-8));
    ADSE_ASSERT_NEAR(yaw_error(q, &t), 0.0, ADSE_TEST_TOL(1e-3, 1e-8));
    ADSE_ASSERT_NEAR(t_conv, 0.0, 10.0);
    assert_int_equal(clamped, 0);
}

/* ------------------------------------------------------------ contract */

static void test_hostile_inputs(void **state)
{
    adse_loc_params_t prm = paper_params(), bad;
    adse_pose_t self, q;
    adse_loc_bearing_t out[1];
    adse_loc_dist_t dist[1];
    adse_loc_rate_t rate;
    (void)state;
    self.p = adse_v3(ADSE_R(0.1), ADSE_R(0.2), ADSE_R(0.3));
    self.psi = ADSE_R(3.1);
    out[0].nbr.p = adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0));
    out[0].nbr.psi = ADSE_R(0.0);
    out[0].beta_meas = adse_v3(ADSE_R(0.0), ADSE_R(1.0), ADSE_R(0.0));
    out[0].age_s = ADSE_R(0.0);
    dist[0].p_nbr = out[0].nbr.p;
    dist[0].d = ADSE_R(1.0);
    dist[0].age_s = ADSE_R(0.0);

    assert_int_equal(adse_loc_params_check(&prm), ADSE_OK);
    bad = prm;
    bad.k_L = ADSE_R(-1.0);
    assert_int_equal(adse_loc_params_check(&bad), ADSE_E_PARAM);
    bad = prm;
    bad.d_min = ADSE_R(0.0);
    assert_int_equal(adse_loc_params_check(&bad), ADSE_E_PARAM);
    bad = prm;
    bad.k_d = (adse_real_t)NAN;
    assert_int_equal(adse_loc_params_check(&bad), ADSE_E_PARAM);
    bad = prm;
    bad.max_substeps = 0;
    assert_int_equal(adse_loc_params_check(&bad), ADSE_E_PARAM);

    /* Rejected input leaves self untouched (bit for bit). */
    q = self;
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, dist, 1, ADSE_R(0.0)),
                     ADSE_E_DT);
    assert_int_equal(
        adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, dist, 1, (adse_real_t)NAN),
        ADSE_E_DT);
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3(ADSE_R(0.0), (adse_real_t)INFINITY, ADSE_R(0.0)),
                                   ADSE_R(0.0), out, 1, NULL, 0, dist, 1, DT),
                     ADSE_E_VEL_NONFINITE);
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), (adse_real_t)NAN, out, 1, NULL, 0, dist, 1, DT),
                     ADSE_E_VEL_NONFINITE);
    assert_int_equal(adse_loc_step(&q, &rate, &bad, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, dist, 1, DT),
                     ADSE_E_PARAM);
    assert_memory_equal(&q, &self, sizeof q);

    /* psi is wrapped: 3.1 rad plus a yaw rate of 10 rad/s for 10 ms -> 3.2 - 2 pi. */
    q = self;
    assert_int_equal(
        adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(10.0), NULL, 0, NULL, 0, NULL, 0, ADSE_R(0.01)), ADSE_OK);
    ADSE_ASSERT_NEAR(q.psi, 3.2 - 2.0 * 3.14159265358979, ADSE_TEST_TOL(1e-5, 1e-12));
    ADSE_ASSERT_NEAR(rate.psi_dot, 10.0, 0.0);
    assert_int_equal(rate.substeps, 1);

    /* Feed-forward alone: p' = Rz(psi_hat) u exactly. */
    q = self;
    q.psi = ADSE_R(0.5);
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(2.0)), ADSE_R(0.0), NULL,
                                   0, NULL, 0, NULL, 0, ADSE_R(0.1)),
                     ADSE_OK);
    ADSE_ASSERT_NEAR(q.p.x, 0.1 + 0.1 * cos(0.5), ADSE_TEST_TOL(1e-6, 1e-14));
    ADSE_ASSERT_NEAR(q.p.y, 0.2 + 0.1 * sin(0.5), ADSE_TEST_TOL(1e-6, 1e-14));
    ADSE_ASSERT_NEAR(q.p.z, 0.3 + 0.2, ADSE_TEST_TOL(1e-6, 1e-14));

    /* Coincident estimates: the edge has no bearing, skipped, reported. */
    q = self;
    out[0].nbr.p = self.p;
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, NULL, 0, DT),
                     ADSE_W_DEGENERATE);
    ADSE_ASSERT_V3_NEAR(q.p, self.p, 0.0);
}

/* Sub-steps and the exchange bound of the bearing terms (adse/localize.h). */
static void test_substeps_and_exchange_bound(void **state)
{
    adse_loc_params_t prm = paper_params();
    adse_pose_t self, q;
    adse_loc_bearing_t out[1];
    adse_loc_rate_t rate;
    (void)state;
    self.p = adse_v3(ADSE_R(0.1), ADSE_R(0.2), ADSE_R(0.3));
    self.psi = ADSE_R(3.1);
    out[0].nbr.psi = ADSE_R(0.0);
    out[0].age_s = ADSE_R(0.0);
    /* Sub-step count. One out edge at 0.1 m (d_min 0.05), b along x: stiffness
     * s = 1/d^2 + |b_xy|^2 = 101 /m^2, and k_L s dt = 20.2 > ADSE_LOC_EXCHANGE_C, so
     * the exchange bound sets k_e = C/(dt s): rho = C/dt = 250 /s, one sub-step. */
    q = self;
    out[0].nbr.p = adse_v3_add(self.p, adse_v3(ADSE_R(0.1), ADSE_R(0.0), ADSE_R(0.0)));
    out[0].beta_meas = adse_v3(ADSE_R(0.0), ADSE_R(1.0), ADSE_R(0.0));
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, NULL, 0, DT),
                     ADSE_OK);
    assert_int_equal(rate.substeps, 1);
    /* Without the bound (adse_loc_rate: the paper's k_L) the same edge moves
     * p_i at k_L/d |P_b R_i m| = 1000 |cos psi_i| m/s (b = x, m = y, psi_i = 3.1). */
    adse_loc_rate(&rate.p_dot, &rate.psi_dot, &prm, self, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, NULL, 0);
    ADSE_ASSERT_NEAR(adse_v3_norm(rate.p_dot), 1000.0 * fabs(cos(3.1)), ADSE_TEST_TOL(1e-2, 1e-9));
    /* Three such edges (x, y, z at 0.1 m; stiffness 101, 101, 100): each at its
     * bound, rho = 3 C/dt = 750 /s -> dt rho / c = 1.5 -> 2 sub-steps; capped at 1: clamped. */
    {
        adse_loc_bearing_t three[3];
        int e;
        for (e = 0; e < 3; ++e) {
            const adse_vec3_t dir = e == 0   ? adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0))
                                    : e == 1 ? adse_v3(ADSE_R(0.0), ADSE_R(1.0), ADSE_R(0.0))
                                             : adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
            three[e].nbr.p = adse_v3_axpy(self.p, ADSE_R(0.1), dir);
            three[e].nbr.psi = ADSE_R(0.0);
            three[e].beta_meas = dir;
            three[e].age_s = ADSE_R(0.0);
        }
        q = self;
        assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), three, 3, NULL, 0, NULL, 0, DT),
                         ADSE_OK);
        assert_int_equal(rate.substeps, 2);
        q = self;
        prm.max_substeps = 1;
        assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), three, 3, NULL, 0, NULL, 0, DT),
                         ADSE_W_CLAMPED);
        assert_int_equal(rate.substeps, 1);
        prm.max_substeps = 16;
    }
    /* Older data, a weaker bound: at age 3 dt (tau = 4 dt) the single edge's gain is C/(4 dt s). */
    q = self;
    out[0].age_s = ADSE_R(3.0) * DT;
    assert_int_equal(adse_loc_step(&q, &rate, &prm, adse_v3_zero(), ADSE_R(0.0), out, 1, NULL, 0, NULL, 0, DT),
                     ADSE_OK);
    /* one sub-step: p moves by dt (k_e/d) |cos psi_i|, k_e = 0.5/(4 dt 101) */
    ADSE_ASSERT_NEAR(adse_v3_norm(adse_v3_sub(q.p, self.p)), 0.5 / (4.0 * 101.0 * 0.1) * fabs(cos(3.1)),
                     ADSE_TEST_TOL(1e-6, 1e-12));
    out[0].age_s = ADSE_R(0.0);
}

/*
 * Two agents on a reciprocal edge 20 m long, both integrating their row once
 * per tick from the other's last pose (what the team does). Along the edge the
 * relative error is multiplied per tick by about 1 - 2 dt k_d 2 d^2 = -2.2 with
 * the paper's k_d: the exchange diverges whatever the sub-steps. With the
 * per-tick bound of adse_loc_step it must converge to the virtual distance.
 */
static void test_long_edge_exchange_stable(void **state)
{
    const adse_loc_params_t prm = paper_params();
    const adse_real_t dt = ADSE_R(0.002), d = ADSE_R(20.0);
    adse_pose_t q[2];
    int k, i;
    double err0, err = 0.0;
    (void)state;
    q[0].p = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
    q[0].psi = ADSE_R(0.0);
    q[1].p = adse_v3(ADSE_R(20.6), ADSE_R(0.0), ADSE_R(1.0));
    q[1].psi = ADSE_R(0.0);
    err0 = fabs((double)adse_v3_norm(adse_v3_sub(q[1].p, q[0].p)) - (double)d);
    for (k = 0; k < 2000; ++k) {
        adse_pose_t prev[2];
        prev[0] = q[0];
        prev[1] = q[1];
        for (i = 0; i < 2; ++i) {
            adse_loc_bearing_t out, in;
            adse_loc_dist_t dist;
            const adse_real_t sgn = i == 0 ? ADSE_R(1.0) : ADSE_R(-1.0);
            out.nbr = prev[1 - i];
            out.beta_meas = adse_v3(sgn, ADSE_R(0.0), ADSE_R(0.0)); /* the true bearing: along x */
            in.nbr = prev[1 - i];
            in.beta_meas = adse_v3(-sgn, ADSE_R(0.0), ADSE_R(0.0));
            out.age_s = dt;
            in.age_s = dt;
            dist.p_nbr = prev[1 - i].p;
            dist.d = d;
            dist.age_s = dt; /* the neighbour's pose of the previous tick */
            assert_true(adse_loc_step(&q[i], NULL, &prm, adse_v3_zero(), ADSE_R(0.0), &out, 1, &in, 1, &dist, 1, dt) >=
                        0);
        }
        err = fabs((double)adse_v3_norm(adse_v3_sub(q[1].p, q[0].p)) - (double)d);
        assert_true(err <= err0 + 1e-3); /* never grows: no period-2 oscillation */
    }
    print_message("20 m edge, 2000 ticks of exchange: |d_hat - d| %.3g -> %.3g m\n", err0, err);
    assert_true(err < ADSE_TEST_TOL(1e-3, 1e-6));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bearing_term_is_gradient),    cmocka_unit_test(test_distance_term_descends),
        cmocka_unit_test(test_static_team_converges),       cmocka_unit_test(test_short_distances_need_substeps),
        cmocka_unit_test(test_moving_team_converges),       cmocka_unit_test(test_hostile_inputs),
        cmocka_unit_test(test_substeps_and_exchange_bound), cmocka_unit_test(test_long_edge_exchange_stable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
