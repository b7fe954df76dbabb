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
 * Jacobian beyond the exact identity blocks our Jacobian function writes. */
#include <stdlib.h>

#include <sundials/sundials_dense.h>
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
  c->last_flag = SUNDlsMat_denseGETRF(r, n, n, c->piv);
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
  SUNDlsMat_denseGETRS(SM_COLS_D(c->R), n, c->piv, v);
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
