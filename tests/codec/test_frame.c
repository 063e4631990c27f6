/*
 * test_frame.c - the radio-frame codec (codec/frame/adse_frame.h): binary16
 * (every finite half, ties to even, subnormals, the largest value, refusals),
 * psi, the octahedral bearing and its rate against the header's bounds, the
 * whole message at 255 B, the scheduler at 64 B (paper-1, paper-4), 32 B and
 * below, decode refusals (each leaves *m untouched), the time unwrap, encode
 * refusals (each leaves the scheduler untouched), determinism.
 *
 * Tolerances are the header's analysis: f16 2^-11 relative (2^-25 absolute
 * below 2^-14), psi 4.85e-5 rad, the bearing 4.35e-5 rad (4.30e-5 measured
 * over 1e7 directions, the header), the rate 2^-11 |rate| plus
 * |rate| times the bearing's angle error (its part along the decoded bearing
 * is dropped), plus a few float ulp (1e-6 relative) for the arithmetic.
 */
#include "adse_test.h"

#include <string.h>

#include "adse_frame.h"

#define F16_REL (1.0 / 2048.0)       /* 2^-11 */
#define F16_ABS (1.0 / 33554432.0)   /* 2^-25 */
#define F16_MIN_NORMAL (1.0 / 16384) /* 2^-14 */
/* rad: half a step of pi / 32768 (4.794e-5), plus the encoder's float product psi * 32768 / pi
 * (half an ulp of 2^15 and the constant's rounding: 2.5e-3 steps, 2.4e-7 rad) and the decoder's
 * q * (pi / 32768) (the constant's rounding and half an ulp of pi: 3.1e-7 rad) */
#define PSI_BOUND 4.85e-5
#define OCT_BOUND 4.35e-5 /* rad: the header's worst case, 4.30e-5 measured over 1e7 directions, rounded up */
#define FLT_SLACK 1e-6    /* relative: float arithmetic of the codec */
#define UNIT_TOL 1e-6
#define N_FIB 100000
#define N_RATE 20000
#define BEST_STRIDE 20 /* every 20th sphere point: its 4 grid candidates decoded one by one */

static const double PI_D = 3.14159265358979323846;

/* ---------------------------------------------------------------- helpers */
static adse_vec3_t unit3(double x, double y, double z)
{
    const double n = sqrt(x * x + y * y + z * z);
    return adse_v3((adse_real_t)(x / n), (adse_real_t)(y / n), (adse_real_t)(z / n));
}

/* sender 0, bearings to 1..n_b, 6 consensus channels: every field set, all within range. */
static adse_msg_t fixture(int n_b)
{
    adse_msg_t m;
    int k, c;
    memset(&m, 0, sizeof m);
    m.sender = 0u;
    m.seq = 0x12345u;
    m.t_us = 1000000;
    m.pose.p = adse_v3(ADSE_R(1.5), ADSE_R(-2.25), ADSE_R(0.7));
    m.pose.psi = ADSE_R(0.3);
    m.u_b = adse_v3(ADSE_R(0.5), ADSE_R(-0.25), ADSE_R(0.1));
    m.w = ADSE_R(0.2);
    m.p_dot = adse_v3_rotz(m.pose.psi, m.u_b);
    m.psi_dot = m.w;
    m.n_bearings = (uint8_t)n_b;
    for (k = 0; k < n_b; ++k) {
        const adse_vec3_t b = unit3(1.0 + k, 0.5 - k, k % 2 ? -0.3 : 0.4);
        m.bearing_id[k] = (adse_id_t)(k + 1);
        m.bearing[k] = b;
        m.bearing_rate[k] = adse_v3_project(b, adse_v3(ADSE_R(0.3), ADSE_R(-0.1) * (adse_real_t)k, ADSE_R(0.05)));
        m.chi_hat[k] = (adse_real_t)(0.1 + 0.05 * k);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) {
        m.cons[c].x = (adse_real_t)(1.0 / (c + 3));
        m.cons[c].z = (adse_real_t)(-0.7 * c);
    }
    return m;
}

/* Encode at mtu with a fresh scheduler of chan_mask; the length (or status). */
static int encode_fresh(uint8_t *buf, size_t mtu, const adse_msg_t *m, uint8_t chan_mask)
{
    adse_frame_tx_t tx;
    adse_frame_tx_init(&tx, chan_mask);
    return adse_frame_encode(&tx, buf, mtu, m);
}

/* The whole message at 255 B, decoded (t_us held: the sender's own). */
static adse_msg_t round_trip(const adse_msg_t *m, uint8_t *buf, int *len)
{
    adse_msg_t d;
    *len = encode_fresh(buf, 255u, m, ADSE_FRAME_ALL_CHANNELS);
    assert_true(*len >= ADSE_FRAME_HEADER);
    assert_int_equal(adse_frame_decode(&d, buf, (size_t)*len, m->t_us), ADSE_FRAME_OK);
    return d;
}

