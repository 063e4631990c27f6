/*
 * test_consensus.c - PI dynamic average consensus (adse/consensus.h).
 *
 * All tests run on the ring of 6 nodes C6: connected, degree 2, Laplacian
 * eigenvalues {0, 1, 1, 3, 3, 4}. Its largest eigenvalue 4 = 2 * max_degree
 * attains the Gershgorin bound used by adse_consensus_params_check, so the
 * stability check is tight on this graph and can be tested both ways.
 * Nodes are updated synchronously (every step from the previous states).
 */
#include "adse_test.h"
#include "adse/consensus.h"

#define N 6
#define DT ADSE_R(0.002)

static const adse_consensus_params_t PRM = {ADSE_R(1.0), ADSE_R(1.0), ADSE_R(2.0)}; /* gamma, k_p, k_i */

/* One synchronous step of the ring; r[i] inputs. */
static void ring_step(adse_consensus_t *c, const adse_consensus_params_t *prm, const adse_real_t *r, adse_real_t dt)
{
    adse_consensus_t old[N], nb[2];
    int i;
    for (i = 0; i < N; ++i) old[i] = c[i];
    for (i = 0; i < N; ++i) {
        nb[0] = old[(i + 1) % N];
        nb[1] = old[(i + N - 1) % N];
        c[i] = old[i];
        adse_consensus_step(&c[i], prm, r[i], nb, 2, dt);
    }
}

static double mean_of(const adse_real_t *r)
{
    double s = 0.0;
    int i;
    for (i = 0; i < N; ++i) s += (double)r[i];
    return s / N;
}

static double sum_z(const adse_consensus_t *c)
{
    double s = 0.0;
    int i;
    for (i = 0; i < N; ++i) s += (double)c[i].z;
    return s;
}

/* Constant inputs, x_i(0) = r_i, z = 0: every x_i -> avg r and sum z stays put. */
static void test_constant_inputs_converge_to_average(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("consensus_constant", 11u);
    adse_consensus_t c[N];
    adse_real_t r[N];
    double avg, z0, zdrift = 0.0;
    int i, k;
    (void)state;
    for (i = 0; i < N; ++i) {
        r[i] = (adse_real_t)adse_test_rng_range(&rng, -5.0, 5.0);
        adse_consensus_init(&c[i], r[i]);
    }
    avg = mean_of(r);
    z0 = sum_z(c);
    /* 20 s: the slowest mode of C6 with these gains decays as exp(-t) (mu = 0:
     * rate gamma = 1; mu = 1: s^2 + 2 s + 4, Re s = -1), so the initial error
     * (<= 10) is below 1e-7 at the end. */
    for (k = 0; k < 10000; ++k) {
        ring_step(c, &PRM, r, DT);
        zdrift = fmax(zdrift, fabs(sum_z(c) - z0));
    }
    /* Tolerance: the decay above leaves ~2e-8 (double); float rounding of x
     * (~1e-7 relative per step on |x| <= 5, damped by gamma) measured ~1e-6. */
    for (i = 0; i < N; ++i) ADSE_ASSERT_NEAR(c[i].x, avg, ADSE_TEST_TOL(2e-5, 1e-7));
    /* sum z is invariant exactly in exact arithmetic (L symmetric); the drift is
     * rounding only: measured 1.2e-5 (float), 7e-15 (double) over 10^4 steps. */
    printf("[ info     ] max |sum z - sum z0| over the run = %.3g\n", zdrift);
    ADSE_ASSERT_NEAR(zdrift, 0.0, ADSE_TEST_TOL(1e-4, 1e-11));
}

/* Arbitrary initial x and z: same limit (robust to initialisation). */
static void test_arbitrary_initial_state_converges(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("consensus_init", 23u);
    adse_consensus_t c[N];
    adse_real_t r[N];
    double avg, z0, sx0 = 0.0;
    int i, k;
    (void)state;
    for (i = 0; i < N; ++i) {
        r[i] = (adse_real_t)adse_test_rng_range(&rng, -1.0, 1.0);
        c[i].x = (adse_real_t)adse_test_rng_range(&rng, -20.0, 20.0);
        c[i].z = (adse_real_t)adse_test_rng_range(&rng, -20.0, 20.0);
        sx0 += (double)c[i].x;
    }
    avg = mean_of(r);
    z0 = sum_z(c);
    /* The start must actually be wrong for the test to mean anything. */
    assert_true(fabs((double)c[0].x - avg) > 0.5);
    /* 30 s: initial error <= ~60 (z enters through k_i L z), decaying as exp(-t):
     * 60 e^-30 ~ 6e-12. */
    for (k = 0; k < 15000; ++k) ring_step(c, &PRM, r, DT);
    /* Tolerances as in the constant-input test, scaled by the 4x larger states. */
    for (i = 0; i < N; ++i) ADSE_ASSERT_NEAR(c[i].x, avg, ADSE_TEST_TOL(1e-4, 1e-9));
    ADSE_ASSERT_NEAR(sum_z(c), z0, ADSE_TEST_TOL(1e-3, 1e-10));
}

