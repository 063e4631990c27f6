/*
 * test_agent.c - the per-agent step (adse/agent.h): parameters and init,
 * rejection of every kind of bad input with the state byte-for-byte
 * unchanged, bearing propagation (7) between frames, and a kinematic
 * closed-loop team run (model (1)) with the full step: convergence of the
 * SfM estimates under the active law (12), its constant speed norm, the
 * metric scale of the localization, active vs random excitation, and
 * bit-identical reruns.
 *
 * The team runs on the kinematic team harness (tests/support/team.h): model
 * (1) integrated exactly in double, true yaw-frame bearings at 50 Hz, own
 * exact velocity, every message delivered one tick after it was sent.
 */
#include "adse_test.h"

#include <string.h>

#include "adse/agent.h"
#include "adse/rigidity.h"
#include "adse/status.h"
#include "team.h"

#define N_AG 6
#define TICK_US ADSE_TEAM_TICK_US
#define FRAME_EVERY ADSE_TEAM_FRAME_EVERY

/* ---------------------------------------------------------------- the six-agent team */

/*
 * A generic 3D configuration, 2-3 m apart (host_sim's built-in one).
 * Sensing graph: 6 reciprocal edges (the ring 0-1-2-3-4-5-0) and 5 one-way
 * edges 0->2, 3->0, 1->5, 2->4, 5->3: 17 directed edges, degree <= 4;
 * bearing rigid at this configuration (checked in test_team_is_rigid).
 */
static const double P_TRUE[N_AG][3] = {
    {0.0, 0.0, 1.0}, {2.0, 0.4, 1.3}, {1.4, 2.2, 0.7}, {-0.9, 1.8, 1.6}, {-1.6, -0.6, 0.9}, {0.6, -2.0, 1.5},
};
static const double PSI_TRUE_DEG[N_AG] = {0.0, 35.0, -60.0, 100.0, 170.0, -130.0};
static const adse_team_edge_t EDGES[] = {
    {0, 1}, {1, 0}, {1, 2}, {2, 1}, {2, 3}, {3, 2}, {3, 4}, {4, 3}, {4, 5},
    {5, 4}, {5, 0}, {0, 5}, {0, 2}, {3, 0}, {1, 5}, {2, 4}, {5, 3},
};
#define N_EDGES ((int)(sizeof EDGES / sizeof EDGES[0]))
#define N_RECIPROCAL 6

/*
 * Initial estimate: the true shape scaled by 1.5 about the centroid, each
 * coordinate perturbed by up to +-0.3 m and each yaw by up to +-0.15 rad
 * (seeded, printed), so both scale and shape are wrong.
 */
static void team_setup(adse_team_t *f, adse_motion_t motion, uint64_t seed)
{
    adse_params_t prm;
    double psi[N_AG], p_hat[N_AG][3], psi_hat[N_AG], c[3] = {0.0, 0.0, 0.0};
    adse_test_rng_t rng = adse_test_rng_seeded("team initial estimate", seed);
    int i, a;
    adse_params_default(&prm);
    prm.motion = motion;
    for (i = 0; i < N_AG; ++i) {
        for (a = 0; a < 3; ++a) c[a] += P_TRUE[i][a] / N_AG;
    }
    for (i = 0; i < N_AG; ++i) {
        psi[i] = PSI_TRUE_DEG[i] * (3.14159265358979323846 / 180.0);
        for (a = 0; a < 3; ++a) p_hat[i][a] = c[a] + 1.5 * (P_TRUE[i][a] - c[a]) + adse_test_rng_range(&rng, -0.3, 0.3);
        psi_hat[i] = psi[i] + adse_test_rng_range(&rng, -0.15, 0.15);
    }
    adse_team_setup(f, &prm, N_AG, &P_TRUE[0][0], psi, EDGES, N_EDGES, &p_hat[0][0], psi_hat);
}

static int slot(const adse_agent_t *a, int id)
{
    int k;
    for (k = 0; k < (int)a->cfg.n_nbrs; ++k) {
        if ((int)a->cfg.nbr[k].id == id) return k;
    }
    fail_msg("agent %d has no neighbour %d", (int)a->cfg.id, id);
    return -1;
}

/* max over owned edges of |chi_hat - 1/d| [1/m]; *n_active counts the active observers. */
static double chi_err_max(const adse_team_t *f, int *n_active)
{
    double e = 0.0;
    int i, k;
    *n_active = 0;
    for (i = 0; i < f->n; ++i) {
        for (k = 0; k < (int)f->ag[i].cfg.n_nbrs; ++k) {
            const adse_nbr_state_t *n = &f->ag[i].nbr[k];
            if (!n->owner) continue;
            if (!n->sfm_active) return INFINITY;
            (*n_active)++;
            e = fmax(e, fabs((double)n->sfm.chi_hat - 1.0 / adse_team_dist(f->p[i], f->p[f->ag[i].cfg.nbr[k].id])));
        }
    }
    return e;
}

static void test_team_is_rigid(void **state)
{
    adse_vec3_t p[N_AG];
    adse_real_t psi[N_AG];
    adse_edge_t e[N_EDGES];
    static adse_real_t work[ADSE_RIGIDITY_WORK_LEN(N_AG, N_EDGES)];
    adse_rigidity_info_t info;
    int i, n_recip = 0;
    (void)state;
    for (i = 0; i < N_AG; ++i) {
        p[i] = adse_team_v3(P_TRUE[i]);
        psi[i] = (adse_real_t)(PSI_TRUE_DEG[i] * (3.14159265358979323846 / 180.0));
    }
    for (i = 0; i < N_EDGES; ++i) {
        int j;
        e[i].i = (uint8_t)EDGES[i].i;
        e[i].j = (uint8_t)EDGES[i].j;
        for (j = 0; j < N_EDGES; ++j) n_recip += EDGES[j].i == EDGES[i].j && EDGES[j].j == EDGES[i].i;
    }
    assert_int_equal(n_recip / 2, N_RECIPROCAL);
    assert_int_equal(adse_rigidity_analyze(&info, p, psi, N_AG, e, N_EDGES, ADSE_TEST_TOL(ADSE_R(1e-4), ADSE_R(1e-9)),
                                           work, sizeof work / sizeof work[0]),
                     ADSE_OK);
    printf("[ measure  ] team: rank %d, lambda6^B %.4g\n", info.rank, (double)info.lambda6);
    assert_true(info.ibr);
}

/* ================================================================ params and init */