static double angle_between(adse_vec3_t a, adse_vec3_t b)
{
    const double ax = (double)a.x, ay = (double)a.y, az = (double)a.z;
    const double bx = (double)b.x, by = (double)b.y, bz = (double)b.z;
    const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
    return atan2(sqrt(cx * cx + cy * cy + cz * cz), ax * bx + ay * by + az * bz);
}
static double norm_d(adse_vec3_t a)
{
    const double x = (double)a.x, y = (double)a.y, z = (double)a.z;
    return sqrt(x * x + y * y + z * z);
}
static double dist_d(adse_vec3_t a, adse_vec3_t b)
{
    const double dx = (double)a.x - (double)b.x, dy = (double)a.y - (double)b.y, dz = (double)a.z - (double)b.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* The value of a binary16 bit pattern, computed independently of the codec (double). */
static double half_value(uint32_t h)
{
    const int e = (int)((h >> 10) & 0x1Fu);
    const double mag = e == 0 ? ldexp((double)(h & 0x3FFu), -24) : ldexp(1.0 + (double)(h & 0x3FFu) / 1024.0, e - 15);
    return (h & 0x8000u) ? -mag : mag;
}

/* u_b.x = v through a header-only frame: its f16 bits (offset 24) and the decoded value; the status. */
static int f16_through(float v, uint32_t *bits, float *back)
{
    adse_msg_t m = fixture(0), d;
    uint8_t buf[ADSE_FRAME_MAX];
    int n;
    m.u_b.x = (adse_real_t)v;
    n = encode_fresh(buf, 32u, &m, 0u);
    if (n < 0) return n;
    assert_int_equal(n, ADSE_FRAME_HEADER);
    *bits = (uint32_t)buf[24] | ((uint32_t)buf[25] << 8);
    assert_int_equal(adse_frame_decode(&d, buf, (size_t)n, 0), ADSE_FRAME_OK);
    *back = (float)d.u_b.x;
    return n;
}

/* ---------------------------------------------------------------- binary16 */
static void test_f16_every_finite_half_is_exact(void **state)
{
    uint32_t h, bits;
    float back;
    (void)state;
    for (h = 0; h < 0x10000u; ++h) {
        const float v = (float)half_value(h);
        if (((h >> 10) & 0x1Fu) == 0x1Fu) continue; /* inf / NaN */
        assert_int_equal(f16_through(v, &bits, &back), ADSE_FRAME_HEADER);
        assert_int_equal(bits, h);
        assert_true(back == v && signbit(back) == signbit(v));
    }
}

static void test_f16_ties_to_even_subnormals_and_limits(void **state)
{
    static const struct {
        double v;
        int32_t bits; /* -1: refused */
    } cases[] = {
        {1.0 + 1.0 / 2048, 0x3C00},        /* tie: down to the even 1 */
        {1.0 + 3.0 / 2048, 0x3C02},        /* tie: up to the even mantissa 2 */
        {1.0 + 1.0 / 2048 + 1e-6, 0x3C01}, /* just above the tie */
        {2049.0, 0x6800},                  /* tie between 2048 and 2050 */
        {2051.0, 0x6802},
        {-1.5, 0xBE00},
        {1.0 / 16777216, 0x0001},               /* 2^-24: the smallest subnormal */
        {1.0 / 33554432, 0x0000},               /* 2^-25: tie, to 0 */
        {1.0 / 33554432 * 1.0001, 0x0001},      /* above it */
        {3.0 / 33554432, 0x0002},               /* 1.5 * 2^-24: tie, to 2 */
        {5.0 / 33554432, 0x0002},               /* 2.5 * 2^-24: tie, to 2 */
        {1023.0 / 16777216, 0x03FF},            /* the largest subnormal */
        {1.0 / 16384 - 1.0 / 33554432, 0x0400}, /* tie 0x3FF / 0x400: the even smallest normal */
        {-1.0 / 16777216, 0x8001},
        {1e-10, 0x0000},
        {-0.0, 0x8000},
        {65504.0, 0x7BFF},  /* the largest half */
        {65519.99, 0x7BFF}, /* still rounds to it */
        {65520.0, -1},      /* tie: to even is 2^16, beyond */
        {-65520.0, -1},
        {1e6, -1},
        {1e30, -1},
    };
    uint32_t bits;
    float back;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const int st = f16_through((float)cases[i].v, &bits, &back);
        if (cases[i].bits < 0) {
            assert_int_equal(st, ADSE_FRAME_E_FIELD);
            continue;
        }
        assert_int_equal(st, ADSE_FRAME_HEADER);
        if (bits != (uint32_t)cases[i].bits)
            fail_msg("case %zu: %.9g -> 0x%04x, want 0x%04x", i, cases[i].v, bits, (unsigned)cases[i].bits);
        assert_true((double)back == half_value(bits));
    }
    assert_int_equal(f16_through(INFINITY, &bits, &back), ADSE_FRAME_E_FIELD);
    assert_int_equal(f16_through(-INFINITY, &bits, &back), ADSE_FRAME_E_FIELD);
    assert_int_equal(f16_through(NAN, &bits, &back), ADSE_FRAME_E_FIELD);
}

/* Random floats: the encoded half is the nearest (ties even) and within the header's bound. */
static void test_f16_random_values_round_to_nearest(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_f16_random", 1612u);
    int i;
    (void)state;
    for (i = 0; i < 50000; ++i) {
        const double mag = ldexp(1.0, (int)adse_test_rng_range(&rng, -30.0, 16.0)) *
                           adse_test_rng_range(&rng, 1.0, 2.0);
        const float v = (float)(adse_test_rng_uniform(&rng) < 0.5 ? -mag : mag);
        uint32_t bits;
        float back;
        double err, lo, hi;
        if (fabs((double)v) > 65504.0) continue;
        assert_int_equal(f16_through(v, &bits, &back), ADSE_FRAME_HEADER);
        err = fabs((double)back - (double)v);
        lo = (bits & 0x7FFFu) > 0u ? fabs(half_value(bits - 1u) - (double)v) : (double)INFINITY;
        hi = (bits & 0x7FFFu) < 0x7BFFu ? fabs(half_value(bits + 1u) - (double)v) : (double)INFINITY;
        assert_true(err <= lo && err <= hi);
        if ((err == lo || err == hi) && err > 0.0) assert_true((bits & 1u) == 0u);
        if (fabs((double)v) >= F16_MIN_NORMAL)
            assert_true(err <= F16_REL * fabs((double)v));
        else
            assert_true(err <= F16_ABS);
    }
}

