/* linsol_structured.c: a SUNDIALS linear solver for the Newton systems of a
 * second-order ODE, y = (x, v), x_dot = v, v_dot = a(x, v).
 *
 * CVODES hands the solver A = I - gamma J with J = [0 I; A_x A_v], so
 *   A = [ I            -gamma I          ]
 *       [ -gamma A_x    I - gamma A_v    ].
 * Eliminating the first block row leaves one n-square system:
 *   (I - gamma A_v - gamma^2 A_x) v = r_v + gamma A_x r_x,   x = r_x + gamma v,
 * an LU of n^3/3 flops instead of (2n)^3/3: 8 times less factorization. The
 * reduced matrix is read straight off A, so it needs no knowledge of the
 * Jacobian beyond the exact identity blocks our Jacobian function writes.
 *
 * The LU is our own: Debian builds SUNDIALS without optimization (-O0), and
 * its SUNDlsMat_denseGETRF / GETRS were 6% of a paper-8r run, more than the
 * rest of this solver. lu_factor and lu_solve are the same algorithm,
 * operation for operation, so factors and solutions are bit-for-bit
 * SUNDIALS' own. */
#include <math.h>
#include <stdlib.h>

#include <sunmatrix/sunmatrix_dense.h>

#include "sim_impl.h"

typedef struct StructuredContent {
  sunindextype n;   /* half the system size */
  realtype gamma;
  SUNMatrix R;      /* reduced matrix, LU-factored in place (n x n) */
  sunindextype *piv;
  SUNMatrix BL;     /* the block -gamma A_x of the last setup (n x n) */
  sunindextype last_flag;
} StructuredContent;

#define CONTENT(S) ((StructuredContent *)(S)->content)

/* LU with partial pivoting of the n-square column-major a (a[j] is column
 * j), in place, pivots in p. Returns 0, or k + 1 when pivot k is zero. */
static sunindextype lu_factor(realtype **a, sunindextype n, sunindextype *p) {
  for (sunindextype k = 0; k < n; k++) {
    realtype *col_k = a[k];
    sunindextype l = k;
    for (sunindextype i = k + 1; i < n; i++)
      if (fabs(col_k[i]) > fabs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == 0) return k + 1;
    if (l != k)
      for (sunindextype j = 0; j < n; j++) {
        realtype t = a[j][l];
        a[j][l] = a[j][k];
        a[j][k] = t;
      }
    /* multipliers below the pivot, then the trailing columns */
    realtype mult = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < n; i++) col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; j++) {
      realtype *col_j = a[j], a_kj = col_j[k];
      if (a_kj != 0)
        for (sunindextype i = k + 1; i < n; i++) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

/* b <- (LU)^-1 P b for the factors of lu_factor */
static void lu_solve(realtype **a, sunindextype n, const sunindextype *p, realtype *b) {
  for (sunindextype k = 0; k < n; k++) {
    sunindextype pk = p[k];
    if (pk != k) {
      realtype t = b[k];
      b[k] = b[pk];
      b[pk] = t;
    }
  }
  /* b[k] is read into a local: the compiler cannot tell that the updates
   * below never write it */
  for (sunindextype k = 0; k < n - 1; k++) { /* L y = b, unit diagonal */
    const realtype *col_k = a[k], bk = b[k];
    for (sunindextype i = k + 1; i < n; i++) b[i] -= col_k[i] * bk;
  }
  for (sunindextype k = n - 1; k > 0; k--) { /* U x = y */
    const realtype *col_k = a[k];
    const realtype bk = (b[k] /= col_k[k]);
    for (sunindextype i = 0; i < k; i++) b[i] -= col_k[i] * bk;
  }
  b[0] /= a[0][0];
}

static SUNLinearSolver_Type ls_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ls_id(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}

static int ls_initialize(SUNLinearSolver S) {
  CONTENT(S)->last_flag = 0;
  return SUNLS_SUCCESS;
}

static int ls_setup(SUNLinearSolver S, SUNMatrix A) {
  StructuredContent *c = CONTENT(S);
  const sunindextype n = c->n;
  realtype **a = SM_COLS_D(A), **r = SM_COLS_D(c->R), **bl = SM_COLS_D(c->BL);
  /* the top-right block is exactly -gamma I */
  c->gamma = -a[n][0];
  const realtype g = c->gamma;
  for (sunindextype j = 0; j < n; j++)
    for (sunindextype i = 0; i < n; i++) {
      realtype lower_left = a[j][n + i];
      bl[j][i] = lower_left;
      r[j][i] = a[n + j][n + i] + g * lower_left;
    }
  c->last_flag = lu_factor(r, n, c->piv);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol) {
  (void)A;
  (void)tol;
  StructuredContent *c = CONTENT(S);
  const sunindextype n = c->n;
  realtype *xd = N_VGetArrayPointer(x), *bd = N_VGetArrayPointer(b);
  realtype **bl = SM_COLS_D(c->BL);
  /* v = R^-1 (r_v - BL r_x), x = r_x + gamma v; b and x may alias */
  realtype *v = xd + n;
  for (sunindextype i = 0; i < n; i++) v[i] = bd[n + i];
  for (sunindextype j = 0; j < n; j++) {
    realtype rx = bd[j];
    for (sunindextype i = 0; i < n; i++) v[i] -= bl[j][i] * rx;
  }
  lu_solve(SM_COLS_D(c->R), n, c->piv, v);
  for (sunindextype i = 0; i < n; i++) xd[i] = bd[i] + c->gamma * v[i];
  c->last_flag = 0;
  return SUNLS_SUCCESS;
}

static sunindextype ls_last_flag(SUNLinearSolver S) { return CONTENT(S)->last_flag; }

static int ls_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  StructuredContent *c = CONTENT(S);
  if (c) {
    SUNMatDestroy(c->R);
    SUNMatDestroy(c->BL);
    free(c->piv);
    free(c);
  }
  S->content = NULL;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver rr__linsol_structured(sunindextype n, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return NULL;
  StructuredContent *c = calloc(1, sizeof *c);
  if (!c) {
    SUNLinSolFreeEmpty(S);
    return NULL;
  }
  S->content = c;
  S->ops->gettype = ls_type;
  S->ops->getid = ls_id;
  S->ops->initialize = ls_initialize;
  S->ops->setup = ls_setup;
  S->ops->solve = ls_solve;
  S->ops->lastflag = ls_last_flag;
  S->ops->free = ls_free;
  c->n = n;
  c->R = SUNDenseMatrix(n, n, ctx);
  c->BL = SUNDenseMatrix(n, n, ctx);
  c->piv = malloc((size_t)n * sizeof(sunindextype));
  if (!c->R || !c->BL || !c->piv) {
    ls_free(S);
    return NULL;
  }
  return S;
}
