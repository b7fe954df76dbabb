/* plan_homotopy.c: continuation in the target (plan_newton.h; issue 13.2).
 *
 * A far target seen from a map guess is metres from where that gait ends,
 * and over a long horizon the end pose is a strongly nonlinear function of
 * the gait: a Gauss-Newton step aimed at the target itself overshoots, and
 * an interior-point solve from there wanders (the far set's runs: the
 * infeasibility falls for a few iterations, then stalls at metres). Yet the
 * guess does reach something, its own end pose p0, and the map from gaits
 * to end poses is smooth. So walk the target from p0 to the real one p1
 * along the straight path p(lambda) = p0 + lambda (p1 - p0), 0 < lambda <= 1,
 * each stage corrected onto its target by the minimum-norm Gauss-Newton
 * steps of plan_newton.c from the previous stage's gait (there are more
 * variables than terminal rows, so the gaits follow a path through the
 * solutions of each stage's target). The first stage is the whole way
 * (plain Gauss-Newton, which is all a near or mildly nonlinear target
 * needs); a stage that does not converge (within STAGE_STEPS steps when it
 * is not the last; a stalling one stops sooner, plan_newton.c) is retried at
 * half the distance, and one that does lets the next go twice as far.
 * Distances are in the pose metric, heading weighted by rho.
 * Intermediate stages are solved loosely (STAGE_TOL of their distance: it
 * is a path, not a result), the last one to tol.
 *
 * The walk fails when a stage shrinks below MIN_FRACTION of the whole
 * distance (a fold of the end-pose map, or a bound the path runs into),
 * before any stage has converged below first_fraction of it (when that is
 * larger: a caller that wants the path only where it starts well), or when
 * the budget of Gauss-Newton steps is spent; z is then the last accepted
 * stage's gait, nearer the target than the guess, for Ipopt to go on from. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_newton.h"

#define STAGE_STEPS 4      /* Gauss-Newton steps a stage may take */
#define STAGE_TOL 0.05     /* an intermediate stage's tolerance, of its distance */
#define MIN_FRACTION 0.1   /* the shortest stage, of the whole distance */

static double distance(const double *a, const double *b, const int *comp, int nt, double rho) {
  double s = 0;
  for (int i = 0; i < nt; i++) {
    double d = (a[comp[i]] - b[comp[i]]) * (comp[i] == 2 ? rho : 1.0);
    s += d * d;
  }
  return sqrt(s);
}

rr_Status rr__plan_homotopy(rr_Shooting *sh, double rho, double tol, int budget,
                            double first_fraction, double *z, rr__NewtonOutcome *out) {
  memset(out, 0, sizeof *out);
  out->violation = HUGE_VAL;
  int first, comp[3];
  const int nt = rr_shooting_terminal(sh, &first, comp);
  const int n = rr_shooting_nvar(sh), m = rr_shooting_ncon(sh);
  double *g = malloc((size_t)m * sizeof(double)), *zc = malloc((size_t)n * sizeof(double));
  double *gl = malloc((size_t)(2 * m + 2 * n) * sizeof(double));
  const int nnz = rr_shooting_nnz(sh);
  double *jac = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof(double));
  if (!g || !zc || !gl || !jac) {
    free(g), free(zc), free(gl), free(jac);
    return RR_ERR_MEMORY;
  }
  double *gu = gl + m, *zl = gu + m, *zu = zl + n;
  rr_shooting_bounds(sh, zl, zu, gl, gu);
  double p0[3] = {0, 0, 0}, p1[3] = {0, 0, 0}, pt[3];
  for (int a = 0; a < nt; a++) p1[comp[a]] = gl[first + a];
  /* where the start ends: the path's origin, from a sensitivity run (the
   * first stage's first Gauss-Newton step needs it at z, and the
   * transcription keeps it: no run of its own); condensed steps use no
   * sparse Jacobian and their sweep keeps no cache, so there a plain run of
   * the values, which the first sweep repeats */
  rr_Status st = rr_shooting_condensable(sh) ? RR_OK : rr_shooting_jacobian(sh, z, jac);
  if (st == RR_OK) st = rr_shooting_constraints(sh, z, g);
  if (st != RR_OK) {
    snprintf(out->why, sizeof out->why, "the start's run failed: %.200s", rr_shooting_error(sh));
    goto done;
  }
  for (int a = 0; a < nt; a++) p0[comp[a]] = g[first + a];
  const double whole = distance(p0, p1, comp, nt, rho);
  double lambda = 0, dl = 1.0; /* the first stage is the whole way: plain Gauss-Newton */
  memcpy(zc, z, (size_t)n * sizeof(double));
  while (st == RR_OK) {
    const double lt = fmin(1.0, lambda + dl), d = (lt - lambda) * whole;
    memcpy(pt, p0, sizeof pt);
    for (int a = 0; a < nt; a++) pt[comp[a]] = p0[comp[a]] + lt * (p1[comp[a]] - p0[comp[a]]);
    rr_shooting_set_target(sh, pt);
    const int last = lt >= 1.0;
    const int left = budget - out->iterations;
    if (left <= 0) {
      snprintf(out->why, sizeof out->why, "%d Gauss-Newton steps walked the target %.0f%% of its %.3g m",
               budget, 100 * lambda, whole);
      break;
    }
    rr__NewtonOutcome o;
    memcpy(z, zc, (size_t)n * sizeof(double));
    st = rr__plan_newton(sh, last ? tol : fmax(tol, STAGE_TOL * d),
                         last || left < STAGE_STEPS ? left : STAGE_STEPS, z, &o);
    out->iterations += o.iterations;
    out->violation = o.violation;
    if (st != RR_OK) break;
    if (o.converged) {
      memcpy(zc, z, (size_t)n * sizeof(double));
      lambda = lt;
      out->stages++;
      if (last) {
        out->converged = 1;
        break;
      }
      dl = fmin(2.0 * dl, 1.0);
    } else {
      /* half the stage that failed (not of dl: after a success doubled it
       * past the target, lambda + dl / 2 could be the same target again) */
      dl = 0.5 * (lt - lambda);
      if (dl < (lambda > 0 ? MIN_FRACTION : fmax(first_fraction, MIN_FRACTION))) {
        snprintf(out->why, sizeof out->why,
                 "the path of targets stalled %.0f%% of the way (%.3g m): %.180s", 100 * lambda,
                 whole, o.why);
        break;
      }
    }
  }
  if (!out->converged) memcpy(z, zc, (size_t)n * sizeof(double)); /* the last stage reached */
  out->lambda = lambda;
done:
  rr_shooting_set_target(sh, p1);
  free(g), free(zc), free(gl), free(jac);
  return st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY ? st : RR_OK;
}
