/* linalg.c - float sin/cos for bounded angles; symmetric eigenvalues by cyclic Jacobi rotations. */
#include "adse/linalg.h"

/*
 * pi/2 = PIO2_1 + PIO2_2 + PIO2_3 to 5.7e-18: PIO2_1 and PIO2_2 carry 12
 * significant bits, so k PIO2_1 and k PIO2_2 are exact for |k| < 2^12
 * (|x| <= ADSE_TRIG_ACCURATE_RAD gives |k| <= 2608), and x - k PIO2_1 is
 * exact as well (Sterbenz: both within a factor 2 for k != 0).
 */
#define PIO2_1 1.57080078125f
#define PIO2_2 (-4.453584551811218e-06f)
#define PIO2_3 (-8.705515752716053e-10f)
#define TWO_OVER_PI 0.636619772367581343f
/* Adding and subtracting 1.5 * 2^23 rounds a float of magnitude < 2^22 to the
 * nearest integer (ties to even) in the current (default) rounding mode;
 * without contraction or excess precision (-std=c99 on both targets) this
 * is exact and identical on host and target. */
#define ROUND_MAGIC 12582912.0f
#if defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ > 0
#error "adse_sincosf needs float expressions evaluated in float (e.g. x87 excess precision breaks ROUND_MAGIC)"
#endif
/* Below 2^-12, x^2/6 and x^2/2 are under half an ulp: sin x rounds to x, cos x to 1. */
#define TINY_F 2.44140625e-4f
/* The float nearest pi/4 (above it): no reduction up to there. */
#define PI_4_F 0.785398185f
/* The float nearest 2 pi (above it by 1.7e-7). */
#define TWO_PI_F 6.28318548f

void adse_sincosf(float x_rad, float *sin_out, float *cos_out)
{
    float x = x_rad, k, r, z, sn, cs;
    uint32_t q;
    ADSE_ASSERT(sin_out != NULL && cos_out != NULL);
    if (!(fabsf(x) <= ADSE_TRIG_ACCURATE_RAD)) {
        if (!isfinite(x)) {
            *sin_out = *cos_out = x - x; /* NaN */
            return;
        }
        x = fmodf(x, TWO_PI_F); /* exact; |x| < 2 pi now */
    }
    if (fabsf(x) < TINY_F) {
        /* sin x = x and cos x = 1 once rounded; keeps sin(-0) = -0, which
         * the polynomial (-0 + +0) would not */
        *sin_out = x;
        *cos_out = 1.0f;
        return;
    }
    if (fabsf(x) <= PI_4_F) {
        r = x;
        q = 0u;
    } else {
        k = (x * TWO_OVER_PI + ROUND_MAGIC) - ROUND_MAGIC;
        r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
        q = (uint32_t)(int32_t)k & 3u; /* modulo 2^32: k = -1 is quadrant 3 */
    }
    z = r * r;
    /* Cephes sinf.c / cosf.c minimax polynomials on [-pi/4, pi/4] (S. L. Moshier) */
    sn = ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f) * z * r + r;
    cs = ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f) * z * z - 0.5f * z + 1.0f;
    switch (q) {
    case 0:
        *sin_out = sn;
        *cos_out = cs;
        break;
    case 1:
        *sin_out = cs;
        *cos_out = -sn;
        break;
    case 2:
        *sin_out = -sn;
        *cos_out = -cs;
        break;
    default:
        *sin_out = -cs;
        *cos_out = sn;
        break;
    }
}

/*
 * Cyclic Jacobi: it needs no workspace beyond the matrix itself, is backward
 * stable (absolute eigenvalue error O(n eps |A|)), and the n <= 32 matrices of
 * the rigidity analysis make its O(n^3)-per-sweep cost irrelevant.
 */
int adse_linalg_sym_eig(adse_real_t *a, adse_real_t *eig, int n, int max_sweeps)
{
    adse_real_t frob2 = ADSE_R(0.0), thresh;
    int sweep, p, q, r, i, k, used = -1;

    ADSE_ASSERT(a != NULL && eig != NULL && n >= 0 && max_sweeps >= 1);
    if (a == NULL || eig == NULL || n <= 0) return 0;

    for (k = 0; k < n * n; ++k) frob2 += a[k] * a[k];
    /*
     * Rotations are orthogonal, so |A|_F is invariant: an off-diagonal entry
     * below eps |A|_F is at rounding level and rotating it cannot change any
     * eigenvalue by more than rounding. A sweep without a rotation is
     * convergence; this test cannot stall, unlike |off(A)| -> 0.
     */
    thresh = ADSE_REAL_EPS * ADSE_SQRT(frob2);

    for (sweep = 1; sweep <= max_sweeps && used < 0; ++sweep) {
        bool rotated = false;
        for (p = 0; p < n - 1; ++p) {
            for (q = p + 1; q < n; ++q) {
                const adse_real_t apq = a[p * n + q];
                adse_real_t theta, t, c, s, tau;
                if (!(ADSE_FABS(apq) > thresh)) continue;
                rotated = true;
                /*
                 * Smaller root t = tan(phi) of t^2 + 2 theta t - 1 = 0, so that
                 * |phi| <= pi/4; tau = tan(phi/2) form of the updates keeps
                 * the rounding error proportional to the (small) rotation.
                 * |theta| <= |A|_F / (2 thresh) ~ 1/eps: theta^2 cannot overflow.
                 */
                theta = (a[q * n + q] - a[p * n + p]) / (ADSE_R(2.0) * apq);
                t = ADSE_R(1.0) / (ADSE_FABS(theta) + ADSE_SQRT(theta * theta + ADSE_R(1.0)));
                if (theta < ADSE_R(0.0)) t = -t;
                c = ADSE_R(1.0) / ADSE_SQRT(t * t + ADSE_R(1.0));
                s = t * c;
                tau = s / (ADSE_R(1.0) + c);

                a[p * n + p] -= t * apq;
                a[q * n + q] += t * apq;
                a[p * n + q] = ADSE_R(0.0);
                a[q * n + p] = ADSE_R(0.0);
                for (r = 0; r < n; ++r) {
                    adse_real_t g, h;
                    if (r == p || r == q) continue;
                    g = a[r * n + p];
                    h = a[r * n + q];
                    a[r * n + p] = a[p * n + r] = g - s * (h + g * tau);
                    a[r * n + q] = a[q * n + r] = h + s * (g - h * tau);
                }
            }
        }
        if (!rotated) used = sweep;
    }

    /* Insertion sort: n is small and the diagonal is often nearly sorted. */
    for (i = 0; i < n; ++i) {
        const adse_real_t v = a[i * n + i];
        k = i;
        while (k > 0 && eig[k - 1] > v) {
            eig[k] = eig[k - 1];
            --k;
        }
        eig[k] = v;
    }
    return used;
}