static void test_params_default_paper(void **state)
{
    adse_params_t p;
    (void)state;
    memset(&p, 0xA5, sizeof p);
    adse_params_default(&p);
    assert_int_equal(adse_params_check(&p), ADSE_OK);
    assert_int_equal(p.motion, ADSE_MOTION_ACTIVE);
    assert_int_equal(p.tick_us, 2000);               /* 2 ms */
    ADSE_ASSERT_NEAR(p.loc.k_L, ADSE_R(100.0), 0.0); /* (6) */
    ADSE_ASSERT_NEAR(p.loc.k_d, ADSE_R(1.0), 0.0);
    ADSE_ASSERT_NEAR(p.sfm.alpha, ADSE_R(10.0), 0.0);   /* (8) */
    ADSE_ASSERT_NEAR(p.sfm.h, ADSE_R(10.0), 0.0);       /* C = diag(., 10, 10) */
    ADSE_ASSERT_NEAR(p.p, ADSE_R(-5.0), 0.0);           /* (11) */
    ADSE_ASSERT_NEAR(p.active.k_nu, ADSE_R(10.0), 0.0); /* (12) */
    ADSE_ASSERT_NEAR(p.active.nu_star, ADSE_R(0.25), 0.0);
    ADSE_ASSERT_NEAR(p.active.k_lambda, ADSE_R(15.0), 0.0);
    ADSE_ASSERT_NEAR(p.nullspace.k_w, ADSE_R(1.0), 0.0); /* (15) */
    ADSE_ASSERT_NEAR(p.nullspace.gamma, ADSE_R(0.05), 0.0);
    ADSE_ASSERT_NEAR(p.nullspace.k_lambda, ADSE_R(2.0), 0.0);
    ADSE_ASSERT_NEAR(p.nullspace.w0, ADSE_R(0.0), 0.0); /* w_lambda(t0): the paper's law as printed */
    assert_int_equal(p.energy_window_us, 1000000);      /* T = 1 s, (10) */
    ADSE_ASSERT_NEAR(p.E_lo, ADSE_R(1e-4), 0.0);        /* (16) */
    ADSE_ASSERT_NEAR(p.E_hi, ADSE_R(1e-3), 0.0);
}

typedef struct {
    const char *name;
    void (*mutate)(adse_params_t *p);
} param_case_t;

static void pm_n1(adse_params_t *p) { p->n_agents = 1u; }
static void pm_nmax(adse_params_t *p) { p->n_agents = 65536; } /* ids are 16 bits: 0 .. 65534 */
static void pm_wmax(adse_params_t *p) { p->nullspace.w_max = ADSE_R(0.0); }
static void pm_motion_bad(adse_params_t *p) { p->motion = (adse_motion_t)99; }
static void pm_tick0(adse_params_t *p) { p->tick_us = 0; }
static void pm_maxdt(adse_params_t *p) { p->max_dt_us = p->tick_us - 1; }
static void pm_age0(adse_params_t *p) { p->max_msg_age_us = 0; }
static void pm_normtol(adse_params_t *p) { p->bearing_norm_tol = ADSE_R(0.0); }
static void pm_zero_nan(adse_params_t *p) { p->bearing_zero = (adse_real_t)NAN; }
static void pm_p0(adse_params_t *p) { p->p = ADSE_R(0.0); }
static void pm_ppos(adse_params_t *p) { p->p = ADSE_R(2.0); }
/* floor^p = 1e150 (float) or 1e350 (double): not finite */
static void pm_floor_overflow(adse_params_t *p) { p->lambda_floor = ADSE_TEST_TOL(ADSE_R(1e-30), ADSE_R(1e-70)); }
static void pm_window(adse_params_t *p) { p->energy_window_us = 1000001; }
static void pm_kL(adse_params_t *p) { p->loc.k_L = ADSE_R(-1.0); }
static void pm_alpha(adse_params_t *p) { p->sfm.alpha = ADSE_R(0.0); }
static void pm_chi(adse_params_t *p) { p->sfm.chi_max = p->sfm.chi_min; }
static void pm_nu(adse_params_t *p) { p->active.nu_star = ADSE_R(0.0); }
static void pm_cons(adse_params_t *p) { p->cons.k_i = ADSE_R(1000.0); }
static void pm_turn(adse_params_t *p) { p->random_turn = ADSE_R(-1.0); }
static void pm_gamma(adse_params_t *p) { p->nullspace.gamma = (adse_real_t)INFINITY; }
static void pm_E(adse_params_t *p) { p->E_hi = p->E_lo; }

static void test_params_check_rejects(void **state)
{
    static const param_case_t cases[] = {
        {"n_agents 1", pm_n1},
        {"n_agents > max", pm_nmax},
        {"w_lambda bound 0", pm_wmax},
        {"unknown motion", pm_motion_bad},
        {"tick_us 0", pm_tick0},
        {"max_dt < tick", pm_maxdt},
        {"max_msg_age 0", pm_age0},
        {"bearing_norm_tol 0", pm_normtol},
        {"bearing_zero NaN", pm_zero_nan},
        {"p 0", pm_p0},
        {"p > 0", pm_ppos},
        {"floor^p overflows", pm_floor_overflow},
        {"window not a block multiple", pm_window},
        {"k_L < 0", pm_kL},
        {"alpha 0", pm_alpha},
        {"chi_max == chi_min", pm_chi},
        {"nu* 0", pm_nu},
        {"consensus unstable at 2 ms", pm_cons},
        {"random_turn < 0", pm_turn},
        {"gamma Inf", pm_gamma},
        {"E_hi == E_lo", pm_E},
    };
    size_t c;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        adse_params_t p;
        adse_status_t st;
        adse_params_default(&p);
        cases[c].mutate(&p);
        st = adse_params_check(&p);
        if (st != ADSE_E_PARAM) fail_msg("%s: got %s, want ADSE_E_PARAM", cases[c].name, adse_status_str(st));
    }
}

/* Agent 0's configuration of the team (neighbours 1, 2, 3, 5). */
static adse_agent_config_t good_cfg(void)
{
    adse_agent_config_t c;
    memset(&c, 0, sizeof c);
    c.id = 0u;
    c.n_nbrs = 4u;
    c.nbr[0].id = 1u;
    c.nbr[0].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    c.nbr[1].id = 2u;
    c.nbr[1].flags = ADSE_NBR_SENSES;
    c.nbr[2].id = 3u;
    c.nbr[2].flags = ADSE_NBR_SENSED;
    c.nbr[3].id = 5u;
    c.nbr[3].flags = ADSE_NBR_SENSES | ADSE_NBR_SENSED;
    c.pose0.p = adse_v3(ADSE_R(0.1), ADSE_R(0.2), ADSE_R(1.0));
    c.pose0.psi = ADSE_R(0.3);
    c.seed = 42u;
    return c;
}

typedef struct {
    const char *name;
    void (*mutate)(adse_agent_config_t *c);
} cfg_case_t;