/* ---------------------------------------------------------------- psi */
static double psi_through(double psi, uint8_t raw[2])
{
    adse_msg_t m = fixture(0), d;
    uint8_t buf[ADSE_FRAME_MAX];
    m.pose.psi = (adse_real_t)psi;
    assert_int_equal(encode_fresh(buf, 32u, &m, 0u), ADSE_FRAME_HEADER);
    assert_int_equal(adse_frame_decode(&d, buf, 32u, 0), ADSE_FRAME_OK);
    raw[0] = buf[22];
    raw[1] = buf[23];
    return (double)d.pose.psi;
}

static void test_psi_bound_over_a_sweep(void **state)
{
    const int n = 200000;
    uint8_t raw[2];
    double worst = 0.0, err;
    int i;
    (void)state;
    for (i = 0; i <= n + 3; ++i) {
        /* the sweep, then +-pi in float (beyond pi by 8.7e-8) and +-the float below pi */
        const float psi = i <= n       ? (float)(-PI_D + 2.0 * PI_D * i / n)
                          : i == n + 1 ? (float)PI_D
                          : i == n + 2 ? -(float)PI_D
                                       : nextafterf((float)PI_D, 0.0f);
        const double dec = psi_through((double)psi, raw);
        err = fabs(remainder(dec - (double)psi, 2.0 * PI_D));
        if (err > worst) worst = err;
        assert_true(dec >= -PI_D - 1e-6 && dec < PI_D);
    }
    printf("[ psi      ] worst %.4g rad over %d angles (bound %.3g)\n", worst, n + 4, PSI_BOUND);
    assert_true(worst <= PSI_BOUND);
    /* pi (rounding to 32768) wraps to -32768 */
    assert_true(psi_through((double)(float)PI_D, raw) == (double)-(float)PI_D);
    assert_true(raw[0] == 0x00u && raw[1] == 0x80u);
    assert_true(psi_through(0.0, raw) == 0.0);
    /* beyond +-pi: wrapped */
    err = fabs(remainder(psi_through(2.0 * PI_D + 0.1, raw) - 0.1, 2.0 * PI_D));
    assert_true(err <= PSI_BOUND + 1e-6);
}

/* ---------------------------------------------------------------- the bearing */
/* Point i of the sample: a Fibonacci sphere of N_FIB points, the 6 axes, the three great
 * circles through the axes (the octant boundaries), points just off the equator. */
#define N_EXTRA (6 + 3 * 720 + 8 * 90)
static adse_vec3_t sphere_point(int i)
{
    static const double ga = 2.39996322972865332; /* golden angle */
    if (i < N_FIB) {
        const double z = 1.0 - (2.0 * i + 1.0) / N_FIB, r = sqrt(1.0 - z * z);
        return unit3(r * cos(ga * i), r * sin(ga * i), z);
    }
    i -= N_FIB;
    if (i < 6) return unit3(i == 0 ? 1 : i == 1 ? -1 : 0, i == 2 ? 1 : i == 3 ? -1 : 0, i == 4 ? 1 : i == 5 ? -1 : 0);
    i -= 6;
    if (i < 3 * 720) {
        const double t = 2.0 * PI_D * (i % 720) / 720.0, c = cos(t), s = sin(t);
        return i < 720 ? unit3(c, s, 0.0) : i < 1440 ? unit3(c, 0.0, s) : unit3(0.0, c, s);
    }
    i -= 3 * 720;
    {
        static const double zs[8] = {1e-7, -1e-7, 1e-5, -1e-5, 3e-4, -3e-4, 1e-3, -1e-3};
        const double t = 2.0 * PI_D * (i % 90) / 90.0 + 0.01;
        return unit3(cos(t), sin(t), zs[i / 90]);
    }
}

static adse_vec3_t bearing_through(adse_vec3_t b, uint8_t *buf)
{
    adse_msg_t m = fixture(1), d;
    m.bearing[0] = b;
    m.bearing_rate[0] = adse_v3_zero();
    assert_int_equal(encode_fresh(buf, 255u, &m, 0u), ADSE_FRAME_HEADER + ADSE_FRAME_BEARING);
    assert_int_equal(adse_frame_decode(&d, buf, ADSE_FRAME_HEADER + ADSE_FRAME_BEARING, 0), ADSE_FRAME_OK);
    return d.bearing[0];
}

/* The decoded bearing of grid point (qx, qy): the frame buf with its octahedral pair replaced. */
static adse_vec3_t grid_point(uint8_t *buf, int32_t qx, int32_t qy)
{
    adse_msg_t d;
    buf[34] = (uint8_t)((uint32_t)qx & 0xFFu);
    buf[35] = (uint8_t)(((uint32_t)qx >> 8) & 0xFFu);
    buf[36] = (uint8_t)((uint32_t)qy & 0xFFu);
    buf[37] = (uint8_t)(((uint32_t)qy >> 8) & 0xFFu);
    assert_int_equal(adse_frame_decode(&d, buf, ADSE_FRAME_HEADER + ADSE_FRAME_BEARING, 0), ADSE_FRAME_OK);
    return d.bearing[0];
}

/* The chosen grid point is the best of the 4 around b (computed here in double). */
static void check_best_of_four(adse_vec3_t b, uint8_t *buf, double chosen)
{
    const double bx = (double)b.x, by = (double)b.y, bz = (double)b.z;
    const double l1 = fabs(bx) + fabs(by) + fabs(bz);
    double x = bx / l1, y = by / l1, best = INFINITY;
    int i, j;
    if (bz < 0.0) {
        const double fx = (1.0 - fabs(y)) * (x < 0.0 ? -1.0 : 1.0);
        y = (1.0 - fabs(x)) * (y < 0.0 ? -1.0 : 1.0);
        x = fx;
    }
    for (i = 0; i < 2; ++i)
        for (j = 0; j < 2; ++j) {
            const int32_t qx = (int32_t)(i ? ceil(x * 32767.0) : floor(x * 32767.0));
            const int32_t qy = (int32_t)(j ? ceil(y * 32767.0) : floor(y * 32767.0));
            const double a = angle_between(grid_point(buf, qx, qy), b);
            if (a < best) best = a;
        }
    /* 2e-7 rad: the encoder compares in float against b normalised in float */
    if (!(chosen <= best + 2e-7)) fail_msg("chosen %.6g rad, best of 4 %.6g rad", chosen, best);
}

