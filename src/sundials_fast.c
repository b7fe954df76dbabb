/* sundials_fast.c: optimized kernels behind SUNDIALS' serial vector and
 * dense matrix objects.
 *
 * Debian 12 builds SUNDIALS 6.4.1 without optimization (-O0: every loop
 * index goes through memory), so on our short vectors (2(N+2) entries) the
 * integrator spent more time in N_VLinearSum and friends than in the
 * dynamics. SUNDIALS lets a program replace the operations of a vector or
 * matrix object through its ops table, and clones inherit the table, so
 * installing these on the state vector, the quadrature vector and the
 * Jacobian matrix before CVODES clones them moves CVODES' vector and
 * matrix arithmetic onto code compiled with the library's flags (fused and
 * array operations fall back to these; the rarely used rest stays stock).
 *
 * Each kernel computes exactly what SUNDIALS' own serial kernel computes,
 * element by element and in the same order (N_VLinearSum's special cases
 * included), so trajectories are bit-for-bit those of the stock build. */
#include <math.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim_impl.h"

/* --- vectors --------------------------------------------------------------- */

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

/* z = a x + b y. SUNDIALS' special cases are exact rewrites of a x + b y
 * except a == b and a == -b, which it evaluates as a (x + y) and
 * a (x - y): those two are kept. */
static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype *zd = DAT(z);
  if (a == b)
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
  else if (a == -b)
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
  else
    for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

/* Z_i = a_i x + Y_i: what SUNDIALS' fallback computes with N_VLinearSum,
 * without its unoptimized loop around the calls */
static int scale_add_multi(int nvec, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z) {
  for (int i = 0; i < nvec; i++) linear_sum(a[i], x, 1.0, Y[i], Z[i]);
  return 0;
}

static void vconst(realtype c, N_Vector z) {
  const sunindextype n = LEN(z);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

/* SUNDIALS' copy and negation cases for c = 1, -1 give c x exactly */
static void scale(realtype c, N_Vector x, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, realtype b, N_Vector z) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x);
  realtype *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b;
}

/* the reductions sum in index order, as SUNDIALS does */
static realtype dot_prod(N_Vector x, N_Vector y) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x), *yd = DAT(y);
  realtype s = 0;
  for (sunindextype i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static realtype max_norm(N_Vector x) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x);
  realtype m = 0;
  for (sunindextype i = 0; i < n; i++)
    if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

static realtype vmin(N_Vector x) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x);
  realtype m = xd[0];
  for (sunindextype i = 1; i < n; i++)
    if (xd[i] < m) m = xd[i];
  return m;
}

static realtype wsqr_sum(N_Vector x, N_Vector w) {
  const sunindextype n = LEN(x);
  const realtype *xd = DAT(x), *wd = DAT(w);
  realtype s = 0;
  for (sunindextype i = 0; i < n; i++) {
    realtype p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static realtype wrms_norm(N_Vector x, N_Vector w) {
  realtype q = wsqr_sum(x, w) / (realtype)LEN(x);
  return q <= 0 ? 0 : sqrt(q);
}

void rr__nvector_fast_ops(N_Vector v) {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = vconst;
  o->nvprod = prod;
  o->nvdiv = vdiv;
  o->nvscale = scale;
  o->nvabs = vabs;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot_prod;
  o->nvmaxnorm = max_norm;
  o->nvmin = vmin;
  o->nvwrmsnorm = wrms_norm;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvdotprodlocal = dot_prod;
  o->nvmaxnormlocal = max_norm;
  o->nvminlocal = vmin;
  o->nvwsqrsumlocal = wsqr_sum;
}

/* --- dense matrices (column-major, one contiguous block) ---------------------- */

static int mat_zero(SUNMatrix A) {
  const sunindextype len = SM_LDATA_D(A);
  realtype *a = SM_DATA_D(A);
  for (sunindextype i = 0; i < len; i++) a[i] = 0;
  return SUNMAT_SUCCESS;
}

static int mat_copy(SUNMatrix A, SUNMatrix B) {
  if (SM_ROWS_D(A) != SM_ROWS_D(B) || SM_COLUMNS_D(A) != SM_COLUMNS_D(B))
    return SUNMAT_ILL_INPUT;
  const sunindextype len = SM_LDATA_D(A);
  const realtype *a = SM_DATA_D(A);
  realtype *b = SM_DATA_D(B);
  for (sunindextype i = 0; i < len; i++) b[i] = a[i];
  return SUNMAT_SUCCESS;
}

/* A = c A + I */
static int mat_scale_add_i(realtype c, SUNMatrix A) {
  const sunindextype m = SM_ROWS_D(A), n = SM_COLUMNS_D(A);
  for (sunindextype j = 0; j < n; j++) {
    realtype *col = SM_COLUMN_D(A, j);
    for (sunindextype i = 0; i < m; i++) col[i] *= c;
    if (j < m) col[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

/* SUNDIALS' dense clone is a new matrix with the stock table: the copy
 * CVODES keeps of the Jacobian must get ours too */
static SUNMatrix mat_clone(SUNMatrix A) {
  SUNMatrix B = SUNDenseMatrix(SM_ROWS_D(A), SM_COLUMNS_D(A), A->sunctx);
  rr__dense_fast_ops(B);
  return B;
}

void rr__dense_fast_ops(SUNMatrix A) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_DENSE) return;
  A->ops->clone = mat_clone;
  A->ops->zero = mat_zero;
  A->ops->copy = mat_copy;
  A->ops->scaleaddi = mat_scale_add_i;
}