static void cm_self(adse_agent_config_t *c) { c->nbr[2].id = c->id; }
static void cm_dup(adse_agent_config_t *c) { c->nbr[3].id = c->nbr[1].id; }
static void cm_id_n(adse_agent_config_t *c) { c->nbr[3].id = N_AG; }
static void cm_id_255(adse_agent_config_t *c) { c->nbr[0].id = 255u; }
static void cm_noflags(adse_agent_config_t *c) { c->nbr[1].flags = 0u; }
static void cm_toomany(adse_agent_config_t *c) { c->n_nbrs = (uint8_t)(ADSE_MAX_NEIGHBORS + 1); }
static void cm_own_id(adse_agent_config_t *c) { c->id = N_AG; }
static void cm_pose_nan(adse_agent_config_t *c) { c->pose0.p.y = (adse_real_t)NAN; }
static void cm_psi_inf(adse_agent_config_t *c) { c->pose0.psi = (adse_real_t)INFINITY; }
static void cm_u0_nan(adse_agent_config_t *c) { c->u0_b.z = (adse_real_t)NAN; }

static void test_init_rejects_bad_config(void **state)
{
    static const cfg_case_t cases[] = {
        {"self as neighbour", cm_self},    {"duplicate neighbour id", cm_dup}, {"neighbour id == n_agents", cm_id_n},
        {"neighbour id 255", cm_id_255},   {"no flags", cm_noflags},           {"too many neighbours", cm_toomany},
        {"own id >= n_agents", cm_own_id}, {"NaN pose0.p", cm_pose_nan},       {"Inf pose0.psi", cm_psi_inf},
        {"NaN u0_b", cm_u0_nan},
    };
    adse_params_t prm;
    adse_agent_config_t cfg;
    adse_agent_t *a = (adse_agent_t *)malloc(sizeof *a), *before = (adse_agent_t *)malloc(sizeof *before);
    size_t c;
    (void)state;
    assert_non_null(a);
    assert_non_null(before);
    adse_params_default(&prm);
    cfg = good_cfg();
    memset(a, 0, sizeof *a);
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_OK);
    for (c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        adse_status_t st;
        cfg = good_cfg();
        cases[c].mutate(&cfg);
        memset(a, 0x5A, sizeof *a); /* anything: it must stay as it is */
        memcpy(before, a, sizeof *a);
        st = adse_agent_init(a, &prm, &cfg);
        if (st != ADSE_E_PARAM) fail_msg("%s: got %s, want ADSE_E_PARAM", cases[c].name, adse_status_str(st));
        if (memcmp(a, before, sizeof *a) != 0) fail_msg("%s: the state was written", cases[c].name);
    }
    /* bad params with a good config */
    cfg = good_cfg();
    prm.p = ADSE_R(1.0);
    memset(a, 0x5A, sizeof *a);
    memcpy(before, a, sizeof *a);
    assert_int_equal(adse_agent_init(a, &prm, &cfg), ADSE_E_PARAM);
    assert_memory_equal(a, before, sizeof *a);
    free(a);
    free(before);
}

/* ================================================================ bad input */

/*
 * Agent 0 of the active team after 40 ticks (frames at ticks 0, 10, 20, 30):
 * it holds messages from all neighbours, bearings of 1, 2, 5, and runs the
 * SfM observer of its owned reciprocal edges 0-1 and 0-5. base is its input
 * for tick 40 (with a frame: bearings of 1, 2, 5; messages from 1, 2, 3, 5).
 */
typedef struct {
    adse_team_t *f;
    adse_agent_t *a; /* agent 0 (inside f) */
    adse_agent_t *before;
    adse_agent_t *copy;
    adse_agent_input_t base;
    adse_agent_input_t in;
    adse_agent_output_t out;
} fixture_t;

static fixture_t *fixture_new(void)
{
    fixture_t *x = (fixture_t *)calloc(1, sizeof *x);
    int k;
    assert_non_null(x);
    x->f = adse_team_new();
    x->before = (adse_agent_t *)malloc(sizeof *x->before);
    x->copy = (adse_agent_t *)malloc(sizeof *x->copy);
    assert_non_null(x->before);
    assert_non_null(x->copy);
    team_setup(x->f, ADSE_MOTION_ACTIVE, 1u);
    for (k = 0; k < 40; ++k) adse_team_tick(x->f);
    x->a = &x->f->ag[0];
    adse_team_input(x->f, 0, &x->base);

    /* the state is non-trivial */
    assert_true(x->a->started);
    assert_true(x->a->counters.n_msgs > 0u);
    assert_int_equal(x->a->counters.n_frames, 4);
    for (k = 0; k < (int)x->a->cfg.n_nbrs; ++k) assert_true(x->a->nbr[k].have_msg);
    assert_true(x->a->nbr[slot(x->a, 1)].owner);
    assert_true(x->a->nbr[slot(x->a, 1)].sfm_active);
    assert_true(x->a->nbr[slot(x->a, 5)].sfm_active);
    assert_true(x->a->nbr[slot(x->a, 2)].have_bearing);
    assert_false(x->a->nbr[slot(x->a, 3)].have_bearing);
    assert_int_equal(x->base.n_bearings, 3);
    assert_int_equal(x->base.n_msgs, 4);
    assert_int_equal(x->base.msg[0].sender, 1);
    assert_int_equal(x->base.msg[3].sender, 5);
    assert_true(x->base.has_frame);

    /* the base input is accepted, and changes the state (so memcmp can see a write) */
    memcpy(x->copy, x->a, sizeof *x->a);
    assert_true(adse_agent_step(x->copy, &x->f->prm, &x->base, &x->out) >= 0);
    assert_true(memcmp(x->copy, x->a, sizeof *x->a) != 0);
    return x;
}

static void fixture_free(fixture_t *x)
{
    free(x->f);
    free(x->before);
    free(x->copy);
    free(x);
}

typedef struct {
    const char *name;
    void (*mutate)(adse_agent_input_t *in, const adse_agent_t *a, double v);
    double v;
    adse_status_t want;
} bad_case_t;

/* Each case: the base input with one mutation must be rejected with want, the state unchanged. */
static void run_bad_cases(fixture_t *x, const adse_agent_input_t *base, const bad_case_t *cases, size_t n)
{
    size_t c;
    for (c = 0; c < n; ++c) {
        adse_status_t st;
        memcpy(&x->in, base, sizeof x->in);
        cases[c].mutate(&x->in, x->a, cases[c].v);
        memcpy(x->before, x->a, sizeof *x->a);
        st = adse_agent_step(x->a, &x->f->prm, &x->in, &x->out);
        if (st != cases[c].want) {
            fail_msg("%s (%g): got %s, want %s", cases[c].name, cases[c].v, adse_status_str(st),
                     adse_status_str(cases[c].want));
        }
        if (memcmp(x->a, x->before, sizeof *x->a) != 0)
            fail_msg("%s (%g): the state was written", cases[c].name, cases[c].v);
    }
    printf("[ measure  ] %zu rejected inputs, state unchanged\n", n);
}