static void test_oct_bound_over_the_sphere(void **state)
{
    uint8_t buf[ADSE_FRAME_MAX];
    double worst = 0.0, worst_unit = 0.0;
    int i, i_worst = 0;
    (void)state;
    for (i = 0; i < N_FIB + N_EXTRA; ++i) {
        const adse_vec3_t b = sphere_point(i), d = bearing_through(b, buf);
        const double a = angle_between(d, b), u = fabs(norm_d(d) - 1.0);
        if (a > worst) {
            worst = a;
            i_worst = i;
        }
        if (u > worst_unit) worst_unit = u;
        if (i % BEST_STRIDE == 0 || i >= N_FIB) check_best_of_four(b, buf, a);
    }
    printf("[ bearing  ] worst %.4g rad (point %d), | |b| - 1 | <= %.3g over %d directions (bound %.3g)\n", worst,
           i_worst, worst_unit, N_FIB + N_EXTRA, OCT_BOUND);
    assert_true(worst <= OCT_BOUND);
    assert_true(worst_unit <= UNIT_TOL);
}

static void test_rate_round_trip_and_radial_part(void **state)
{
    adse_test_rng_t rng = adse_test_rng_seeded("test_rate", 1207u);
    adse_msg_t m = fixture(1), d;
    uint8_t buf[ADSE_FRAME_MAX];
    int i, n;
    (void)state;
    for (i = 0; i < N_RATE; ++i) {
        const adse_vec3_t b = adse_test_rng_unit(&rng), g = adse_test_rng_unit(&rng);
        const double mag = exp(adse_test_rng_range(&rng, log(1e-3), log(50.0)));
        const adse_vec3_t t = adse_v3_scale(adse_v3_project(b, g), (adse_real_t)mag);
        const double radial = (i % 2) ? 3.0 : 0.0, tn = norm_d(t), rn = sqrt(tn * tn + radial * radial);
        double tol;
        m.bearing[0] = b;
        m.bearing_rate[0] = adse_v3_axpy(t, (adse_real_t)radial, b);
        n = encode_fresh(buf, 255u, &m, 0u);
        assert_int_equal(adse_frame_decode(&d, buf, (size_t)n, 0), ADSE_FRAME_OK);
        /* 2^-11 of the tangent part, its angle error times the whole rate, float arithmetic */
        tol = F16_REL * tn + angle_between(d.bearing[0], b) * rn + FLT_SLACK * rn + 2.0 * F16_ABS;
        if (!(dist_d(d.bearing_rate[0], t) <= tol))
            fail_msg("rate %d: error %.3g > %.3g (|t| %.3g, radial %.1f)", i, dist_d(d.bearing_rate[0], t), tol, tn,
                     radial);
        /* nothing along the decoded bearing */
        ADSE_ASSERT_NEAR(adse_v3_dot(d.bearing_rate[0], d.bearing[0]), 0.0, FLT_SLACK * rn);
    }
}

/* ---------------------------------------------------------------- the whole message */
static void assert_f16_near(adse_real_t got, adse_real_t want)
{
    const double w = (double)want, tol = fabs(w) >= F16_MIN_NORMAL ? F16_REL * fabs(w) : F16_ABS;
    ADSE_ASSERT_NEAR(got, w, tol);
}

static void test_whole_message_at_255(void **state)
{
/* every bearing slot, up to the 14 that 255 B hold (32 + 48 + 14 x 12) */
#define WHOLE_N (ADSE_FRAME_BEAR_MAX < 14 ? ADSE_FRAME_BEAR_MAX : 14)
    const adse_msg_t m = fixture(WHOLE_N);
    uint8_t buf[ADSE_FRAME_MAX];
    adse_msg_t d;
    int len, k, c;
    (void)state;
    d = round_trip(&m, buf, &len);
    assert_int_equal(len, ADSE_FRAME_HEADER + ADSE_FRAME_CHAN * ADSE_CONS_CHANNELS + ADSE_FRAME_BEARING * WHOLE_N);
#if ADSE_MAX_NEIGHBORS == 6
    assert_int_equal(len, ADSE_FRAME_MAX);
    assert_int_equal(len, 152);
#endif
    assert_int_equal(buf[0], (ADSE_FRAME_VERSION << 4) | WHOLE_N);
    assert_int_equal(buf[1], 0x40u | ADSE_FRAME_ALL_CHANNELS);
    assert_int_equal(adse_frame_sender(buf, (size_t)len), 0);
    assert_int_equal(d.flags, 0u);
    assert_int_equal(d.cons_absent, 0u);
    assert_int_equal(d.sender, m.sender);
    assert_int_equal(d.seq, m.seq & 0xFFFFu);
    assert_true(d.t_us == m.t_us);
    assert_memory_equal(&d.pose.p, &m.pose.p, sizeof d.pose.p); /* float: bit-exact */
    ADSE_ASSERT_NEAR(d.pose.psi, m.pose.psi, PSI_BOUND);
    assert_f16_near(d.u_b.x, m.u_b.x);
    assert_f16_near(d.u_b.y, m.u_b.y);
    assert_f16_near(d.u_b.z, m.u_b.z);
    assert_f16_near(d.w, m.w);
    {
        const adse_vec3_t pd = adse_v3_rotz(d.pose.psi, d.u_b);
        assert_memory_equal(&d.p_dot, &pd, sizeof pd);
        assert_true(d.psi_dot == d.w);
    }
    for (c = 0; c < ADSE_CONS_CHANNELS; ++c) assert_memory_equal(&d.cons[c], &m.cons[c], sizeof d.cons[c]);
    assert_int_equal(d.n_bearings, m.n_bearings);
    for (k = 0; k < (int)m.n_bearings; ++k) {
        const double rn = norm_d(m.bearing_rate[k]), th = angle_between(d.bearing[k], m.bearing[k]);
        assert_int_equal(d.bearing_id[k], m.bearing_id[k]);
        assert_true(th <= OCT_BOUND);
        assert_true(dist_d(d.bearing_rate[k], m.bearing_rate[k]) <= rn * (F16_REL + th + FLT_SLACK) + 2.0 * F16_ABS);
        assert_f16_near(d.chi_hat[k], m.chi_hat[k]);
    }
    assert_int_equal(adse_msg_validate(&d, WHOLE_N + 1, ADSE_R(1e-3)), ADSE_OK);
}

