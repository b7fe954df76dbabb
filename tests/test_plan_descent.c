/* test_plan_descent.c: the descent along the constraints from a reached
 * gait (src/plan_descent.c), checked against finite differences of the
 * objective along the constraints, not against its own model. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "rootless/dynamics.h"
#include "rootless/plan.h"
#include "test_util.h"
#include "plan_descent.h"
#include "plan_newton.h"
#include "shooting.h"

#define TOL 1e-6 /* the constraints' tolerance here */

/* the soft compliant rod (its effort is a quadrature of the torques) aimed
 * at where the gait `to` ends after T, the heading free */
static rr_PlanProblem problem(const rr_Model *m, const rr_GaitParams *to, double T) {
  rr_PlanProblem p;
  memset(&p, 0, sizeof p);
  p.model = m;
  p.gait = *to;
  p.phase0 = 0.3;
  p.target = rr_default_target();
  double pose[3];
  tu_end_pose(&p, to, T, pose);
  p.target.pose[0] = pose[0];
  p.target.pose[1] = pose[1];
  return p;
}

static rr_PlanOptions options(double T) {
  rr_PlanOptions o = rr_default_plan_options();
  o.horizon = T;
  o.segments = 1;
  o.objective = RR_OBJECTIVE_EFFORT;
  o.threads = 1;
  o.rtol = 1e-10; /* differences of the objective below need it quiet */
  o.atol = 1e-12;
  return o;
}

/* the worst violation of sh's rows at z */
static double worst(rr_Shooting *sh, const double *z) {
  const int n = rr_shooting_nvar(sh), m = rr_shooting_ncon(sh);
  double *b = malloc((size_t)(2 * n + 3 * m) * sizeof(double));
  double *zl = b, *zu = zl + n, *gl = zu + n, *gu = gl + m, *g = gu + m;
  rr_shooting_bounds(sh, zl, zu, gl, gu);
  assert_int_equal(rr_shooting_constraints(sh, z, g), RR_OK);
  double w = 0;
  for (int i = 0; i < m; i++) w = fmax(w, fmax(gl[i] - g[i], g[i] - gu[i]));
  free(b);
  return w;
}

/* the objective at z moved by h along the unit tangent t and corrected
 * back onto the constraints by Gauss-Newton */
static double along(rr_Shooting *sh, const double *z, const double *t, double h, double *zt) {
  const int n = rr_shooting_nvar(sh);
  for (int j = 0; j < n; j++) zt[j] = z[j] + h * t[j];
  rr__NewtonOutcome nw;
  assert_int_equal(rr__plan_newton(sh, TOL * 1e-2, 8, zt, &nw), RR_OK);
  assert_true(nw.converged);
  double f;
  assert_int_equal(rr_shooting_objective(sh, zt, &f), RR_OK);
  return f;
}

/* a progress callback that asks to stop at its first report */
static int stop_at_once(const rr_PlanProgress *p, void *user) {
  int *calls = user;
  ++*calls;
  return p->iteration >= 1;
}

/* From a gait the Levenberg-Marquardt correction put on a target's two
 * position rows, a descent whose progress callback asks to stop after its
 * first step stops there, lower and on the rows. In full, the descent lowers the effort, stays on the rows and in
 * the bounds, and ends where the objective is stationary along them: there
 * its central differences along two directions of the rows' null space are
 * under a hundredth of those at the start, where they are not small. */