/* Each case with the mutation applied to base must be accepted (the boundaries). */
static void run_good_cases(fixture_t *x, const adse_agent_input_t *base, const bad_case_t *cases, size_t n)
{
    size_t c;
    for (c = 0; c < n; ++c) {
        adse_status_t st;
        memcpy(&x->in, base, sizeof x->in);
        cases[c].mutate(&x->in, x->a, cases[c].v);
        memcpy(x->copy, x->a, sizeof *x->a);
        st = adse_agent_step(x->copy, &x->f->prm, &x->in, &x->out);
        if (st < 0) fail_msg("%s (%g): got %s, want acceptance", cases[c].name, cases[c].v, adse_status_str(st));
    }
}

#define NCASES(a) (sizeof(a) / sizeof(a)[0])

/* ---- velocity ---- */
static void mu_ux(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->u_b.x = (adse_real_t)v;
}
static void mu_uy(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->u_b.y = (adse_real_t)v;
}
static void mu_uz(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->u_b.z = (adse_real_t)v;
}
static void mu_w(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->w = (adse_real_t)v;
}

static void test_reject_velocity(void **state)
{
    const bad_case_t cases[] = {
        {"u_b.x NaN", mu_ux, NAN, ADSE_E_VEL_NONFINITE},        {"u_b.x +Inf", mu_ux, INFINITY, ADSE_E_VEL_NONFINITE},
        {"u_b.x -Inf", mu_ux, -INFINITY, ADSE_E_VEL_NONFINITE}, {"u_b.y NaN", mu_uy, NAN, ADSE_E_VEL_NONFINITE},
        {"u_b.y +Inf", mu_uy, INFINITY, ADSE_E_VEL_NONFINITE},  {"u_b.y -Inf", mu_uy, -INFINITY, ADSE_E_VEL_NONFINITE},
        {"u_b.z NaN", mu_uz, NAN, ADSE_E_VEL_NONFINITE},        {"u_b.z +Inf", mu_uz, INFINITY, ADSE_E_VEL_NONFINITE},
        {"u_b.z -Inf", mu_uz, -INFINITY, ADSE_E_VEL_NONFINITE}, {"w NaN", mu_w, NAN, ADSE_E_VEL_NONFINITE},
        {"w +Inf", mu_w, INFINITY, ADSE_E_VEL_NONFINITE},       {"w -Inf", mu_w, -INFINITY, ADSE_E_VEL_NONFINITE},
    };
    fixture_t *x = fixture_new();
    (void)state;
    run_bad_cases(x, &x->base, cases, NCASES(cases));
    fixture_free(x);
}

/* ---- camera bearings (the last bearing of the frame, that of agent 5) ---- */
#define LASTB(in) ((in)->bearing[(in)->n_bearings - 1])
static void mb_x(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTB(in).beta.x = (adse_real_t)v;
}
static void mb_y(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTB(in).beta.y = (adse_real_t)v;
}
static void mb_z(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTB(in).beta.z = (adse_real_t)v;
}
static void mb_scale(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTB(in).beta = adse_v3_scale(LASTB(in).beta, (adse_real_t)v);
}
static void mb_scale_first(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->bearing[0].beta = adse_v3_scale(in->bearing[0].beta, (adse_real_t)v);
}
static void mb_id(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTB(in).id = (uint8_t)v;
}
static void mb_dup(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    (void)v;
    LASTB(in).id = in->bearing[0].id;
}
static void mb_count(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->n_bearings = (uint8_t)v;
}

static void test_reject_bearing(void **state)
{
    const double tol = 1e-3; /* bearing_norm_tol of the defaults */
    const bad_case_t cases[] = {
        {"beta.x NaN", mb_x, NAN, ADSE_E_BEARING_NONFINITE},
        {"beta.x +Inf", mb_x, INFINITY, ADSE_E_BEARING_NONFINITE},
        {"beta.x -Inf", mb_x, -INFINITY, ADSE_E_BEARING_NONFINITE},
        {"beta.y NaN", mb_y, NAN, ADSE_E_BEARING_NONFINITE},
        {"beta.y +Inf", mb_y, INFINITY, ADSE_E_BEARING_NONFINITE},
        {"beta.y -Inf", mb_y, -INFINITY, ADSE_E_BEARING_NONFINITE},
        {"beta.z NaN", mb_z, NAN, ADSE_E_BEARING_NONFINITE},
        {"beta.z +Inf", mb_z, INFINITY, ADSE_E_BEARING_NONFINITE},
        {"beta.z -Inf", mb_z, -INFINITY, ADSE_E_BEARING_NONFINITE},
        {"zero bearing", mb_scale, 0.0, ADSE_E_BEARING_ZERO},
        {"|beta| = bearing_zero / 2", mb_scale, 0.5e-3, ADSE_E_BEARING_ZERO},
        {"|beta| = 1.01", mb_scale, 1.01, ADSE_E_BEARING_NORM},
        {"|beta| = 0.99", mb_scale, 0.99, ADSE_E_BEARING_NORM},
        {"|beta| = 1 + 2 tol", mb_scale, 1.0 + 2.0 * tol, ADSE_E_BEARING_NORM},
        {"|beta| = 1 - 2 tol (first bearing)", mb_scale_first, 1.0 - 2.0 * tol, ADSE_E_BEARING_NORM},
        {"|beta| = 0.5", mb_scale, 0.5, ADSE_E_BEARING_NORM},
        {"same neighbour twice", mb_dup, 0.0, ADSE_E_DUPLICATE},
        {"n_bearings = max + 1", mb_count, ADSE_MAX_NEIGHBORS + 1, ADSE_E_COUNT},
        {"n_bearings = 255", mb_count, 255.0, ADSE_E_COUNT},
    };
    const bad_case_t good[] = {
        {"|beta| = 1 + tol/2", mb_scale, 1.0 + 0.5 * tol, ADSE_OK},
        {"|beta| = 1 - tol/2", mb_scale, 1.0 - 0.5 * tol, ADSE_OK},
        {"no bearings in the frame", mb_count, 0.0, ADSE_OK},
        /* detections of robots that are not sensed neighbours: dropped, not a rejected tick (test_agent_camera) */
        {"id not configured (4)", mb_id, 4.0, ADSE_OK},
        {"id >= n_agents (6)", mb_id, 6.0, ADSE_OK},
        {"id 255", mb_id, 255.0, ADSE_OK},
        {"id of self (0)", mb_id, 0.0, ADSE_OK},
        {"id of a neighbour not sensed (3)", mb_id, 3.0, ADSE_OK},
    };
    fixture_t *x = fixture_new();
    (void)state;
    assert_int_equal(x->base.bearing[2].id, 5);
    run_good_cases(x, &x->base, good, NCASES(good));
    run_bad_cases(x, &x->base, cases, NCASES(cases));
    fixture_free(x);
}

