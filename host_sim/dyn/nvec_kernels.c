/*
 * host_sim/dyn/nvec_kernels.c - the fleet's N_Vector loops (see nvec_kernels.h).
 */
#include "nvec_kernels.h"

#include <math.h>

/* ------------------------------------------------------------------------------------------
 * Vector kernels. Debian's libsundials 6.4.1 is built without optimisation (its serial
 * N_Vector loops keep every variable on the stack: objdump -d libsundials_nvecserial.so),
 * and with 102-element vectors those loops were ~75 % of the fleet's instructions
 * (callgrind). CVODE reaches vectors only through the ops table of the vector given to
 * CVodeInit, and clones copy that table, so we keep the serial N_Vector (content, memory
 * and N_VGetArrayPointer unchanged) and point the ops CVODE uses at these equivalent loops,
 * compiled with our flags. Semantics are those of the SUNDIALS serial vector.
 * ------------------------------------------------------------------------------------------ */
#define VD(v) NV_DATA_S(v)
#define VN(v) NV_LENGTH_S(v)

static void k_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = VD(x), *yd = VD(y);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = a * xd[i] + b * yd[i]; }
}
static void k_const(sunrealtype c, N_Vector z)
{
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = c; }
}
static void k_prod(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = VD(x), *yd = VD(y);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = xd[i] * yd[i]; }
}
static void k_div(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = VD(x), *yd = VD(y);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = xd[i] / yd[i]; }
}
static void k_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = VD(x);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = c * xd[i]; }
}
static void k_abs(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = VD(x);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = fabs(xd[i]); }
}
static void k_inv(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = VD(x);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = 1.0 / xd[i]; }
}
static void k_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
    const sunrealtype *xd = VD(x);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = xd[i] + b; }
}
static sunrealtype k_maxnorm(N_Vector x)
{
    const sunrealtype *xd = VD(x);
    sunrealtype m = 0.0;
    for (sunindextype i = 0, n = VN(x); i < n; ++i) { m = fabs(xd[i]) > m ? fabs(xd[i]) : m; }
    return m;
}
static sunrealtype k_wsqrsum(N_Vector x, N_Vector w)
{
    const sunrealtype *xd = VD(x), *wd = VD(w);
    sunrealtype s = 0.0;
    for (sunindextype i = 0, n = VN(x); i < n; ++i) {
        const sunrealtype p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}
static sunrealtype k_wrmsnorm(N_Vector x, N_Vector w) { return sqrt(k_wsqrsum(x, w) / (sunrealtype)VN(x)); }
static sunrealtype k_min(N_Vector x)
{
    const sunrealtype *xd = VD(x);
    sunrealtype m = xd[0];
    for (sunindextype i = 1, n = VN(x); i < n; ++i) { m = xd[i] < m ? xd[i] : m; }
    return m;
}
static void k_compare(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = VD(x);
    sunrealtype *zd = VD(z);
    for (sunindextype i = 0, n = VN(z); i < n; ++i) { zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0; }
}
static booleantype k_invtest(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = VD(x);
    sunrealtype *zd = VD(z);
    booleantype ok = SUNTRUE;
    for (sunindextype i = 0, n = VN(z); i < n; ++i) {
        if (xd[i] == 0.0) {
            ok = SUNFALSE;
        } else {
            zd[i] = 1.0 / xd[i];
        }
    }
    return ok;
}
static int k_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
    sunrealtype *zd = VD(z);
    const sunindextype n = VN(z);
    /* z may be X[0] (SUNDIALS allows it): accumulate in place starting from X[0] */
    const sunrealtype *x0 = VD(X[0]);
    for (sunindextype i = 0; i < n; ++i) { zd[i] = c[0] * x0[i]; }
    for (int j = 1; j < nv; ++j) {
        const sunrealtype *xj = VD(X[j]);
        const sunrealtype cj = c[j];
        for (sunindextype i = 0; i < n; ++i) { zd[i] += cj * xj[i]; }
    }
    return 0;
}
static int k_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    const sunrealtype *xd = VD(x);
    for (int j = 0; j < nv; ++j) {
        const sunrealtype *yd = VD(Y[j]);
        sunrealtype *zd = VD(Z[j]);
        for (sunindextype i = 0, n = VN(x); i < n; ++i) { zd[i] = a[j] * xd[i] + yd[i]; }
    }
    return 0;
}
static int k_linearsumvectorarray(int nv, sunrealtype a, N_Vector *X, sunrealtype b, N_Vector *Y, N_Vector *Z)
{
    for (int j = 0; j < nv; ++j) { k_linearsum(a, X[j], b, Y[j], Z[j]); }
    return 0;
}
static int k_scalevectorarray(int nv, sunrealtype *c, N_Vector *X, N_Vector *Z)
{
    for (int j = 0; j < nv; ++j) { k_scale(c[j], X[j], Z[j]); }
    return 0;
}
static int k_constvectorarray(int nv, sunrealtype c, N_Vector *Z)
{
    for (int j = 0; j < nv; ++j) { k_const(c, Z[j]); }
    return 0;
}
static int k_wrmsnormvectorarray(int nv, N_Vector *X, N_Vector *W, sunrealtype *nrm)
{
    for (int j = 0; j < nv; ++j) { nrm[j] = k_wrmsnorm(X[j], W[j]); }
    return 0;
}

void hs_nvec_install_kernels(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = k_linearsum;
    o->nvconst = k_const;
    o->nvprod = k_prod;
    o->nvdiv = k_div;
    o->nvscale = k_scale;
    o->nvabs = k_abs;
    o->nvinv = k_inv;
    o->nvaddconst = k_addconst;
    o->nvmaxnorm = k_maxnorm;
    o->nvwrmsnorm = k_wrmsnorm;
    o->nvmin = k_min;
    o->nvcompare = k_compare;
    o->nvinvtest = k_invtest;
    o->nvwsqrsumlocal = k_wsqrsum;
    o->nvmaxnormlocal = k_maxnorm;
    o->nvminlocal = k_min;
    o->nvinvtestlocal = k_invtest;
    o->nvlinearcombination = k_linearcombination;
    o->nvscaleaddmulti = k_scaleaddmulti;
    o->nvlinearsumvectorarray = k_linearsumvectorarray;
    o->nvscalevectorarray = k_scalevectorarray;
    o->nvconstvectorarray = k_constvectorarray;
    o->nvwrmsnormvectorarray = k_wrmsnormvectorarray;
    /* ops we do not provide (masked norms, fused array ops) fall back to SUNDIALS' own */
    o->nvwrmsnormmaskvectorarray = NULL;
    o->nvscaleaddmultivectorarray = NULL;
    o->nvlinearcombinationvectorarray = NULL;
}