/* Complex helpers for the frequency response (C99 complex is avoided to keep the
 * tests independent of <complex.h>). */
static double gain_mode(double gamma, double k_p, double k_i, double mu, double w)
{
    /* x = gamma s / (s^2 + (gamma + k_p mu) s + k_i^2 mu^2) r at s = j w. */
    const double re = k_i * k_i * mu * mu - w * w, im = (gamma + k_p * mu) * w;
    return gamma * w / sqrt(re * re + im * im);
}

/*
 * Time-varying inputs r_i = a_i + A sin(w t + phi_i). Decompose r into the
 * average (mu = 0) and the disagreement (mu > 0). Linear, so in steady state:
 *  - avg x follows avg r through gamma / (s + gamma): error amplitude
 *    |avg r|_amp * w / sqrt(w^2 + gamma^2)  (<= |d(avg r)/dt| / gamma);
 *  - each disagreement mode mu appears in x through G_mu(s) = gamma s / (s^2 +
 *    (gamma + k_p mu) s + k_i^2 mu^2), ~ gamma w / (k_i mu)^2 at low w.
 * So |x_i - avg r| <= E_avg + max_mu |G_mu(j w)| * ||c_perp||_2, with c_perp the
 * complex amplitude vector of the disagreement. The constants a_i decay.
 */
static void test_tracks_time_varying_average(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("consensus_tracking", 37u);
    const double A = 1.0, w = 0.5, gamma = (double)PRM.gamma, k_p = (double)PRM.k_p, k_i = (double)PRM.k_i;
    const double mus[3] = {1.0, 3.0, 4.0};
    double a[N], phi[N], cre[N], cim[N], mre = 0.0, mim = 0.0, perp = 0.0, gmax = 0.0, bound, err_max = 0.0;
    adse_consensus_t c[N];
    adse_real_t r[N];
    int i, k;
    (void)state;
    for (i = 0; i < N; ++i) {
        a[i] = adse_test_rng_range(&rng, -1.0, 1.0);
        phi[i] = adse_test_rng_range(&rng, 0.0, 6.283185307179586);
        cre[i] = A * cos(phi[i]);
        cim[i] = A * sin(phi[i]);
        mre += cre[i] / N;
        mim += cim[i] / N;
        adse_consensus_init(&c[i], (adse_real_t)a[i]);
    }
    for (i = 0; i < N; ++i) perp += (cre[i] - mre) * (cre[i] - mre) + (cim[i] - mim) * (cim[i] - mim);
    perp = sqrt(perp);
    for (i = 0; i < 3; ++i) gmax = fmax(gmax, gain_mode(gamma, k_p, k_i, mus[i], w));
    bound = sqrt(mre * mre + mim * mim) * w / sqrt(w * w + gamma * gamma) + gmax * perp;

    /* 40 s; transients (rate >= 1/s) are below 1e-8 after 20 s, where measuring starts. */
    for (k = 1; k <= 20000; ++k) {
        const double t = (double)k * (double)DT;
        double ravg = 0.0;
        for (i = 0; i < N; ++i) {
            /* inputs at the start of the step (Euler holds them over the step) */
            r[i] = (adse_real_t)(a[i] + A * sin(w * (t - (double)DT) + phi[i]));
        }
        ring_step(c, &PRM, r, DT);
        if (k < 10000) continue;
        for (i = 0; i < N; ++i) ravg += a[i] / N + A * sin(w * t + phi[i]) / N;
        for (i = 0; i < N; ++i) err_max = fmax(err_max, fabs((double)c[i].x - ravg));
    }
    printf("[ info     ] tracking: max error %.4g, derived bound %.4g (|avg r'|/gamma = %.4g)\n", err_max, bound,
           sqrt(mre * mre + mim * mim) * w / gamma);
    /* The bound is an exact steady-state amplitude per component; 3% covers the
     * Euler discretisation at w dt = 1e-3 and the triangle inequality is the
     * only slack. Also require the bound to be informative (error >= 30% of it),
     * so that a filter that tracks nothing cannot pass by luck. */
    ADSE_ASSERT_NEAR(err_max, 0.0, 1.03 * bound);
    ADSE_ASSERT_NEAR(err_max, bound, 0.7 * bound);
}