/* ---- frame time ---- */
static void mf_rel_t(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->frame_t_us = in->t_us + (int64_t)v;
}
static void mf_rel_last(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    in->frame_t_us = a->last_frame_t_us + (int64_t)v;
}

static void test_reject_frame_time(void **state)
{
    const bad_case_t cases[] = {
        {"frame 1 us in the future", mf_rel_t, 1.0, ADSE_E_FRAME_TIME},
        {"frame 1 s in the future", mf_rel_t, 1e6, ADSE_E_FRAME_TIME},
        {"frame time == last frame", mf_rel_last, 0.0, ADSE_E_FRAME_TIME},
        {"frame before the last frame", mf_rel_last, -1.0, ADSE_E_FRAME_TIME},
        {"frame long before the last frame", mf_rel_last, -1e6, ADSE_E_FRAME_TIME},
    };
    const bad_case_t good[] = {
        {"frame 1 us after the last", mf_rel_last, 1.0, ADSE_OK},
        {"frame at the tick", mf_rel_t, 0.0, ADSE_OK},
    };
    fixture_t *x = fixture_new();
    (void)state;
    /* the last frame was at tick 30, 20 ms before this tick */
    assert_int_equal(x->base.t_us - x->a->last_frame_t_us, FRAME_EVERY * TICK_US);
    run_good_cases(x, &x->base, good, NCASES(good));
    run_bad_cases(x, &x->base, cases, NCASES(cases));
    fixture_free(x);
}

/* ---- messages (msg[0] is from agent 1, msg[3], the last, from agent 5) ---- */
#define LASTM(in) ((in)->msg[(in)->n_msgs - 1])
static void mm_sender(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->msg[0].sender = (uint8_t)v;
}
static void mm_t_last(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    /* relative to the last message accepted from that sender */
    LASTM(in).t_us = a->nbr[slot(a, LASTM(in).sender)].msg.t_us + (int64_t)v;
}
static void mm_replay(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    /* a replay: the sender's message stamped as the one already accepted (the
     * agent keeps only what it reads of a message, the stamp included) */
    (void)v;
    LASTM(in).t_us = a->nbr[slot(a, LASTM(in).sender)].msg.t_us;
}
static void mm_t_now(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).t_us = in->t_us + (int64_t)v;
}
static void mm_dup(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    (void)v;
    in->msg[in->n_msgs] = in->msg[1];
    in->n_msgs++;
}
static void mm_dup_newer(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    /* the same sender twice, the second copy a tick older but still newer than the stored one */
    (void)a;
    (void)v;
    in->msg[in->n_msgs] = in->msg[0];
    in->msg[in->n_msgs].t_us -= 1;
    in->n_msgs++;
}
static void mm_count(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    in->n_msgs = (uint8_t)v;
}
static void mm_last_sender(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).sender = (uint8_t)v;
}
static void mm_nb(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).n_bearings = (uint8_t)v;
}
static void mm_bid(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).bearing_id[1] = (uint8_t)v;
}
static void mm_bid_self(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    (void)v;
    LASTM(in).bearing_id[1] = LASTM(in).sender;
}
static void mm_bid_rep(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    (void)v;
    LASTM(in).bearing_id[2] = LASTM(in).bearing_id[0];
}
static void mm_pose_x(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).pose.p.x = (adse_real_t)v;
}
static void mm_psi(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).pose.psi = (adse_real_t)v;
}
static void mm_pdot(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).p_dot.y = (adse_real_t)v;
}
static void mm_psidot(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).psi_dot = (adse_real_t)v;
}
static void mm_ub(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).u_b.z = (adse_real_t)v;
}
static void mm_w(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).w = (adse_real_t)v;
}
static void mm_bx(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).bearing[1].x = (adse_real_t)v;
}
static void mm_brate(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).bearing_rate[2].z = (adse_real_t)v;
}
static void mm_chi(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).chi_hat[0] = (adse_real_t)v;
}
static void mm_cons_x(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).cons[0].x = (adse_real_t)v;
}
static void mm_cons_z(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).cons[ADSE_CONS_CHANNELS - 1].z = (adse_real_t)v;
}
static void mm_bscale(adse_agent_input_t *in, const adse_agent_t *a, double v)
{
    (void)a;
    LASTM(in).bearing[2] = adse_v3_scale(LASTM(in).bearing[2], (adse_real_t)v);
}

static void test_reject_message(void **state)
{
    const bad_case_t cases[] = {
        /* sender and time */
        {"sender not a neighbour (4)", mm_sender, 4.0, ADSE_E_UNKNOWN_ID},
        {"stale: t == last accepted", mm_t_last, 0.0, ADSE_E_MSG_STALE},
        {"stale: t < last accepted", mm_t_last, -1.0, ADSE_E_MSG_STALE},
        {"stale: t long before last accepted", mm_t_last, -1e6, ADSE_E_MSG_STALE},
        {"stale: replay of the stored message", mm_replay, 0.0, ADSE_E_MSG_STALE},
        {"duplicate sender in the batch", mm_dup, 0.0, ADSE_E_DUPLICATE},
        {"duplicate sender, both copies newer than stored", mm_dup_newer, 0.0, ADSE_E_DUPLICATE},
        {"n_msgs = max + 1", mm_count, ADSE_MAX_NEIGHBORS + 1, ADSE_E_COUNT},
        {"n_msgs = 255", mm_count, 255.0, ADSE_E_COUNT},
        /* adse_msg_validate failures */
        {"sender >= n_agents", mm_last_sender, 6.0, ADSE_E_MSG_FIELD},
        {"msg n_bearings > max", mm_nb, ADSE_MAX_NEIGHBORS + 1, ADSE_E_MSG_FIELD},
        {"msg bearing id >= n_agents", mm_bid, 6.0, ADSE_E_MSG_FIELD},
        {"msg bearing id == sender", mm_bid_self, 0.0, ADSE_E_MSG_FIELD},
        {"msg bearing id repeated", mm_bid_rep, 0.0, ADSE_E_MSG_FIELD},
        {"msg chi_hat < 0", mm_chi, -0.5, ADSE_E_MSG_FIELD},
        {"msg pose.p.x NaN", mm_pose_x, NAN, ADSE_E_MSG_NONFINITE},
        {"msg pose.psi +Inf", mm_psi, INFINITY, ADSE_E_MSG_NONFINITE},
        {"msg p_dot.y -Inf", mm_pdot, -INFINITY, ADSE_E_MSG_NONFINITE},
        {"msg psi_dot NaN", mm_psidot, NAN, ADSE_E_MSG_NONFINITE},
        {"msg u_b.z +Inf", mm_ub, INFINITY, ADSE_E_MSG_NONFINITE},
        {"msg w NaN", mm_w, NAN, ADSE_E_MSG_NONFINITE},
        {"msg bearing.x NaN", mm_bx, NAN, ADSE_E_MSG_NONFINITE},
        {"msg bearing_rate.z -Inf", mm_brate, -INFINITY, ADSE_E_MSG_NONFINITE},
        {"msg chi_hat NaN", mm_chi, NAN, ADSE_E_MSG_NONFINITE},
        {"msg cons.x +Inf", mm_cons_x, INFINITY, ADSE_E_MSG_NONFINITE},
        {"msg cons.z NaN", mm_cons_z, NAN, ADSE_E_MSG_NONFINITE},
        {"msg |bearing| = 1.01", mm_bscale, 1.01, ADSE_E_MSG_BEARING},
        {"msg |bearing| = 0.99", mm_bscale, 0.99, ADSE_E_MSG_BEARING},
    };
    const bad_case_t good[] = {
        {"message at the tick time", mm_t_now, 0.0, ADSE_OK},
        /* clocks are per agent (adse/agent.h, 'Clocks'): a sender's clock ahead of ours is no fault */
        {"sender's clock 1 us ahead", mm_t_now, 1.0, ADSE_OK},
        {"sender's clock 1 s ahead", mm_t_now, 1e6, ADSE_OK},
        {"1 us newer than the stored one", mm_t_last, 1.0, ADSE_OK},
        {"no messages", mm_count, 0.0, ADSE_OK},
    };
    fixture_t *x = fixture_new();
    (void)state;
    assert_int_equal(LASTM(&x->base).n_bearings, 3);
    run_good_cases(x, &x->base, good, NCASES(good));
    run_bad_cases(x, &x->base, cases, NCASES(cases));

    /* adse_agent_check_msg tells the same for a single message */
    assert_int_equal(adse_agent_check_msg(x->a, &x->f->prm, &x->base.msg[3], x->base.t_us), ADSE_OK);
    x->in = x->base;
    mm_t_last(&x->in, x->a, 0.0);
    assert_int_equal(adse_agent_check_msg(x->a, &x->f->prm, &x->in.msg[3], x->in.t_us), ADSE_E_MSG_STALE);
    x->in = x->base;
    mm_sender(&x->in, x->a, 4.0);
    assert_int_equal(adse_agent_check_msg(x->a, &x->f->prm, &x->in.msg[0], x->in.t_us), ADSE_E_UNKNOWN_ID);
    fixture_free(x);
}