static void test_descent_reaches_a_stationary_point(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  const double T = 2.0;
  const rr_GaitParams to = {0.5, 6.0, -1.0, 0.1}, from = {0.45, 6.5, -0.9, 0.05};
  rr_PlanProblem p = problem(m, &to, T);
  rr_PlanOptions o = options(T);
  char err[256];
  rr_Shooting *sh = rr_shooting_create(&p, &o, 1, err, sizeof err);
  assert_non_null(sh);
  const int n = rr_shooting_nvar(sh), nnz = rr_shooting_nnz(sh), mc = rr_shooting_ncon(sh);
  assert_int_equal(n, 4);
  double *z = malloc((size_t)n * sizeof(double)), *z0 = malloc((size_t)n * sizeof(double));
  double *zt = malloc((size_t)n * sizeof(double)), *vals = malloc((size_t)nnz * sizeof(double));
  int *row = malloc((size_t)nnz * sizeof(int)), *col = malloc((size_t)nnz * sizeof(int));
  double *b = malloc((size_t)(2 * n + 2 * mc) * sizeof(double));
  double *zl = b, *zu = zl + n, *gl = zu + n, *gu = gl + mc;
  rr_shooting_bounds(sh, zl, zu, gl, gu);
  rr_shooting_jacobian_structure(sh, row, col);
  assert_int_equal(rr_shooting_guess(sh, &from, 1, T, z), RR_OK);
  rr__NewtonOutcome nw;
  assert_int_equal(rr__plan_lm(sh, TOL, RR_PLAN_LM_STEPS, z, &nw), RR_OK);
  assert_true(nw.converged);
  memcpy(z0, z, (size_t)n * sizeof(double));
  int first, comp[3];
  assert_int_equal(rr_shooting_terminal(sh, &first, comp), 2);
  /* the slopes of the objective along the rows, at z: two tangents (the
   * null space of the position rows' Jacobian, by Gram-Schmidt on the unit
   * vectors), central differences of h */
  double slope[2][2];
  for (int at = 0; at < 2; at++) {
    const double *x = at ? z : z0;
    assert_int_equal(rr_shooting_jacobian(sh, x, vals), RR_OK);
    double J[2][4] = {{0}};
    for (int k = 0; k < nnz; k++)
      if (row[k] == first || row[k] == first + 1) J[row[k] - first][col[k]] += vals[k];
    /* Q: the rows orthonormalized; the tangents: unit vectors out of their
     * span and of the tangents before */
    double Q[2][4], basis[2][4];
    for (int r = 0; r < 2; r++) {
      memcpy(Q[r], J[r], sizeof Q[r]);
      for (int s = 0; s < r; s++) {
        double d = 0;
        for (int j = 0; j < 4; j++) d += Q[s][j] * Q[r][j];
        for (int j = 0; j < 4; j++) Q[r][j] -= d * Q[s][j];
      }
      double nq = 0;
      for (int j = 0; j < 4; j++) nq += Q[r][j] * Q[r][j];
      for (int j = 0; j < 4; j++) Q[r][j] /= sqrt(nq);
    }
    int nb = 0;
    for (int e = 0; e < 4 && nb < 2; e++) {
      double v[4] = {0};
      v[e] = 1;
      for (int s = 0; s < 2 + nb; s++) {
        const double *u = s < 2 ? Q[s] : basis[s - 2];
        double d = 0;
        for (int j = 0; j < 4; j++) d += u[j] * v[j];
        for (int j = 0; j < 4; j++) v[j] -= d * u[j];
      }
      double nv = 0;
      for (int j = 0; j < 4; j++) nv += v[j] * v[j];
      if (nv < 1e-6) continue;
      for (int j = 0; j < 4; j++) basis[nb][j] = v[j] / sqrt(nv);
      nb++;
    }
    assert_int_equal(nb, 2);
    const double h = 1e-3;
    for (int t = 0; t < 2; t++)
      slope[at][t] = (along(sh, x, basis[t], h, zt) - along(sh, x, basis[t], -h, zt)) / (2 * h);
    if (at == 0) { /* the descent, from z0: stopped by its callback, then in full */
      rr__DescentOutcome out;
      int calls = 0;
      const rr__DescentReport rep = {stop_at_once, &calls, 0, 1};
      memcpy(zt, z0, (size_t)n * sizeof(double));
      assert_int_equal(rr__plan_descend(sh, TOL, RR_PLAN_DESCENT_STEPS, &rep, zt, &out), RR_OK);
      assert_int_equal(calls, 1);
      assert_int_equal(out.iterations, 1);
      assert_false(out.converged);
      assert_true(out.f < out.f0 && worst(sh, zt) <= TOL);
      assert_int_equal(rr__plan_descend(sh, TOL, RR_PLAN_DESCENT_STEPS, NULL, z, &out), RR_OK);
      printf("    descent: %d steps, effort %.6g -> %.6g (%s)\n", out.iterations, out.f0, out.f, out.why);
      assert_true(out.converged);
      assert_true(out.f < 0.9 * out.f0);
      double f;
      assert_int_equal(rr_shooting_objective(sh, z, &f), RR_OK);
      assert_true(fabs(f - out.f) <= 1e-9 * fabs(f));
      assert_true(worst(sh, z) <= TOL);
      for (int j = 0; j < n; j++) assert_true(z[j] > zl[j] && z[j] < zu[j]); /* an interior minimum */
    }
  }
  printf("    slopes along the rows: start %.3g, %.3g; end %.3g, %.3g\n", slope[0][0], slope[0][1],
         slope[1][0], slope[1][1]);
  const double s0 = fmax(fabs(slope[0][0]), fabs(slope[0][1]));
  assert_true(s0 > 0);
  assert_true(fabs(slope[1][0]) < 1e-2 * s0 && fabs(slope[1][1]) < 1e-2 * s0);
  free(z), free(z0), free(zt), free(vals), free(row), free(col), free(b);
  rr_shooting_destroy(sh);
  rr_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_descent_reaches_a_stationary_point),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