/* Runs the ring from an alternating start (the mu = 4 mode, the one that goes
 * unstable first) and returns max |x_i - avg r| after n steps. */
static double run_alternating(const adse_consensus_params_t *prm, adse_real_t dt, int n)
{
    adse_consensus_t c[N];
    adse_real_t r[N];
    double e = 0.0;
    int i, k;
    for (i = 0; i < N; ++i) {
        r[i] = ADSE_R(0.0);
        c[i].x = (i % 2) ? ADSE_R(1.0) : ADSE_R(-1.0);
        c[i].z = ADSE_R(0.0);
    }
    for (k = 0; k < n; ++k) ring_step(c, prm, r, dt);
    for (i = 0; i < N; ++i) e = fmax(e, fabs((double)c[i].x));
    return e;
}

static void test_params_check_matches_stability(void **state)
{
    /* Integral-limited gains: condition (a) dt k_i^2 mu^2 < gamma + k_p mu at
     * mu = 4 gives dt < 3/1600 = 1.875 ms; (b) would allow 667 ms. */
    const adse_consensus_params_t pi = {ADSE_R(1.0), ADSE_R(0.5), ADSE_R(10.0)};
    /* Proportional-limited: (b) dt (1 + 100 * 4) < 2 -> dt < 4.988 ms. */
    const adse_consensus_params_t pp = {ADSE_R(1.0), ADSE_R(100.0), ADSE_R(0.0)};
    adse_consensus_params_t bad = PRM;
    double e_ok, e_bad;
    (void)state;

    assert_int_equal(adse_consensus_params_check(&pi, ADSE_R(0.0016), 2), ADSE_OK);
    assert_int_equal(adse_consensus_params_check(&pi, ADSE_R(0.0022), 2), ADSE_E_PARAM);
    /* The check says what the simulation does. Per-step modulus at 2.2 ms is
     * sqrt(1 - a dt + b dt^2) = 1.00057 (grows e^11 in 20000 steps); at 1.6 ms
     * 0.99965 (decays e^-7). Thresholds 1e2 and 1e-2 sit between. */
    e_ok = run_alternating(&pi, ADSE_R(0.0016), 20000);
    e_bad = run_alternating(&pi, ADSE_R(0.0022), 20000);
    printf("[ info     ] alternating mode after 20000 steps: %.3g at 1.6 ms, %.3g at 2.2 ms\n", e_ok, e_bad);
    ADSE_ASSERT_NEAR(e_ok, 0.0, 1e-2);
    assert_true(e_bad > 1e2);

    assert_int_equal(adse_consensus_params_check(&pp, ADSE_R(0.0049), 2), ADSE_OK);
    assert_int_equal(adse_consensus_params_check(&pp, ADSE_R(0.0051), 2), ADSE_E_PARAM);
    e_ok = run_alternating(&pp, ADSE_R(0.0049), 500);
    e_bad = run_alternating(&pp, ADSE_R(0.0051), 500);
    /* moduli |1 - 401 dt|: 0.9649 and 1.0451, i.e. e^-18 and e^+22 after 500
     * steps (few enough that float does not overflow to inf/NaN). */
    ADSE_ASSERT_NEAR(e_ok, 0.0, 1e-2);
    assert_true(e_bad > 1e2);

    /* Degree 0: only gamma dt < 2 matters. */
    assert_int_equal(adse_consensus_params_check(&pi, ADSE_R(1.9), 0), ADSE_OK);
    assert_int_equal(adse_consensus_params_check(&pi, ADSE_R(2.1), 0), ADSE_E_PARAM);

    /* Hostile inputs. */
    assert_int_equal(adse_consensus_params_check(&PRM, ADSE_R(0.0), 2), ADSE_E_DT);
    assert_int_equal(adse_consensus_params_check(&PRM, ADSE_R(-0.002), 2), ADSE_E_DT);
    assert_int_equal(adse_consensus_params_check(&PRM, (adse_real_t)NAN, 2), ADSE_E_DT);
    assert_int_equal(adse_consensus_params_check(&PRM, DT, -1), ADSE_E_PARAM);
    bad.gamma = ADSE_R(0.0);
    assert_int_equal(adse_consensus_params_check(&bad, DT, 2), ADSE_E_PARAM);
    bad = PRM;
    bad.k_i = ADSE_R(-1.0);
    assert_int_equal(adse_consensus_params_check(&bad, DT, 2), ADSE_E_PARAM);
    bad = PRM;
    bad.k_p = (adse_real_t)INFINITY;
    assert_int_equal(adse_consensus_params_check(&bad, DT, 2), ADSE_E_PARAM);
    /* The default-ish gains used above pass at 2 ms for degree up to 5. */
    assert_int_equal(adse_consensus_params_check(&PRM, DT, 5), ADSE_OK);
}