/* ---- tick time (no frame, no messages: nothing else depends on t_us) ---- */
static void md_t(adse_agent_input_t *in, const adse_agent_t *a, double v) { in->t_us = a->t_prev_us + (int64_t)v; }

static void test_reject_dt(void **state)
{
    fixture_t *x = fixture_new();
    const double max_dt = (double)x->f->prm.max_dt_us;
    const bad_case_t cases[] = {
        {"dt = 0 (same t_us)", md_t, 0.0, ADSE_E_DT},
        {"dt = -1 us", md_t, -1.0, ADSE_E_DT},
        {"dt = -1 s", md_t, -1e6, ADSE_E_DT},
    };
    const bad_case_t good[] = {
        {"dt = 1 us", md_t, 1.0, ADSE_OK},
        {"dt = max_dt", md_t, max_dt, ADSE_OK},
    };
    adse_agent_input_t base = x->base;
    (void)state;
    base.has_frame = false;
    base.n_bearings = 0u;
    base.n_msgs = 0u;
    run_good_cases(x, &base, good, NCASES(good));
    run_bad_cases(x, &base, cases, NCASES(cases));
    fixture_free(x);
}

/*
 * A tick beyond max_dt_us (our clock jumped 10 s ahead, or the board stalled;
 * the senders' clocks did not): a resume (adse/agent.h, 'Time gaps'). It must
 * be exactly one nominal tick with the held messages dropped: the same step,
 * bit for bit, as a copy whose held messages are cleared stepping the same
 * input one tick later; the offsets are learnt again, so the next tick's
 * messages are fresh; and every later tick steps (before, every one was
 * refused: dt stays beyond max_dt_us after a jump).
 */
static void test_resume_after_gap(void **state)
{
    fixture_t *x = fixture_new();
    const adse_params_t *prm = &x->f->prm;
    const int64_t jumps[] = {prm->max_dt_us + 1, 10000000, 1000000000};
    adse_agent_output_t ref;
    int j, k;
    (void)state;
    for (j = 0; j < (int)NCASES(jumps); ++j) {
        const int64_t jump = jumps[j] - prm->tick_us; /* dt = jumps[j] */
        adse_agent_input_t in = x->base;
        uint64_t ignored;
        memcpy(x->copy, x->a, sizeof *x->a);
        for (k = 0; k < (int)x->copy->cfg.n_nbrs; ++k) x->copy->nbr[k].have_msg = false;
        assert_true(adse_agent_step(x->copy, prm, &x->base, &ref) >= 0);
        memcpy(x->before, x->a, sizeof *x->a);
        in.t_us += jump;
        in.frame_t_us += jump;
        assert_int_equal(adse_agent_step(x->before, prm, &in, &x->out), ADSE_W_RESUMED);
        assert_int_equal(x->before->counters.n_resumed, x->a->counters.n_resumed + 1u);
        assert_memory_equal(&x->out.u_cmd_b, &ref.u_cmd_b, sizeof ref.u_cmd_b);
        assert_memory_equal(&x->out.w_cmd, &ref.w_cmd, sizeof ref.w_cmd);
        assert_memory_equal(&x->out.msg.pose, &ref.msg.pose, sizeof ref.msg.pose);
        assert_memory_equal(x->out.msg.chi_hat, ref.msg.chi_hat, sizeof ref.msg.chi_hat);
        assert_true(x->out.msg.t_us == ref.msg.t_us + jump);
        for (k = 0; k < (int)in.n_msgs; ++k) {
            const adse_nbr_state_t *n = &x->before->nbr[slot(x->before, in.msg[k].sender)];
            assert_true(n->have_msg);
            assert_true(n->off_us == in.t_us - in.msg[k].t_us); /* learnt again, jump included */
        }
        /* the next tick: its messages (the senders' clocks one tick on) are fresh, and it steps */
        ignored = x->before->counters.n_msgs_ignored;
        in.t_us += prm->tick_us;
        in.has_frame = false;
        in.n_bearings = 0u;
        for (k = 0; k < (int)in.n_msgs; ++k) in.msg[k].t_us += prm->tick_us;
        assert_int_equal(adse_agent_step(x->before, prm, &in, &x->out), ADSE_OK);
        assert_true(x->before->counters.n_msgs_ignored == ignored); /* senders fresh, the others dropped */
    }
    fixture_free(x);
}

/* Broadcast schedule (adse/agent.h, 'Broadcast'): every tick by default; at a period of 10 ticks the
 * first tick and every 10th after it, whatever the tick's jitter below half a tick. */