/* Ids are 16 bits on the frame and in adse_msg_t: a team past 255 agents. */
static void test_16_bit_ids_round_trip(void **state)
{
    adse_msg_t m = fixture(3), d;
    uint8_t buf[ADSE_FRAME_MAX];
    int len;
    (void)state;
    m.sender = 40000u;
    m.bearing_id[0] = (adse_id_t)ADSE_ID_MAX;
    m.bearing_id[1] = 256u;
    m.bearing_id[2] = 3u;
    d = round_trip(&m, buf, &len);
    assert_int_equal(adse_frame_sender(buf, (size_t)len), 40000);
    assert_int_equal(d.sender, 40000);
    assert_int_equal(d.bearing_id[0], ADSE_ID_MAX);
    assert_int_equal(d.bearing_id[1], 256);
    assert_int_equal(d.bearing_id[2], 3);
    assert_int_equal(adse_msg_validate(&d, 65535, ADSE_R(1e-3)), ADSE_OK);
}

/* A frame computed by hand from the layout: every field's offset, byte order and encoding. */
static void test_golden_frame(void **state)
{
    static const uint8_t want[52] = {
        0x11, 0x44, 0x03, 0x00, 0x02, 0x00, 0x89, 0x67, 0x45, 0x23, /* version|n_b, all|ch2, sender, seq, t32 */
        0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0, 0x00, 0x00, 0x00, 0x3F, /* p = (1, -2, 0.5) */
        0x00, 0x40,                                                             /* psi = pi/2: 16384 */
        0x00, 0x3C, 0x00, 0x38, 0x00, 0xC0, 0x00, 0x00,                         /* u_b = (1, 0.5, -2), w = 0 */
        0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x80, 0xBF,                         /* channel 2: x = 1, z = -1 */
        0x05, 0x00, 0x00, 0x00, 0x00, 0x00, /* bearing to 5: +z is the octahedron's (0, 0) */
        0x00, 0x00, 0x00, 0xBC, 0x00, 0x34, /* rate +x: e1 = z x x = +y, e2 = -x; chi 0.25 */
    };
    adse_msg_t m = fixture(1);
    uint8_t buf[ADSE_FRAME_MAX];
    (void)state;
    m.sender = 3u;
    m.seq = 0x10002u;
    m.t_us = 0x123456789LL;
    m.pose.p = adse_v3(ADSE_R(1.0), ADSE_R(-2.0), ADSE_R(0.5));
    m.pose.psi = (adse_real_t)(PI_D / 2.0);
    m.u_b = adse_v3(ADSE_R(1.0), ADSE_R(0.5), ADSE_R(-2.0));
    m.w = ADSE_R(0.0);
    m.cons[2].x = ADSE_R(1.0);
    m.cons[2].z = ADSE_R(-1.0);
    m.bearing_id[0] = 5u;
    m.bearing[0] = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(1.0));
    m.bearing_rate[0] = adse_v3(ADSE_R(1.0), ADSE_R(0.0), ADSE_R(0.0));
    m.chi_hat[0] = ADSE_R(0.25);
    assert_int_equal(encode_fresh(buf, 64u, &m, 0x04u), 52);
    assert_memory_equal(buf, want, sizeof want);
    /* -z: folded with sign(0) = +1 to the corner (32767, 32767) */
    m.bearing[0] = adse_v3(ADSE_R(0.0), ADSE_R(0.0), ADSE_R(-1.0));
    assert_int_equal(encode_fresh(buf, 64u, &m, 0x04u), 52);
    assert_true(buf[42] == 0xFFu && buf[43] == 0x7Fu && buf[44] == 0xFFu && buf[45] == 0x7Fu);
}

/* ---------------------------------------------------------------- the scheduler */
typedef struct {
    int len;
    uint8_t chans;   /* channels carried */
    uint32_t ids;    /* bearing ids carried, a bit each */
    uint8_t partial; /* ADSE_MSG_PARTIAL */
} sent_t;