static void test_init_and_isolated_node(void **state)
{
    adse_consensus_t c;
    int k;
    (void)state;
    adse_consensus_init(&c, ADSE_R(3.0));
    ADSE_ASSERT_NEAR(c.x, 3.0, 0.0);
    ADSE_ASSERT_NEAR(c.z, 0.0, 0.0);
    /* No neighbours: x' = gamma (r - x), a first-order lag; after 10 s at
     * gamma = 1 the error is 5 e^-10 = 2.3e-4 (Euler: (1 - 0.002)^5000 -> 2.26e-4). */
    for (k = 0; k < 5000; ++k) adse_consensus_step(&c, &PRM, ADSE_R(-2.0), NULL, 0, DT);
    ADSE_ASSERT_NEAR(c.x, -2.0 + 5.0 * pow(1.0 - 0.002, 5000.0), ADSE_TEST_TOL(1e-5, 1e-12));
    ADSE_ASSERT_NEAR(c.z, 0.0, 0.0);
}

/*
 * Held states (adse_consensus_step_held): node i broadcasts every HOLD steps
 * (staggered phases), its neighbours hold that broadcast in between. On the
 * held pairs sum_i z_i stays where it started (0) up to rounding; the plain
 * step, each node on its current state against held neighbours, lets it drift
 * with the inputs' changes (the failure measured on paper-1 at a 50 Hz
 * broadcast: adse/consensus.h). Inputs: a start-up transient of 1e6 decaying
 * to O(1) values, as lambda^p does from lambda_floor.
 */
#define HOLD 10
static double held_run(int held, double *avg_err)
{
    static const adse_consensus_params_t FAST = {ADSE_R(20.0), ADSE_R(1.0),
                                                 ADSE_R(2.0)}; /* gamma: the transient gone */
    adse_consensus_t c[N], sent[N], nb[2];
    adse_real_t r[N];
    int i, k;
    for (i = 0; i < N; ++i) {
        adse_consensus_init(&c[i], ADSE_R(1e6));
        sent[i] = c[i];
    }
    for (k = 0; k < 3000; ++k) {
        const adse_consensus_t *hold = sent; /* what the neighbours hold of each node */
        adse_consensus_t next[N];
        for (i = 0; i < N; ++i) r[i] = (adse_real_t)(1e6 * exp(-0.01 * k) + 1.0 + 0.5 * i);
        for (i = 0; i < N; ++i) {
            nb[0] = hold[(i + 1) % N];
            nb[1] = hold[(i + N - 1) % N];
            next[i] = c[i];
            if (held)
                adse_consensus_step_held(&next[i], &FAST, r[i], nb, 2, DT, &sent[i]);
            else
                adse_consensus_step(&next[i], &FAST, r[i], nb, 2, DT);
        }
        for (i = 0; i < N; ++i) {
            c[i] = next[i];
            if ((k + i) % HOLD == 0) sent[i] = c[i]; /* i broadcasts */
        }
    }
    *avg_err = 0.0;
    for (i = 0; i < N; ++i) *avg_err = fmax(*avg_err, fabs((double)c[i].x - mean_of(r)));
    return sum_z(c);
}