static void test_broadcast_schedule(void **state)
{
    adse_team_t *f = adse_team_new();
    const int64_t tick = 2000;
    int k, i, n_sent = 0;
    (void)state;
    team_setup(f, ADSE_MOTION_ACTIVE, 1u);
    for (k = 0; k < 5; ++k) {
        adse_team_tick(f);
        for (i = 0; i < f->n; ++i) assert_true(f->out[i].send);
    }
    f->prm.broadcast_period_us = 10 * tick;
    /* the default integral gains are unstable held 10 ticks (adse/consensus.h); halved they pass */
    assert_int_equal(adse_params_check(&f->prm), ADSE_E_PARAM);
    f->prm.cons.k_i = f->prm.cons_outer.k_i = ADSE_R(5.0);
    assert_int_equal(adse_params_check(&f->prm), ADSE_OK);
    for (k = 5; k < 45; ++k) {
        adse_team_tick(f);
        /* the last broadcast was at tick 4 (every tick until then): the next at 14, 24, 34, 44 */
        assert_true(f->out[0].send == ((k - 4) % 10 == 0));
        n_sent += f->out[0].send ? 1 : 0;
    }
    assert_int_equal(n_sent, 4);
    f->prm.broadcast_period_us = f->prm.max_msg_age_us + 1;
    assert_int_equal(adse_params_check(&f->prm), ADSE_E_PARAM);
    free(f);
}

/* ---- uninitialised agent ---- */
static void test_reject_uninitialised(void **state)
{
    fixture_t *x = fixture_new();
    adse_agent_t *u = (adse_agent_t *)malloc(sizeof *u);
    adse_agent_input_t first;
    int pattern;
    (void)state;
    assert_non_null(u);
    /* a first-tick input (no messages) for a team member that is not initialised */
    first = x->base;
    first.n_msgs = 0u;
    for (pattern = 0; pattern < 3; ++pattern) {
        if (pattern == 0) memset(u, 0, sizeof *u);
        if (pattern == 1) memset(u, 0xA5, sizeof *u);
        if (pattern == 2) {
            memcpy(u, x->a, sizeof *u);
            u->magic ^= 1u;
        } /* a corrupted live state */
        memcpy(x->before, u, sizeof *u);
        assert_int_equal(adse_agent_step(u, &x->f->prm, &first, &x->out), ADSE_E_STATE);
        assert_memory_equal(u, x->before, sizeof *u);
        assert_int_equal(adse_agent_step(u, &x->f->prm, &x->base, &x->out), ADSE_E_STATE);
        assert_memory_equal(u, x->before, sizeof *u);
        assert_int_equal(adse_agent_check_msg(u, &x->f->prm, &x->base.msg[0], x->base.t_us), ADSE_E_STATE);
    }
    free(u);
    fixture_free(x);
}

/* ================================================================ bearings between frames (7) */

/*
 * Two agents in mutual view, constant velocities and yaw rates (the test's,
 * HOLD motion), estimates at the truth so chi_hat(0) is right. At the last
 * tick before each frame (18 ms after the previous one) compare the bearing
 * each agent holds with the true one, with predict_bearings on and off.
 * Held: the error is |beta'| * 18 ms, measured 1.0e-2. Predicted by (7),
 * one Euler step per tick with the rate at the current (predicted)
 * bearing: global error ~ 9 dt^2 |beta''| / 2 ~ 2e-6 plus the effect of the
 * chi_hat/psi_ij errors; measured 1.9e-6 in float and double (ratio 5200);
 * asserted ratio > 1000.
 */
static void run_two(bool predict, double *err_max)
{
    static const double P2[2][3] = {{0.0, 0.0, 1.0}, {2.0, 0.5, 1.3}};
    static const double PSI2[2] = {0.2, -2.5};
    static const adse_team_edge_t E2[2] = {{0, 1}, {1, 0}};
    static const double U2[2][3] = {{0.4, 0.3, 0.1}, {-0.3, 0.5, -0.05}};
    static const double W2[2] = {0.2, -0.3};
    adse_team_t *f = adse_team_new();
    adse_params_t prm;
    int i, k;
    adse_params_default(&prm);
    prm.motion = ADSE_MOTION_HOLD;
    prm.predict_bearings = predict;
    adse_team_setup(f, &prm, 2, &P2[0][0], PSI2, E2, 2, &P2[0][0], PSI2);
    f->fixed_vel = true;
    for (i = 0; i < 2; ++i) {
        memcpy(f->u[i], U2[i], sizeof f->u[i]);
        f->w[i] = W2[i];
    }
    *err_max = 0.0;
    for (k = 0; k < 500; ++k) {
        const bool measure = f->k % FRAME_EVERY == FRAME_EVERY - 1 && f->k > 2 * FRAME_EVERY;
        double tb[2][3];
        if (measure) {
            adse_team_true_bearing(f, 0, 1, tb[0]); /* truth at this tick's time */
            adse_team_true_bearing(f, 1, 0, tb[1]);
        }
        adse_team_tick(f);
        for (i = 0; measure && i < 2; ++i) {
            /* the bearing the agent holds at this tick (propagated to its t_us) */
            const adse_vec3_t held = f->out[i].msg.bearing[0];
            const double e0 = (double)held.x - tb[i][0], e1 = (double)held.y - tb[i][1], e2 = (double)held.z - tb[i][2];
            assert_int_equal(f->out[i].msg.n_bearings, 1);
            assert_int_equal(f->out[i].msg.bearing_id[0], 1 - i);
            *err_max = fmax(*err_max, sqrt(e0 * e0 + e1 * e1 + e2 * e2));
        }
    }
    assert_true(f->ag[0].nbr[0].sfm_active);
    free(f);
}

static void test_bearing_prediction_between_frames(void **state)
{
    double e_pred, e_hold;
    (void)state;
    run_two(true, &e_pred);
    run_two(false, &e_hold);
    printf("[ measure  ] max bearing error before a frame: predicted %.3g, held %.3g, ratio %.1f\n", e_pred, e_hold,
           e_hold / e_pred);
    assert_true(e_hold > 5e-3); /* the motion does move the bearings */
    assert_true(e_pred * 1000.0 < e_hold);
}

/* ================================================================ closed loop */

#define RUN_TICKS 4000 /* 8 s */

typedef struct {
    double chi_err;       /* final max |chi-tilde| over the owned edges [1/m] */
    double t_conv;        /* from when on every |chi-tilde| < 0.01 (-1: not at the end) [s] */
    int n_active;         /* active SfM observers at the end */
    double d_err0, d_err; /* max relative error of the 15 estimated distances, at start and end */
    double lbar_mean;     /* time mean of the true lambda-bar [m^2/s^2] */
    double speed_dev;     /* max | |u_cmd| / sqrt(2 nu*) - 1 | */
} run_result_t;

