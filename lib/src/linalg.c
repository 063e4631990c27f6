/* linalg.c - symmetric eigenvalues by cyclic Jacobi rotations. */
#include "adse/linalg.h"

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