static void test_held_states_keep_sum_z(void **state)
{
    double err_held, err_plain;
    const double z_held = held_run(1, &err_held), z_plain = held_run(0, &err_plain);
    adse_consensus_t a = {ADSE_R(3.0), ADSE_R(-1.5)}, b = a;
    const adse_consensus_t nb[2] = {{ADSE_R(2.0), ADSE_R(0.25)}, {ADSE_R(5.0), ADSE_R(-2.0)}};
    (void)state;
    print_message("held: sum z %.3g, max |x - avg r| %.3g; plain: sum z %.3g, %.3g\n", z_held, err_held, z_plain,
                  err_plain);
    /* sum z: rounding only (float: ~1e6 states at 7 digits) against a drift of the transient's size */
    assert_true(fabs(z_held) < ADSE_TEST_TOL(2.0, 1e-6));
    assert_true(fabs(z_plain) > 1e3);
    /* sent == current: the plain step, bit for bit */
    adse_consensus_step(&a, &PRM, ADSE_R(1.0), nb, 2, DT);
    adse_consensus_step_held(&b, &PRM, ADSE_R(1.0), nb, 2, DT, &(adse_consensus_t){ADSE_R(3.0), ADSE_R(-1.5)});
    assert_memory_equal(&a, &b, sizeof a);
}

/*
 * adse_consensus_hold_check says what the held step does. The ring of 6 is
 * 2-regular, so the check's mode model is exact on it (mu = 0, 1, 3, 4; the
 * alternating start is the mu = 4 mode, the first to go). Gains (20, 10, 10)
 * at 2 ms, every node broadcasting every `hold` ticks (in phase): the 2x2 map
 * per period has spectral radius 0.9764 at 18 ticks and 1.0079 at 19 (numpy,
 * and the full 24-state map of the ring agrees), so after 600 periods the
 * mode is ~5e-7 and ~1e2 of its start.
 */
static double held_alternating(const adse_consensus_params_t *prm, int hold, int periods)
{
    adse_consensus_t c[N], sent[N], nb[2];
    double e = 0.0;
    int i, k;
    for (i = 0; i < N; ++i) {
        c[i].x = (i % 2) ? ADSE_R(1.0) : ADSE_R(-1.0);
        c[i].z = ADSE_R(0.0);
    }
    for (k = 0; k < hold * periods; ++k) {
        if (k % hold == 0)
            for (i = 0; i < N; ++i) sent[i] = c[i];
        for (i = 0; i < N; ++i) {
            nb[0] = sent[(i + 1) % N];
            nb[1] = sent[(i + N - 1) % N];
            adse_consensus_step_held(&c[i], prm, ADSE_R(0.0), nb, 2, DT, &sent[i]);
        }
    }
    for (i = 0; i < N; ++i) e = fmax(e, fabs((double)c[i].x));
    return e;
}

static void test_hold_check_matches_stability(void **state)
{
    const adse_consensus_params_t g = {ADSE_R(20.0), ADSE_R(10.0), ADSE_R(10.0)};
    const adse_consensus_params_t pi = {ADSE_R(1.0), ADSE_R(0.5), ADSE_R(10.0)};
    double e_ok, e_bad;
    (void)state;
    assert_int_equal(adse_consensus_hold_check(&g, DT, 18, 2), ADSE_OK);
    assert_int_equal(adse_consensus_hold_check(&g, DT, 19, 2), ADSE_E_PARAM);
    e_ok = held_alternating(&g, 18, 600);
    e_bad = held_alternating(&g, 19, 600);
    print_message("alternating mode after 600 periods: %.3g at 18 ticks, %.3g at 19\n", e_ok, e_bad);
    ADSE_ASSERT_NEAR(e_ok, 0.0, 1e-3);
    assert_true(e_bad > 10.0);
    /* one tick: the Euler map, on both sides of the Euler check's boundary */
    assert_int_equal(adse_consensus_hold_check(&pi, ADSE_R(0.0016), 1, 2), ADSE_OK);
    assert_int_equal(adse_consensus_hold_check(&pi, ADSE_R(0.0022), 1, 2), ADSE_E_PARAM);
    /* a larger degree only adds modes: refused earlier */
    assert_int_equal(adse_consensus_hold_check(&g, DT, 18, 4), ADSE_E_PARAM);
    assert_int_equal(adse_consensus_hold_check(&g, DT, 0, 2), ADSE_E_PARAM);
    assert_int_equal(adse_consensus_hold_check(&g, DT, ADSE_CONSENSUS_HOLD_MAX + 1, 2), ADSE_E_PARAM);
    assert_int_equal(adse_consensus_hold_check(&g, (adse_real_t)NAN, 5, 2), ADSE_E_DT);
}

