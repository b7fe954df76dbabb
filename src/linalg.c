/* linalg.c: the small dense kernels of the hot path, row-major, no allocation.
 *
 * M is at most (RR_MAX_LINKS + 2) square and usually 5 to 35: a plain
 * Cholesky in registers beats a LAPACK call's overhead at these sizes (the
 * same choice as MuJoCo's mj_factorM). The Newton matrices of the integrator
 * are LU-factored in linsol_structured.c instead. */
#include <math.h>

#include "data_impl.h"

int rru_cholesky(int n, const double *A, double *L) {
  for (int j = 0; j < n; j++) {
    double *Lj = L + j * n;
    double s = A[j * n + j];
    for (int k = 0; k < j; k++) s -= Lj[k] * Lj[k];
    if (!(s > 0) || !isfinite(s)) return -1; /* not positive definite */
    double djj = sqrt(s);
    Lj[j] = djj;
    double inv = 1.0 / djj;
    for (int i = j + 1; i < n; i++) {
      double *Li = L + i * n;
      double t = A[i * n + j];
      for (int k = 0; k < j; k++) t -= Li[k] * Lj[k];
      Li[j] = t * inv;
    }
  }
  return 0;
}

void rru_cholesky_solve(int n, const double *L, double *x) {
  /* Both sweeps subtract a solved unknown from the rows still open instead
   * of forming one dot product per row: the updates are independent, so
   * the only chain left is one multiply per unknown. The reciprocals of the
   * diagonal do not depend on x and are computed off that chain. */
  for (int j = 0; j < n; j++) { /* L y = b, column by column */
    double yj = x[j] * (1.0 / L[j * n + j]);
    x[j] = yj;
    for (int i = j + 1; i < n; i++) x[i] -= L[i * n + j] * yj;
  }
  for (int k = n - 1; k >= 0; k--) { /* L^T x = y: row k of L is column k of L^T */
    const double *Lk = L + k * n;
    double xk = x[k] * (1.0 / Lk[k]);
    x[k] = xk;
    for (int i = 0; i < k; i++) x[i] -= Lk[i] * xk;
  }
}

int rru_inv3(const double A[9], double Ainv[9]) {
  double c00 = A[4] * A[8] - A[5] * A[7];
  double c01 = A[5] * A[6] - A[3] * A[8];
  double c02 = A[3] * A[7] - A[4] * A[6];
  double det = A[0] * c00 + A[1] * c01 + A[2] * c02;
  double scale = fabs(A[0]) + fabs(A[4]) + fabs(A[8]);
  if (!(fabs(det) > 1e-300) || !isfinite(det) || fabs(det) < 1e-14 * scale * scale * scale)
    return -1;
  double id = 1.0 / det;
  Ainv[0] = c00 * id;
  Ainv[1] = (A[2] * A[7] - A[1] * A[8]) * id;
  Ainv[2] = (A[1] * A[5] - A[2] * A[4]) * id;
  Ainv[3] = c01 * id;
  Ainv[4] = (A[0] * A[8] - A[2] * A[6]) * id;
  Ainv[5] = (A[2] * A[3] - A[0] * A[5]) * id;
  Ainv[6] = c02 * id;
  Ainv[7] = (A[1] * A[6] - A[0] * A[7]) * id;
  Ainv[8] = (A[0] * A[4] - A[1] * A[3]) * id;
  return 0;
}

int rru_solve3(const double A[9], const double b[3], double x[3]) {
  double Ai[9];
  if (rru_inv3(A, Ai) != 0) return -1;
  double b0 = b[0], b1 = b[1], b2 = b[2];
  x[0] = Ai[0] * b0 + Ai[1] * b1 + Ai[2] * b2;
  x[1] = Ai[3] * b0 + Ai[4] * b1 + Ai[5] * b2;
  x[2] = Ai[6] * b0 + Ai[7] * b1 + Ai[8] * b2;
  return 0;
}