/* One frame of *m at mtu: checked for size, layout order and validity; then the next tick. */
static sent_t send_frame(adse_frame_tx_t *tx, adse_msg_t *m, size_t mtu)
{
    uint8_t buf[ADSE_FRAME_MAX];
    adse_msg_t d;
    sent_t s;
    int k;
    s.len = adse_frame_encode(tx, buf, mtu, m);
    assert_true(s.len >= ADSE_FRAME_HEADER && s.len <= (int)mtu);
    assert_int_equal(adse_frame_decode(&d, buf, (size_t)s.len, m->t_us), ADSE_FRAME_OK);
    assert_int_equal(adse_msg_validate(&d, 8, ADSE_R(1e-3)), ADSE_OK);
    s.chans = (uint8_t)(~d.cons_absent & ADSE_FRAME_ALL_CHANNELS);
    s.ids = 0u;
    s.partial = d.flags;
    for (k = 0; k < d.n_bearings; ++k) {
        s.ids |= 1u << d.bearing_id[k];
        if (k > 0) assert_true(d.bearing_id[k] > d.bearing_id[k - 1]); /* message order (ids ascending here) */
    }
    assert_int_equal(s.len, ADSE_FRAME_HEADER + 8 * __builtin_popcount(s.chans) + 12 * d.n_bearings);
    m->t_us += 2000;
    m->seq++;
    return s;
}
#define IDS(a, b) ((1u << (a)) | (1u << (b)))

/* paper-1: the lambda^p channel and 4 bearings (56 B of items) at 64 B: two frames, alternating. */
static void test_scheduler_paper1_at_64(void **state)
{
    adse_msg_t m = fixture(4);
    adse_frame_tx_t tx;
    int f;
    (void)state;
    adse_frame_tx_init(&tx, 0x01u);
    for (f = 0; f < 10; ++f) {
        const sent_t s = send_frame(&tx, &m, 64u);
        assert_int_equal(s.len, 64);
        assert_int_equal(s.chans, 0x01u);
        assert_int_equal(s.ids, f % 2 == 0 ? IDS(1, 2) : IDS(3, 4));
        assert_int_equal(s.partial, ADSE_MSG_PARTIAL);
    }
}

/* Ties: never-sent first, channels before bearings, bearings in message order. 52 B: 20 B of room. */
static void test_scheduler_ties(void **state)
{
    adse_msg_t m = fixture(2);
    adse_frame_tx_t tx;
    sent_t s;
    (void)state;
    adse_frame_tx_init(&tx, 0x01u);
    s = send_frame(&tx, &m, 52u); /* all never: ch0, then bearing 1 (bearing 2 no longer fits) */
    assert_true(s.chans == 0x01u && s.ids == (1u << 1));
    s = send_frame(&tx, &m, 52u); /* bearing 2 (never), then ch0 (tied with bearing 1, before it) */
    assert_true(s.chans == 0x01u && s.ids == (1u << 2));
    s = send_frame(&tx, &m, 52u); /* bearing 1 (oldest), ch0 (tied with bearing 2) */
    assert_true(s.chans == 0x01u && s.ids == (1u << 1));
    /* a bearing older than the channel goes first: the channel then fits after it */
    tx.chan_sent_us[0] = m.t_us;
    s = send_frame(&tx, &m, 52u);
    assert_true(s.chans == 0x01u && s.ids == (1u << 2));
    s = send_frame(&tx, &m, 44u); /* 12 B: one bearing, or the channel: bearing 1 is oldest */
    assert_true(s.chans == 0u && s.ids == (1u << 1));
}

/* paper-4: 6 channels and 3 bearings (84 B of items) at 64 B: every item within 3 frames. */
static void test_scheduler_paper4_at_64(void **state)
{
    adse_msg_t m = fixture(3);
    adse_frame_tx_t tx;
    int last[ADSE_CONS_CHANNELS + 3], f, i, worst = 0;
    (void)state;
    adse_frame_tx_init(&tx, ADSE_FRAME_ALL_CHANNELS);
    for (i = 0; i < ADSE_CONS_CHANNELS + 3; ++i) last[i] = -1;
    for (f = 0; f < 60; ++f) {
        const sent_t s = send_frame(&tx, &m, 64u);
        /* the first three frames: ch0..3; ch4, ch5, b1; b2, b3 and then ch0 (laid out first) */
        if (f == 0) assert_true(s.chans == 0x0Fu && s.ids == 0u);
        if (f == 1) assert_true(s.chans == 0x30u && s.ids == (1u << 1));
        if (f == 2) assert_true(s.chans == 0x01u && s.ids == IDS(2, 3));
        for (i = 0; i < ADSE_CONS_CHANNELS + 3; ++i) {
            const int here = i < ADSE_CONS_CHANNELS ? (s.chans >> i) & 1 : (int)((s.ids >> (i - 5)) & 1u);
            if (!here) continue;
            if (f - last[i] > worst) worst = f - last[i];
            last[i] = f;
        }
    }
    for (i = 0; i < ADSE_CONS_CHANNELS + 3; ++i)
        if (59 - last[i] + 1 > worst) worst = 59 - last[i] + 1;
    printf("[ schedule ] paper-4 at 64 B: every item at least every %d frames\n", worst);
    assert_true(worst <= 3);
}

/* A bearing that leaves the message is forgotten: when it comes back it has never been sent. */
static void test_scheduler_forgets_a_bearing_that_leaves(void **state)
{
    adse_msg_t m = fixture(2), one = fixture(1), none = fixture(0);
    adse_frame_tx_t tx;
    int gone;
    (void)state;
    for (gone = 0; gone <= 1; ++gone) {
        adse_frame_tx_init(&tx, 0u);
        one.t_us = 1000;
        assert_int_equal(send_frame(&tx, &one, 44u).ids, 1u << 1); /* bearing 1 at t = 1000 */
        if (gone) {
            none.t_us = 3000;
            (void)send_frame(&tx, &none, 44u); /* bearing 1 leaves */
            assert_int_equal(tx.n_bear, 0);
        } else {
            one.t_us = 3000;
            assert_int_equal(send_frame(&tx, &one, 44u).ids, 1u << 1);
        }
        /* both back: forgotten, bearing 1 ties with the never-sent 2 and goes first; else 2 */
        m.t_us = 5000;
        assert_int_equal(send_frame(&tx, &m, 44u).ids, gone ? 1u << 1 : 1u << 2);
        assert_int_equal(tx.n_bear, 2);
    }
}