/*
 * Log channel (adse/consensus.h): the ring of 6 at paper-1's gains (100, 10,
 * 10) and 2 ms, every node on its neighbours' current states. Inputs as
 * lambda^p from a floor of 1e-4 (p = -5): 1e20 for the first 0.3 s (every
 * edge at the floor), then shares spread over six decades, one node with
 * none: avg r = 1.7668e3. log_run returns the largest relative error of the
 * nodes' estimates of avg r at t_end; lin_run the same for the linear step
 * on x = r (what the channel ran before).
 */
static const adse_consensus_params_t PAPER = {ADSE_R(100.0), ADSE_R(10.0), ADSE_R(10.0)};
static const double LOG_R[N] = {1e4, 400.0, 0.0, 3.0, 200.0, 7.9};

static double rel_err_of(const double *est)
{
    double avg = 0.0, e = 0.0;
    int i;
    for (i = 0; i < N; ++i) avg += LOG_R[i] / N;
    for (i = 0; i < N; ++i) e = fmax(e, fabs(est[i] / avg - 1.0));
    return e;
}

static double log_run(double t_end, int lin)
{
    adse_consensus_t c[N], old[N], nb[2];
    adse_real_t val[N];
    double est[N];
    const int steps = (int)(t_end / 0.002 + 0.5);
    int i, k;
    for (i = 0; i < N; ++i) {
        const adse_real_t r0 = (adse_real_t)(1e20 * pow(1e-3, i));
        if (lin)
            adse_consensus_init(&c[i], r0);
        else
            adse_consensus_init_log(&c[i], r0, &val[i]);
    }
    for (k = 0; k < steps; ++k) {
        for (i = 0; i < N; ++i) old[i] = c[i];
        for (i = 0; i < N; ++i) {
            const adse_real_t r = k < 150 ? (adse_real_t)(1e20 * pow(1e-3, i)) : (adse_real_t)LOG_R[i];
            nb[0] = old[(i + 1) % N];
            nb[1] = old[(i + N - 1) % N];
            c[i] = old[i];
            if (lin)
                adse_consensus_step(&c[i], &PAPER, r, nb, 2, DT);
            else
                adse_consensus_step_log_held(&c[i], &PAPER, r, nb, 2, DT, &old[i], (adse_real_t)(2 * N), &val[i]);
        }
    }
    for (i = 0; i < N; ++i) {
        est[i] = lin ? (double)c[i].x : (double)adse_consensus_log_value(&c[i]);
        if (!lin) ADSE_ASSERT_NEAR(val[i], est[i], 0.0); /* the caller's copy is the value */
    }
    return rel_err_of(est);
}

static void test_log_channel_wide_range(void **state)
{
    const double e2 = log_run(2.3, 0), e3 = log_run(3.3, 0), l3 = log_run(3.3, 1), l20 = log_run(20.3, 1);
    (void)state;
    print_message("log: %.3g at 2 s, %.3g at 3 s after the step; linear: %.3g at 3 s, %.3g at 20 s\n", e2, e3, l3, l20);
    /* Measured (float and double alike): 0.91 at 1 s, 0.23 at 2 s, 4.5e-4 at
     * 3 s after the step; bounds at about twice those. */
    assert_true(e2 < 0.5);
    assert_true(e3 < 1e-3);
    /* the linear step keeps the start-up disagreement (1e20 against 1e5) in
     * z: 2.8e14 times the average at 3 s, 4.6e7 at 20 s */
    assert_true(l3 > 1e6);
    assert_true(l20 > 1e3);
}

/* The equilibrium is the arithmetic mean, also when one node holds the whole
 * sum (ratio = N: the clip's bound, reached, never crossed). */