static double dist_err_max(const adse_team_t *f)
{
    double e = 0.0;
    int i, j;
    for (i = 0; i < f->n; ++i) {
        for (j = i + 1; j < f->n; ++j) {
            const double dh = (double)adse_v3_norm(adse_v3_sub(f->ag[j].pose.p, f->ag[i].pose.p));
            e = fmax(e, fabs(dh / adse_team_dist(f->p[i], f->p[j]) - 1.0));
        }
    }
    return e;
}

static void run_team(adse_motion_t motion, long ticks, run_result_t *r)
{
    adse_team_t *f = adse_team_new();
    memset(r, 0, sizeof *r);
    r->t_conv = -1.0;
    team_setup(f, motion, 1u);
    r->d_err0 = dist_err_max(f);
    while (f->k < ticks) {
        adse_team_tick(f);
        r->chi_err = chi_err_max(f, &r->n_active);
        if (r->chi_err < 0.01) {
            if (r->t_conv < 0.0) r->t_conv = (double)f->k * 2e-3;
        } else {
            r->t_conv = -1.0;
        }
    }
    r->d_err = dist_err_max(f);
    r->lbar_mean = f->lbar_sum / (double)f->lbar_n;
    r->speed_dev = f->speed_dev_max;
    printf("[ measure  ] %s: |chi-tilde| < 0.01 from t = %.3f s, final max %.3g 1/m (%d observers)\n",
           motion == ADSE_MOTION_ACTIVE ? "active" : "random", r->t_conv, r->chi_err, r->n_active);
    printf("[ measure  ] %s: max distance rel. error %.3g -> %.3g; max | |u_cmd|/sqrt(2 nu*) - 1 | = %.3g; "
           "mean true lambda-bar %.4g m^2/s^2\n",
           motion == ADSE_MOTION_ACTIVE ? "active" : "random", r->d_err0, r->d_err, r->speed_dev, r->lbar_mean);
    free(f);
}

/*
 * 8 s of the team with the paper's defaults and the active law (12).
 * Measured (default seed 1, float and double alike): every owned
 * |chi-tilde| < 0.01 1/m from t = 2.02 s on (paper: 4.16 s with full quadrotor
 * dynamics), final max 6.0e-5 1/m; asserted: converged, and staying
 * converged over the last 2 s at least.
 *
 * Speed norm: u(0) has |u|^2/2 = nu* exactly and the law's norm update
 * nu+ = nu* + (nu - nu*) e^{-k_nu dt} keeps it there up to rounding, which
 * it contracts by e^{-k_nu dt} = 0.98 per tick: the deviation stays at a few
 * tens of eps (measured 19 eps float, 13 eps double); asserted 100 eps.
 *
 * Scale: the distance term of (6) pulls |p_hat_ij| to 1/chi_hat on the
 * reciprocal edges, and bearing rigidity carries the scale to every pair.
 * With chi-tilde ~ 6e-5 1/m at d ~ 2-3 m (1.8e-4 relative) and the filter's
 * lag behind the moving team, measured max relative error over all 15
 * pairs 3.3e-4 (from 0.64 at t = 0); asserted 3e-3 (9x margin, still 200x
 * below the initial error).
 */
static void test_closed_loop_active(void **state)
{
    run_result_t r;
    (void)state;
    run_team(ADSE_MOTION_ACTIVE, RUN_TICKS, &r);
    assert_int_equal(r.n_active, N_RECIPROCAL);
    assert_true(r.chi_err < 0.01);
    assert_true(r.t_conv >= 0.0 && r.t_conv <= 6.0);
    assert_true(r.speed_dev <= 100.0 * (double)ADSE_REAL_EPS);
    assert_true(r.d_err0 > 0.3);
    assert_true(r.d_err < 3e-3);
}

/*
 * The same team under random motion at the same constant speed (paper case
 * 2): the time mean of the true lambda-bar over the 8 s is lower than under
 * the active law. Measured (float and double alike; the motion does not
 * depend on the seeded initial estimate): active 1.144, random 0.0484
 * m^2/s^2, ratio 23.6 (paper, Fig. 3a: "approximately by a factor of 10");
 * asserted ratio > 10. Under random motion the estimates also converge,
 * later (|chi-tilde| < 0.01 from 4.37 s vs 2.02 s).
 */
static void test_closed_loop_random_less_excited(void **state)
{
    run_result_t act, rnd;
    (void)state;
    run_team(ADSE_MOTION_ACTIVE, RUN_TICKS, &act);
    run_team(ADSE_MOTION_RANDOM, RUN_TICKS, &rnd);
    printf("[ measure  ] mean true lambda-bar: active %.4g, random %.4g, ratio %.2f\n", act.lbar_mean, rnd.lbar_mean,
           act.lbar_mean / rnd.lbar_mean);
    assert_true(rnd.speed_dev <= 100.0 * (double)ADSE_REAL_EPS);
    assert_true(rnd.lbar_mean > 0.0);
    assert_true(act.lbar_mean > 10.0 * rnd.lbar_mean);
}

/* Two identical 1 s runs: bit-identical agent states and outputs. */
static void test_deterministic(void **state)
{
    adse_team_t *a = adse_team_new(), *b = adse_team_new();
    int i;
    (void)state;
    team_setup(a, ADSE_MOTION_ACTIVE, 1u);
    team_setup(b, ADSE_MOTION_ACTIVE, 1u);
    while (a->k < 500) {
        adse_team_tick(a);
        adse_team_tick(b);
    }
    for (i = 0; i < N_AG; ++i) {
        assert_true(a->ag[i].counters.n_ticks == 500u);
        assert_memory_equal(&a->ag[i], &b->ag[i], sizeof a->ag[i]);
        assert_memory_equal(&a->out[i], &b->out[i], sizeof a->out[i]);
    }
    /* and the run did something: the states moved away from the initial ones */
    team_setup(b, ADSE_MOTION_ACTIVE, 1u);
    assert_true(memcmp(&a->ag[0], &b->ag[0], sizeof a->ag[0]) != 0);
    free(a);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params_default_paper),
        cmocka_unit_test(test_params_check_rejects),
        cmocka_unit_test(test_init_rejects_bad_config),
        cmocka_unit_test(test_team_is_rigid),
        cmocka_unit_test(test_reject_velocity),
        cmocka_unit_test(test_reject_bearing),
        cmocka_unit_test(test_reject_frame_time),
        cmocka_unit_test(test_reject_message),
        cmocka_unit_test(test_reject_dt),
        cmocka_unit_test(test_resume_after_gap),
        cmocka_unit_test(test_broadcast_schedule),
        cmocka_unit_test(test_reject_uninitialised),
        cmocka_unit_test(test_bearing_prediction_between_frames),
        cmocka_unit_test(test_closed_loop_active),
        cmocka_unit_test(test_closed_loop_random_less_excited),
        cmocka_unit_test(test_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