static void test_header_only_at_32_and_arguments(void **state)
{
    uint8_t buf[ADSE_FRAME_MAX];
    adse_msg_t m = fixture(3), d;
    adse_frame_tx_t tx, before;
    int n_b;
    (void)state;
    for (n_b = 0; n_b <= 3; n_b += 3) {
        m.n_bearings = (uint8_t)n_b;
        adse_frame_tx_init(&tx, ADSE_FRAME_ALL_CHANNELS);
        assert_int_equal(adse_frame_encode(&tx, buf, 32u, &m), ADSE_FRAME_HEADER);
        assert_int_equal(buf[0], ADSE_FRAME_VERSION << 4);
        assert_int_equal(buf[1], n_b > 0 ? 0u : 0x40u);
        assert_int_equal(adse_frame_decode(&d, buf, 32u, 0), ADSE_FRAME_OK);
        assert_int_equal(d.n_bearings, 0);
        assert_int_equal(d.cons_absent, ADSE_FRAME_ALL_CHANNELS);
        assert_int_equal(d.flags, n_b > 0 ? ADSE_MSG_PARTIAL : 0u);
        assert_true(tx.chan_sent_us[0] == INT64_MIN);
    }
    before = tx;
    assert_int_equal(adse_frame_encode(&tx, buf, 31u, &m), ADSE_FRAME_E_ARG);
    assert_int_equal(adse_frame_encode(&tx, buf, 0u, &m), ADSE_FRAME_E_ARG);
    assert_int_equal(adse_frame_encode(NULL, buf, 64u, &m), ADSE_FRAME_E_ARG);
    assert_int_equal(adse_frame_encode(&tx, NULL, 64u, &m), ADSE_FRAME_E_ARG);
    assert_int_equal(adse_frame_encode(&tx, buf, 64u, NULL), ADSE_FRAME_E_ARG);
    assert_memory_equal(&tx, &before, sizeof tx);
    assert_int_equal(adse_frame_decode(NULL, buf, 32u, 0), ADSE_FRAME_E_ARG);
    assert_int_equal(adse_frame_decode(&d, NULL, 32u, 0), ADSE_FRAME_E_ARG);
    assert_int_equal(adse_frame_sender(NULL, 32u), -1);
    assert_int_equal(adse_frame_sender(buf, 3u), -1);
    buf[2] = 0x2Cu;
    buf[3] = 0x01u;
    assert_int_equal(adse_frame_sender(buf, 4u), 300);
    adse_frame_tx_init(&tx, 0xFFu);
    assert_int_equal(tx.chan_mask, ADSE_FRAME_ALL_CHANNELS);
    assert_int_equal(tx.n_bear, 0);
}

/* ---------------------------------------------------------------- decode refusals */
static void expect_refused(const uint8_t *buf, size_t len, adse_frame_status_t want)
{
    adse_msg_t d, before;
    memset(&d, 0xA5, sizeof d);
    before = d;
    assert_int_equal(adse_frame_decode(&d, buf, len, 12345), want);
    assert_memory_equal(&d, &before, sizeof d);
}

static void test_decode_refusals_leave_m_untouched(void **state)
{
    const adse_msg_t m = fixture(4);
    uint8_t buf[ADSE_FRAME_MAX], bad[ADSE_FRAME_MAX];
    size_t len, i;
    (void)state;
    len = (size_t)encode_fresh(buf, 255u, &m, 0x05u);
    assert_int_equal(len, 32 + 16 + 48);
    for (i = 0; i < len; ++i) expect_refused(buf, i, ADSE_FRAME_E_SIZE); /* every truncation */
    memcpy(bad, buf, len);
    bad[len] = 0u;
    expect_refused(bad, len + 1u, ADSE_FRAME_E_SIZE); /* one byte too many */
    memcpy(bad, buf, len);
    bad[0] = (uint8_t)((2u << 4) | 4u);
    expect_refused(bad, len, ADSE_FRAME_E_VERSION);
    bad[0] = 4u; /* version 0 */
    expect_refused(bad, len, ADSE_FRAME_E_VERSION);
    memcpy(bad, buf, len);
    bad[1] |= 0x80u;
    expect_refused(bad, len, ADSE_FRAME_E_FIELD);
#if ADSE_FRAME_BEAR_MAX < 15 /* a nibble above the build's maximum exists */
    /* n_b one above the maximum: E_FIELD, before the length is compared (whatever len is, from 32 up) */
    memcpy(bad, buf, len);
    bad[0] = (uint8_t)((ADSE_FRAME_VERSION << 4) | (ADSE_FRAME_BEAR_MAX + 1u));
    expect_refused(bad, len, ADSE_FRAME_E_FIELD);
    expect_refused(bad, 32u + 16u + 12u * (ADSE_FRAME_BEAR_MAX + 1u), ADSE_FRAME_E_FIELD);
#endif
    memcpy(bad, buf, len);
    bad[2] = 0xFFu; /* sender 0xFFFF: above ADSE_ID_MAX */
    bad[3] = 0xFFu;
    expect_refused(bad, len, ADSE_FRAME_E_FIELD);
    memcpy(bad, buf, len);
    bad[32 + 16 + 12 * 2] = 0xFFu; /* the third bearing's id: 0xFFFF */
    bad[32 + 16 + 12 * 2 + 1] = 0xFFu;
    expect_refused(bad, len, ADSE_FRAME_E_FIELD);
    memcpy(bad, buf, len);
    bad[1] = (uint8_t)(bad[1] | 0x02u); /* one channel more than the bytes */
    expect_refused(bad, len, ADSE_FRAME_E_SIZE);
}