static void test_log_channel_one_holder(void **state)
{
    adse_consensus_t c[N], old[N], nb[2];
    adse_real_t val[N];
    int i, k;
    (void)state;
    for (i = 0; i < N; ++i) adse_consensus_init_log(&c[i], i == 0 ? ADSE_R(6e3) : ADSE_R(0.0), &val[i]);
    for (k = 0; k < 15000; ++k) {
        for (i = 0; i < N; ++i) old[i] = c[i];
        for (i = 0; i < N; ++i) {
            nb[0] = old[(i + 1) % N];
            nb[1] = old[(i + N - 1) % N];
            c[i] = old[i];
            adse_consensus_step_log_held(&c[i], &PAPER, i == 0 ? ADSE_R(6e3) : ADSE_R(0.0), nb, 2, DT, &old[i],
                                         (adse_real_t)(2 * N), &val[i]);
        }
    }
    /* 30 s. Measured: 1000 to 9 digits (double); float 0.043 above (y within
     * ~90 ulp of ln 1e3: the rounding of 15000 steps, the holder's in 2
     * sub-steps each, adse/consensus.h 'Team size'; 0.0139 in one step);
     * bounds at twice the float figure, and 1e-6 for double. */
    for (i = 0; i < N; ++i) ADSE_ASSERT_NEAR(adse_consensus_log_value(&c[i]), 1e3, ADSE_TEST_TOL(9e-2, 1e-6));
    /* the value is clamped to e^+-80 whatever the state, and init of a non-positive input is ln 1 */
    c[0].x = ADSE_R(1e3);
    ADSE_ASSERT_NEAR(adse_consensus_log_value(&c[0]), exp(80.0), exp(80.0) * ADSE_TEST_TOL(1e-6, 1e-12));
    adse_consensus_init_log(&c[1], ADSE_R(-1.0), &val[1]);
    ADSE_ASSERT_NEAR(c[1].x, 0.0, 0.0);
}

/* A team of 50 (degree 6: i +- 1, 2, 3 on a ring), one agent holding the whole
 * sum: its ratio reaches 50 and gamma dt q = 10, where one Euler step per tick
 * diverged (the reason teams stopped at 8); in 11 sub-steps it converges to
 * the arithmetic mean (adse/consensus.h, 'Team size'). */
#define NB 50
static void test_log_channel_team_of_50(void **state)
{
    static adse_consensus_t c[NB], old[NB];
    adse_consensus_t nb[6];
    adse_real_t val[NB];
    double worst = 0.0;
    int i, j, k;
    (void)state;
    /* the sub-step count is the least n with slope / n <= 1, over the range of ratios a team of 50 reaches */
    for (k = 0; k <= 1000; ++k) {
        const adse_real_t q = (adse_real_t)k * ADSE_R(0.1), x = PAPER.gamma * DT * q;
        const int m = adse_consensus_log_substeps(PAPER.gamma * DT, q);
        assert_true(m >= 1 && x / (adse_real_t)m <= ADSE_R(1.0));
        if (m > 1) assert_true(x / (adse_real_t)(m - 1) > ADSE_R(1.0));
    }
    for (i = 0; i < NB; ++i) adse_consensus_init_log(&c[i], i == 0 ? ADSE_R(5e4) : ADSE_R(0.0), &val[i]);
    for (k = 0; k < 40000; ++k) {
        for (i = 0; i < NB; ++i) old[i] = c[i];
        for (i = 0; i < NB; ++i) {
            for (j = 0; j < 3; ++j) {
                nb[2 * j] = old[(i + j + 1) % NB];
                nb[2 * j + 1] = old[(i + NB - j - 1) % NB];
            }
            c[i] = old[i];
            adse_consensus_step_log_held(&c[i], &PAPER, i == 0 ? ADSE_R(5e4) : ADSE_R(0.0), nb, 6, DT, &old[i],
                                         (adse_real_t)(2 * NB), &val[i]);
        }
    }
    for (i = 0; i < NB; ++i) {
        const double e = fabs((double)adse_consensus_log_value(&c[i]) / 1e3 - 1.0);
        if (e > worst) worst = e;
    }
    /* 80 s (the ring's slow integral mode, k_i^2 mu^2 / (gamma + k_p mu) at mu = 0.2: 0.12 at 20 s).
     * Measured: 1.6e-10 (double); bound 1%: the arithmetic mean, not another fixed point */
    print_message("team of 50, one holder: largest relative error %.3g after 80 s\n", worst);
    assert_true(worst < 1e-2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_inputs_converge_to_average),
        cmocka_unit_test(test_arbitrary_initial_state_converges),
        cmocka_unit_test(test_tracks_time_varying_average),
        cmocka_unit_test(test_params_check_matches_stability),
        cmocka_unit_test(test_init_and_isolated_node),
        cmocka_unit_test(test_held_states_keep_sum_z),
        cmocka_unit_test(test_hold_check_matches_stability),
        cmocka_unit_test(test_log_channel_wide_range),
        cmocka_unit_test(test_log_channel_one_holder),
        cmocka_unit_test(test_log_channel_team_of_50),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