/* ---------------------------------------------------------------- the time */
static int64_t t_through(int64_t t_us, int64_t ref)
{
    adse_msg_t m = fixture(0), d;
    uint8_t buf[ADSE_FRAME_MAX];
    m.t_us = t_us;
    assert_int_equal(encode_fresh(buf, 32u, &m, 0u), 32);
    assert_int_equal(adse_frame_decode(&d, buf, 32u, ref), ADSE_FRAME_OK);
    return d.t_us;
}

static void test_time_unwrap(void **state)
{
    const int64_t w = 4294967296LL, big = 5 * w + 10;
    (void)state;
    assert_true(t_through(7 * w + 123, 0) == 123); /* no reference: t32 */
    assert_true(t_through(7 * w + 123, -50) == 123);
    assert_true(t_through(w + 50, w - 100) == w + 50);  /* forwards across a wrap */
    assert_true(t_through(w - 100, w + 50) == w - 100); /* backwards across it */
    assert_true(t_through(big - 30, big) == big - 30);
    assert_true(t_through(big + 2147483647LL, big) == big + 2147483647LL); /* +-35 min: the edges */
    assert_true(t_through(big - 2147483648LL, big) == big - 2147483648LL);
    assert_true(t_through(big + 2147483648LL, big) == big - 2147483648LL); /* beyond: taken as behind */
    /* ref 100, t32 = 2^32 - 256: -256, negative, so + 2^32 */
    assert_true(t_through(w - 256, 100) == w - 256);
    assert_true(t_through(1000000, 999000) == 1000000);
}

/* ---------------------------------------------------------------- encode refusals */
static void test_encode_refusals_leave_tx_untouched(void **state)
{
    adse_msg_t m = fixture(2), bad;
    adse_frame_tx_t tx, before;
    uint8_t buf[ADSE_FRAME_MAX];
    int i;
    (void)state;
    adse_frame_tx_init(&tx, 0x03u);
    (void)send_frame(&tx, &m, 64u);
    for (i = 0; i < 14; ++i) {
        bad = m;
        switch (i) {
        case 0: bad.u_b.y = (adse_real_t)NAN; break;
        case 1: bad.w = (adse_real_t)INFINITY; break;
        case 2: bad.u_b.z = ADSE_R(70000.0); break;
        case 3: bad.u_b.x = ADSE_R(-65520.0); break;
        case 4: bad.chi_hat[1] = ADSE_R(-0.1); break;
        case 5: bad.chi_hat[0] = (adse_real_t)NAN; break;
        case 6: bad.bearing_rate[0] = adse_v3_scale(bad.bearing_rate[0], ADSE_R(1e6)); break;
        case 7: bad.bearing[1] = adse_v3_zero(); break;
        case 8: bad.bearing[0].x = (adse_real_t)NAN; break;
        case 9: bad.pose.p.y = (adse_real_t)INFINITY; break;
        case 10: bad.pose.psi = (adse_real_t)NAN; break;
        case 11: bad.pose.psi = ADSE_R(2e5); break;
        case 12: bad.cons[1].z = (adse_real_t)NAN; break;
        default: bad.n_bearings = ADSE_MAX_NEIGHBORS + 1; break;
        }
        before = tx;
        if (adse_frame_encode(&tx, buf, 255u, &bad) != ADSE_FRAME_E_FIELD) fail_msg("case %d not refused", i);
        assert_memory_equal(&tx, &before, sizeof tx);
    }
    /* an item this frame does not carry is not checked (the frame that carries it refuses it) */
    bad = m;
    bad.chi_hat[1] = ADSE_R(-0.1);
    assert_int_equal(adse_frame_encode(&tx, buf, 32u, &bad), 32);
}

static void test_determinism(void **state)
{
    const adse_msg_t m = fixture(5);
    adse_frame_tx_t a, b;
    uint8_t ba[ADSE_FRAME_MAX], bb[ADSE_FRAME_MAX];
    int f, na, nb;
    (void)state;
    adse_frame_tx_init(&a, 0x21u);
    adse_frame_tx_init(&b, 0x21u);
    for (f = 0; f < 6; ++f) {
        memset(ba, 0x11, sizeof ba);
        memset(bb, 0xEE, sizeof bb);
        na = adse_frame_encode(&a, ba, 60u, &m);
        nb = adse_frame_encode(&b, bb, 60u, &m);
        assert_true(na == nb && na >= 32);
        assert_memory_equal(ba, bb, (size_t)na);
        assert_memory_equal(&a, &b, sizeof a);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_f16_every_finite_half_is_exact),
        cmocka_unit_test(test_f16_ties_to_even_subnormals_and_limits),
        cmocka_unit_test(test_f16_random_values_round_to_nearest),
        cmocka_unit_test(test_psi_bound_over_a_sweep),
        cmocka_unit_test(test_oct_bound_over_the_sphere),
        cmocka_unit_test(test_rate_round_trip_and_radial_part),
        cmocka_unit_test(test_whole_message_at_255),
        cmocka_unit_test(test_16_bit_ids_round_trip),
        cmocka_unit_test(test_golden_frame),
        cmocka_unit_test(test_scheduler_paper1_at_64),
        cmocka_unit_test(test_scheduler_ties),
        cmocka_unit_test(test_scheduler_paper4_at_64),
        cmocka_unit_test(test_scheduler_forgets_a_bearing_that_leaves),
        cmocka_unit_test(test_header_only_at_32_and_arguments),
        cmocka_unit_test(test_decode_refusals_leave_m_untouched),
        cmocka_unit_test(test_time_unwrap),
        cmocka_unit_test(test_encode_refusals_leave_tx_untouched),
        cmocka_unit_test(test_determinism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
