/* plan_newton.c: a start corrected onto the constraints by Gauss-Newton
 * steps (issue 14.3; and 14.2 for plans without an objective).
 *
 * A warm start from a nearby solved target (a targets library's neighbours,
 * interpolated, or --warm-start RESULT.json) is close to a gait that
 * reaches: the terminal constraints are nearly satisfied and the map from
 * the gait to the end pose is smooth there. Newton's method on g_E(z) = 0
 * (the equality rows of the transcription: the terminal pose, and continuity
 * and phase rows with several segments), with the exact Jacobian from the
 * CVODES forward sensitivities, then converges in a few steps where the
 * interior-point solve from the same point needs 10 or more iterations.
 * There are more variables than equalities, so each step is the smallest in
 * the scaled norm |D^-1 dz| (D the width of each variable's bounds, 1 where
 * unbounded, 0 where fixed):
 *
 *   dz = -D^2 J^T (J D^2 J^T + mu I)^-1 r            (minimum-norm Gauss-Newton)
 *
 * with J the rows of the equalities and of the inequalities the iterate
 * violates (r their distance to the bound), and mu a tiny Levenberg term
 * (1e-12 of the mean diagonal) that only keeps the factorization defined.
 * A variable on a bound whose step would leave it is held there and the
 * step computed again without it; what is left is clipped to the variable
 * bounds, and the step halved (at most
 * MAX_HALVINGS times) until the violation decreases. The objective is not
 * minimized: the correction keeps the gait as close to the warm start as
 * the constraints allow, so a warm start interpolated between optimal
 * neighbours stays near optimal (to second order in the distance to them).
 * Each iterate costs one sensitivity run (the values come with it). A step
 * that leaves more than SLOW of the violation after the second (the
 * iteration stalls: the start is too far) ends the attempt early.
 *
 * The same correction is the first try of a plan with objective none (the
 * reach race): from the problem's own guess with node states, as the first
 * stage of the path of targets (plan_homotopy.c, at most RR_PLAN_PATH_STEPS
 * steps in all) when the gait-cycle map is not used (in single shooting
 * rr__plan_lm below instead), else plainly (at most RR_PLAN_REACH_STEPS);
 * a feasibility problem needs nothing else, and where the guess is too far
 * Ipopt takes over (from the path's last stage when that got at least
 * RR_PLAN_HALFWAY of the way, else from the guess). A variable on a bound
 * whose step would leave it is held there (at most MAX_HELD_PASSES times the
 * step is computed again).
 *
 * With multiple shooting the steps are condensed where that pays
 * (rr_shooting_condensed, shooting.h): the node states move with the
 * linearized continuity rows, d s_i = a_i + M_i d gait, and the step is the
 * minimum-norm one in the gait variables alone for the other rows'
 * condensed linearization, gc + Jc d gait. A step costs ngait + 1
 * directional sensitivities per segment instead of nx + the local gait's,
 * and the node states are not simulated but stepped (lifted Newton: the
 * shipped forward and turn plans land in single shooting's 3 to 4 steps at
 * every segment count). A step is kept when it lowers the condensed rows'
 * violation (the pose the linearization predicts once the continuity
 * residuals are carried to the end) or the violation itself: judged by the
 * raw continuity residuals alone, which mix joint rates with metres, the
 * turn's first full step was rejected at every segment count, a step after
 * which it converges. Convergence still needs every row, continuity too,
 * within tol, and an attempt that does not converge returns the kept
 * iterate of the lowest violation.
 *
 * rr__plan_lm is the reach race's own-guess correction in single shooting
 * (issue 14.2): Levenberg-Marquardt on |r|^2 with a trust region. The step
 * is the same minimum-norm step with a Levenberg term mu that is not tiny
 * (LM_DAMP0 at first, of the mean diagonal of J D^2 J^T), and no variable
 * moves more than the radius (LM_RADIUS at most, of its bounds' width). A
 * trial is kept when |r|^2 falls by at least LM_KEEP of what the
 * linearization predicts (the ratio rho). It costs one plain run, and the
 * Jacobian is run only where it is kept; in Newton's regime (a step the
 * radius does not cut, first or after a step kept uncut with rho > LM_GOOD)
 * the trial is the sensitivity run itself. A trial that fails sets the
 * radius to half its own size and doubles mu; one with rho > LM_GOOD
 * quarters mu and lets the radius grow to twice its size. Measured on problems/bench
 * (results/BENCHMARKS.md): the full Gauss-Newton step of the halving
 * correction, unbounded, jumped the undamped turn's amplitude to 0 (the
 * robot stands still; nothing moves it off that point), and from the soft
 * turn's and turn-left-45-paper's guesses the halving steps stalled where
 * these land in 7. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "data_impl.h"
#include "plan_history.h"
#include "plan_impl.h"
#include "plan_newton.h"

#define MAX_HALVINGS 2
#define MAX_HELD_PASSES 4 /* steps recomputed with variables held on their bounds */
#define SLOW 0.9 /* a step that leaves more than this of the violation: stalling, give up */

#define LM_DAMP0 1e-6      /* the first Levenberg term, of the mean diagonal of J D^2 J^T */
#define LM_RADIUS 0.25     /* the largest step of a variable, of its bounds' width */
#define LM_MIN_RADIUS 1e-4 /* ... below which no step lowers |r|^2: give up */
#define LM_KEEP 1e-4       /* a trial is kept when rho, actual over predicted decrease, exceeds this */
#define LM_GOOD 0.75       /* ... and when it exceeds this the model is trusted more */
#define LM_SLOW 0.95       /* a kept step that leaves more than this of |r|^2 is slow; */
#define LM_SLOW_STEPS 4    /* ... this many in a row: stalled, give up */
#define LM_TRIALS 3        /* trials per step allowed, over the attempt */

/* (plan_newton.h) */
double rr__plan_violation(int m, const double *g, const double *gl, const double *gu, int *rows,
                          double *resid, int *nr, double *ss) {
  double worst = 0, sum = 0;
  int n = 0;
  for (int i = 0; i < m; i++) {
    double r = 0;
    int take = gl[i] == gu[i];
    if (take) r = g[i] - gl[i];
    else if (g[i] < gl[i]) r = g[i] - gl[i], take = 1;
    else if (g[i] > gu[i]) r = g[i] - gu[i], take = 1;
    if (!isfinite(g[i])) {
      if (nr) *nr = 0;
      if (ss) *ss = HUGE_VAL;
      return HUGE_VAL;
    }
    if (fabs(r) > worst) worst = fabs(r);
    sum += r * r;
    if (take && rows) {
      rows[n] = i;
      resid[n++] = r;
    }
  }
  if (nr) *nr = n;
  if (ss) *ss = sum;
  return worst;
}

typedef struct Work {
  int n, m, nnz;
  int nc;        /* the step's columns: n, or the gait's when condensed */
  int cond;      /* condensed multiple shooting (shooting.h) */
  int ncont;     /* continuity rows (first in g): eliminated when condensed */
  double *zl, *zu, *gl, *gu, *g, *D2, *D2h;
  int *row, *col, *rows, *map;
  double *vals, *resid, *Jr, *A, *L, *dz, *ztry, *y;
  double *zbest;  /* the accepted iterate of the lowest violation */
  double *gc, *Jc, *za, *az, *Mz; /* condensed: the linearization; the step's start in
                                    * absolute z, and the step's a_i and M_i there */
  double *dg;     /* condensed scratch: the clipped gait step (nc) */
  double damp;    /* the Levenberg term, of the mean diagonal of J D^2 J^T (0: 1e-12) */
} Work;

static void work_free(Work *w) {
  free(w->zl);
  free(w->row);
}

static int work_alloc(Work *w, rr_Shooting *sh) {
  memset(w, 0, sizeof *w);
  w->n = rr_shooting_nvar(sh);
  w->m = rr_shooting_ncon(sh);
  w->nnz = rr_shooting_nnz(sh);
  w->cond = rr_shooting_condensable(sh);
  w->nc = w->cond ? rr_shooting_ngait(sh) : w->n;
  int first, comp[3];
  rr_shooting_terminal(sh, &first, comp);
  w->ncont = first;
  const size_t n = (size_t)w->n, m = (size_t)w->m, nnz = (size_t)w->nnz, nc = (size_t)w->nc;
  const size_t ncond = w->cond ? m + m * nc + 2 * n + n * nc + nc : 0;
  /* one block of doubles, one of ints */
  w->zl = malloc((2 * n + 3 * m + 2 * n + nnz + m + m * n + 2 * m * m + 3 * n + m + ncond) *
                 sizeof(double));
  w->row = malloc((2 * nnz + 2 * m + 1) * sizeof(int));
  if (!w->zl || !w->row) {
    work_free(w);
    return -1;
  }
  w->zu = w->zl + n;
  w->gl = w->zu + n;
  w->gu = w->gl + m;
  w->g = w->gu + m;
  w->D2 = w->g + m;
  w->D2h = w->D2 + n;
  w->vals = w->D2h + n;
  w->resid = w->vals + nnz;
  w->Jr = w->resid + m;      /* (nr x nc) the step's rows of J */
  w->A = w->Jr + m * n;      /* (nr x nr) */
  w->L = w->A + m * m;
  w->dz = w->L + m * m;
  w->ztry = w->dz + n;
  w->zbest = w->ztry + n;
  w->y = w->zbest + n;
  if (w->cond) {
    w->gc = w->y + m;
    w->Jc = w->gc + m;
    w->za = w->Jc + m * nc;
    w->az = w->za + n;
    w->Mz = w->az + n; /* (n x nc) */
    w->dg = w->Mz + n * nc;
  }
  w->col = w->row + nnz;
  w->rows = w->col + nnz;
  w->map = w->rows + m; /* row of g -> row of the step, -1 when out */
  rr_shooting_bounds(sh, w->zl, w->zu, w->gl, w->gu);
  rr_shooting_jacobian_structure(sh, w->row, w->col);
  for (size_t j = 0; j < n; j++) {
    double width = w->zu[j] - w->zl[j];
    w->D2[j] = width == 0 ? 0.0 : width < 1e18 ? width * width : 1.0;
  }
  return 0;
}

/* the minimum-norm step dz for the nr rows with the scaling D2h (J
 * evaluated at the iterate); 0, or -1 when J D^2 J^T cannot be factored */
static int step_scaled(Work *w, int nr) {
  const int n = w->nc;
  const double *D2 = w->D2h;
  double trace = 0;
  for (int a = 0; a < nr; a++)
    for (int b = 0; b <= a; b++) {
      double s = 0;
      for (int j = 0; j < n; j++) s += w->Jr[(size_t)a * n + j] * D2[j] * w->Jr[(size_t)b * n + j];
      w->A[a * nr + b] = w->A[b * nr + a] = s;
      if (a == b) trace += s;
    }
  double mu = (w->damp > 0 ? w->damp : 1e-12) * (trace > 0 ? trace / nr : 1.0);
  for (int a = 0; a < nr; a++) w->A[a * nr + a] += mu;
  if (rru_cholesky(nr, w->A, w->L) != 0) return -1;
  double *y = w->y; /* (J D^2 J^T)^-1 r */
  memcpy(y, w->resid, (size_t)nr * sizeof(double));
  rru_cholesky_solve(nr, w->L, y);
  for (int j = 0; j < n; j++) {
    double s = 0;
    for (int a = 0; a < nr; a++) s += w->Jr[(size_t)a * n + j] * y[a];
    w->dz[j] = -D2[j] * s;
  }
  return 0;
}

/* The minimum-norm step dz at z for the nr rows (J evaluated there) over
 * the variables free to move: a variable on a bound whose step would leave
 * it is held there (its scale zeroed) and the step computed again, until
 * none would (clipping such a step to the bound instead would keep only
 * part of a step that no longer meets the linearized rows: a warm start
 * whose neighbour's gait is at omega's lower bound did not land). 0, or -1
 * when J D^2 J^T cannot be factored. Condensed, the columns are the gait
 * variables and the rows their condensed linearization. */
static int step(Work *w, int nr, const double *z) {
  const int n = w->nc;
  memset(w->Jr, 0, (size_t)nr * (size_t)n * sizeof(double));
  if (w->cond) {
    for (int k = 0; k < nr; k++)
      memcpy(w->Jr + (size_t)k * n, w->Jc + (size_t)w->rows[k] * n, (size_t)n * sizeof(double));
  } else {
    for (int i = 0; i < w->m; i++) w->map[i] = -1;
    for (int k = 0; k < nr; k++) w->map[w->rows[k]] = k;
    for (int k = 0; k < w->nnz; k++)
      if (w->map[w->row[k]] >= 0) w->Jr[(size_t)w->map[w->row[k]] * n + w->col[k]] += w->vals[k];
  }
  memcpy(w->D2h, w->D2, (size_t)n * sizeof(double));
  for (int pass = 0; pass <= MAX_HELD_PASSES; pass++) {
    if (step_scaled(w, nr) != 0) return -1;
    int held = 0;
    for (int j = 0; j < n && pass < MAX_HELD_PASSES; j++)
      if (w->D2h[j] > 0 && ((z[j] <= w->zl[j] && w->dz[j] < 0) || (z[j] >= w->zu[j] && w->dz[j] > 0))) {
        w->D2h[j] = 0;
        held = 1;
      }
    if (!held) break;
  }
  return 0;
}

/* z = the step's start ztry + f dz, the variables clipped to their bounds.
 * Condensed, in absolute variables: the gait moved by its clipped step dg,
 * each node state by f a_i + M_i dg (the linearized continuity rows at the
 * clipped gait), then clipped too (the node joints' limits are rows of the
 * lift: unbounded here; what else is bounded is not lifted) */
static void take_step(Work *w, rr_Shooting *sh, double f, double *z) {
  if (!w->cond) {
    for (int j = 0; j < w->n; j++) z[j] = fmin(fmax(w->ztry[j] + f * w->dz[j], w->zl[j]), w->zu[j]);
    return;
  }
  const int n = w->n, nc = w->nc;
  double *dg = w->dg;
  for (int l = 0; l < nc; l++) dg[l] = fmin(fmax(w->za[l] + f * w->dz[l], w->zl[l]), w->zu[l]) - w->za[l];
  for (int j = 0; j < n; j++) {
    double d = j < nc ? dg[j] : f * w->az[j];
    for (int l = 0; j >= nc && l < nc; l++) d += w->Mz[(size_t)j * nc + l] * dg[l];
    z[j] = fmin(fmax(w->za[j] + d, w->zl[j]), w->zu[j]);
  }
  rr_shooting_from_abs(sh, z, z);
}

/* condensed: the step's start in absolute variables, and its a_i and M_i
 * (from the sweep at z) */
static void keep_condensed(Work *w, rr_Shooting *sh, const double *z) {
  rr_shooting_to_abs(sh, z, w->za);
  rr_shooting_condensed_nodes(sh, w->az, w->Mz);
}

rr_Status rr__plan_newton(rr_Shooting *sh, double tol, int maxit, double *z, rr__NewtonOutcome *out) {
  memset(out, 0, sizeof *out);
  out->violation = HUGE_VAL;
  Work w;
  if (work_alloc(&w, sh) != 0) return RR_ERR_MEMORY;
  rr_Status st = RR_OK;
  int nr = 0, halvings = 0;
  /* merit: what a step must lower, the violation itself, or condensed the
   * condensed rows' (an accepted step lowered either); before, vbefore: both
   * at the last accepted iterate; vbest: the lowest violation accepted, at
   * zbest, which is what an attempt that does not converge returns */
  double before = HUGE_VAL, vbefore = HUGE_VAL, vbest = HUGE_VAL, f = 1.0;
  memcpy(w.zbest, z, (size_t)w.n * sizeof(double));
  for (;;) {
    /* the Jacobian first: the values at z come with the sensitivity run */
    if (w.cond) {
      st = rr_shooting_condensed(sh, z, w.g, w.gc, w.Jc);
    } else {
      st = rr_shooting_jacobian(sh, z, w.vals);
      if (st == RR_OK) st = rr_shooting_constraints(sh, z, w.g);
    }
    /* the step's rows: the violated ones, or condensed (below) the condensed rows' */
    double v = st == RR_OK
                   ? rr__plan_violation(w.m, w.g, w.gl, w.gu, w.cond ? NULL : w.rows, w.resid, &nr, NULL)
                   : HUGE_VAL;
    double merit = v;
    if (st == RR_OK && w.cond) {
      /* the step's rows: the condensed ones, continuity eliminated */
      merit = rr__plan_violation(w.m - w.ncont, w.gc + w.ncont, w.gl + w.ncont, w.gu + w.ncont, w.rows,
                        w.resid, &nr, NULL);
      for (int k = 0; k < nr; k++) w.rows[k] += w.ncont;
    }
    if (st == RR_ERR_INTERRUPTED) break;
    if (v <= tol) {
      out->violation = v;
      out->converged = 1;
      break;
    }
    if (out->iterations > 0 && !(merit < before || v < vbefore)) {
      /* the last step lowered neither: back along it */
      if (halvings == MAX_HALVINGS) {
        snprintf(out->why, sizeof out->why, "no step lowered the violation %.3g (wanted %.3g)%s%.160s",
                 vbest, tol, st != RR_OK ? "; the last trial failed: " : "",
                 st != RR_OK ? rr_shooting_error(sh) : "");
        break;
      }
      halvings++;
      f *= 0.5;
      take_step(&w, sh, f, z);
      continue;
    }
    if (st != RR_OK) {
      snprintf(out->why, sizeof out->why, "a sensitivity run failed: %.200s", rr_shooting_error(sh));
      break;
    }
    if (v < vbest) {
      vbest = v;
      memcpy(w.zbest, z, (size_t)w.n * sizeof(double));
    }
    if (out->iterations >= 2 && merit > SLOW * before && v > SLOW * vbefore) {
      snprintf(out->why, sizeof out->why, "converging slowly: step %d left %.3g of the violation %.3g",
               out->iterations, v / vbefore, vbefore);
      break;
    }
    before = merit;
    vbefore = v;
    if (out->iterations == maxit) {
      snprintf(out->why, sizeof out->why, "%d steps left a violation of %.3g (wanted %.3g)", maxit, v, tol);
      break;
    }
    if (w.cond && nr == 0) {
      /* every condensed row holds: only the continuity residuals are left,
       * which the node states' a_i close without moving the gait */
      memset(w.dz, 0, (size_t)w.nc * sizeof(double));
    } else if (nr == 0 || step(&w, nr, z) != 0) {
      snprintf(out->why, sizeof out->why, "the constraint Jacobian is rank-deficient");
      break;
    }
    /* the full step, clipped to the bounds; judged at the next iterate */
    out->iterations++;
    halvings = 0;
    f = 1.0;
    if (w.cond) keep_condensed(&w, sh, z);
    memcpy(w.ztry, z, (size_t)w.n * sizeof(double)); /* the point the step starts from */
    take_step(&w, sh, 1.0, z);
  }
  if (!out->converged && st != RR_ERR_INTERRUPTED) {
    memcpy(z, w.zbest, (size_t)w.n * sizeof(double));
    out->violation = vbest;
  }
  work_free(&w);
  return st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY ? st : RR_OK;
}

rr_Status rr__plan_lm(rr_Shooting *sh, double tol, int maxit, double *z, rr__NewtonOutcome *out) {
  memset(out, 0, sizeof *out);
  out->violation = HUGE_VAL;
  Work w;
  if (work_alloc(&w, sh) != 0) return RR_ERR_MEMORY;
  double *gt = malloc((size_t)w.m * sizeof(double)); /* a trial's constraints */
  /* the Jacobian at z is jac[cur] (w.vals), a trial's goes to the other */
  double *extra = malloc((size_t)(w.nnz > 0 ? w.nnz : 1) * sizeof(double));
  double *jac[2] = {w.vals, extra};
  int cur = 0;
  if (!gt || !extra) {
    free(gt), free(extra);
    work_free(&w);
    return RR_ERR_MEMORY;
  }
  /* before the first trial and after a step kept uncut with rho > LM_GOOD:
   * an uncut step is in Newton's regime */
  int sure = 1;
  rr_Status st = RR_OK;
  int nr = 0, trials = 0, slow = 0;
  double v = HUGE_VAL, F = HUGE_VAL, radius = LM_RADIUS;
  w.damp = LM_DAMP0;
  if (w.cond) {
    snprintf(out->why, sizeof out->why, "Levenberg-Marquardt takes no condensed steps");
    goto done;
  }
  st = rr_shooting_jacobian(sh, z, w.vals);
  if (st == RR_OK) st = rr_shooting_constraints(sh, z, w.g);
  if (st != RR_OK) {
    snprintf(out->why, sizeof out->why, "the start's sensitivity run failed: %.200s", rr_shooting_error(sh));
    goto done;
  }
  v = rr__plan_violation(w.m, w.g, w.gl, w.gu, w.rows, w.resid, &nr, &F);
  for (;;) {
    if (v <= tol) {
      out->converged = 1;
      break;
    }
    if (!isfinite(F)) {
      snprintf(out->why, sizeof out->why, "the constraints at the start are not finite");
      break;
    }
    if (out->iterations == maxit || trials == LM_TRIALS * maxit) {
      snprintf(out->why, sizeof out->why,
               "%d Levenberg-Marquardt steps (%d trials) left a violation of %.3g (wanted %.3g)",
               out->iterations, trials, v, tol);
      break;
    }
    if (nr == 0 || step(&w, nr, z) != 0) {
      snprintf(out->why, sizeof out->why, "the constraint Jacobian is rank-deficient");
      break;
    }
    /* within the radius: no variable moves more than radius of its bounds' width */
    double size = 0;
    for (int j = 0; j < w.n; j++)
      if (w.D2[j] > 0) size = fmax(size, fabs(w.dz[j]) / sqrt(w.D2[j]));
    if (size > radius) {
      for (int j = 0; j < w.n; j++) w.dz[j] *= radius / size;
      size = radius;
    }
    for (int j = 0; j < w.n; j++) w.ztry[j] = fmin(fmax(z[j] + w.dz[j], w.zl[j]), w.zu[j]);
    double lin = 0; /* |r + J dz|^2 for the clipped step: the predicted |r|^2 */
    for (int a = 0; a < nr; a++) {
      double s = w.resid[a];
      for (int j = 0; j < w.n; j++) s += w.Jr[(size_t)a * w.n + j] * (w.ztry[j] - z[j]);
      lin += s * s;
    }
    trials++;
    /* in Newton's regime a trial is likely kept: the sensitivity run there
     * gives its values and the next step's Jacobian at once (as in
     * rr__plan_newton); else a plain run judges it first. Not with
     * differences, whose Jacobian ends away from the trial (its values
     * would be one more run) */
    const int newton = sure && size < radius && !rr_shooting_differences(sh);
    st = newton ? rr_shooting_jacobian(sh, w.ztry, jac[1 - cur]) : RR_OK;
    if (st == RR_OK) st = rr_shooting_constraints(sh, w.ztry, gt);
    if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) break;
    double Ft = HUGE_VAL; /* a failed run: rejected */
    if (st == RR_OK) rr__plan_violation(w.m, gt, w.gl, w.gu, NULL, NULL, NULL, &Ft);
    const double pred = F - lin;
    double rho = pred > 0 ? (F - Ft) / pred : -1.0;
    /* kept: its Jacobian, into the other buffer so that z's stays whole if
     * that run fails (a failed run rejects the trial), and the values of the
     * same run */
    if (rho > LM_KEEP && !newton) {
      st = rr_shooting_jacobian(sh, w.ztry, jac[1 - cur]);
      if (st == RR_OK) st = rr_shooting_constraints(sh, w.ztry, gt);
    }
    if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) break;
    if (st != RR_OK) rho = -1.0, st = RR_OK;
    if (rho > LM_KEEP) {
      memcpy(z, w.ztry, (size_t)w.n * sizeof(double));
      out->iterations++;
      slow = Ft > LM_SLOW * F ? slow + 1 : 0;
      cur = 1 - cur;
      w.vals = jac[cur];
      memcpy(w.g, gt, (size_t)w.m * sizeof(double));
      v = rr__plan_violation(w.m, w.g, w.gl, w.gu, w.rows, w.resid, &nr, &F);
      sure = rho > LM_GOOD && size < radius;
      if (rho > LM_GOOD) {
        w.damp = fmax(0.25 * w.damp, 1e-12);
        radius = fmin(LM_RADIUS, fmax(radius, 2 * size));
      }
      if (slow == LM_SLOW_STEPS && v > tol) {
        snprintf(out->why, sizeof out->why,
                 "Levenberg-Marquardt stalled at a violation of %.3g after %d steps", v, out->iterations);
        break;
      }
    } else {
      sure = 0;
      radius = 0.5 * size;
      w.damp *= 2;
      if (radius < LM_MIN_RADIUS) {
        snprintf(out->why, sizeof out->why,
                 "no Levenberg-Marquardt step lowered the violation %.3g (a local minimum of |r|^2)", v);
        break;
      }
    }
  }
done:
  out->violation = v;
  free(gt);
  w.vals = jac[0];
  free(extra);
  work_free(&w);
  return st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY ? st : RR_OK;
}

int rr__plan_newton_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_Shooting *sh,
                         double *z0, int keep, int maxit, double tol, int method, double rho,
                         const volatile sig_atomic_t *interrupt, rr_PlanResult *r, rr_Status *st,
                         char *why, size_t whylen) {
  const int n = rr_shooting_nvar(sh);
  double *z = malloc((size_t)n * sizeof(double));
  *st = z ? RR_OK : RR_ERR_MEMORY;
  if (!z) return 0;
  memcpy(z, z0, (size_t)n * sizeof(double));
  rr__NewtonOutcome nw;
  const int path = method == RR_PLAN_CORRECT_PATH;
  /* a path kept only from half the way on is given up as soon as it starts badly */
  *st = path ? rr__plan_homotopy(sh, rho, tol, maxit,
                                 keep == RR_PLAN_KEEP_HALFWAY ? RR_PLAN_HALFWAY : 0.0, z, &nw)
        : method == RR_PLAN_CORRECT_LM ? rr__plan_lm(sh, tol, maxit, z, &nw)
                                       : rr__plan_newton(sh, tol, maxit, z, &nw);
  int moved = 0;
  if (*st == RR_OK && !nw.converged && nw.iterations > 0 &&
      (keep == RR_PLAN_KEEP_BEST || (keep == RR_PLAN_KEEP_HALFWAY && path && nw.lambda >= RR_PLAN_HALFWAY))) {
    memcpy(z0, z, (size_t)n * sizeof(double)); /* the full solve from the best iterate */
    moved = 1;
  }
  if (*st != RR_OK || !nw.converged) {
    if (*st != RR_OK) snprintf(why, whylen, "%s", rr_status_str(*st));
    else if (moved && path)
      snprintf(why, whylen, "%.200s; from its last stage, %.0f%% of the way", nw.why, 100 * nw.lambda);
    else if (moved)
      snprintf(why, whylen, "%.200s; from its best iterate", nw.why);
    else
      snprintf(why, whylen, "%s", nw.why);
    free(z);
    return 0;
  }
  int nn;
  rr_shooting_decode(sh, z, r->params, r->times, r->phases, &nn, &r->horizon);
  free(z);
  r->mode = opt->mode;
  r->phase0 = prob->phase0;
  if (!rr__plan_verified(prob, opt, r, interrupt, "corrected gait", NULL, why, whylen, st)) return 0;
  if (!rr__plan_within(prob, r) || rr__plan_torque_exceeded(opt, r)) {
    snprintf(why, whylen, "the corrected gait verified %.3g m and %.3g rad off%s", r->err_position,
             r->err_heading, rr__plan_torque_exceeded(opt, r) ? ", over the torque limit" : "");
    return 0;
  }
  snprintf(r->solver, sizeof r->solver, "ipopt");
  r->solver_code = 0;
  snprintf(r->solver_status, sizeof r->solver_status, "Newton_Converged");
  r->iterations = nw.iterations;
  r->solver_objective = r->objective;
  if (!rr__history_push(r, nw.iterations, r->objective, nw.violation)) {
    *st = RR_ERR_MEMORY;
    return 0;
  }
  r->status = RR_PLAN_REACHED;
  char along[96] = "";
  if (path && nw.stages > 1)
    snprintf(along, sizeof along, " along a path of %d target%s from where it ended", nw.stages,
             nw.stages == 1 ? "" : "s");
  snprintf(r->message, sizeof r->message,
           "verified within the tolerance: the %s corrected onto the constraints by %d "
           "%s step%s%s (%s; plan.newton: false for Ipopt alone)",
           prob->warm_params ? "warm start" : "initial guess", nw.iterations,
           method == RR_PLAN_CORRECT_LM ? "Levenberg-Marquardt" : "Gauss-Newton",
           nw.iterations == 1 ? "" : "s", along,
           opt->objective == RR_OBJECTIVE_NONE ? "no objective" : "the objective not minimized further");
  return 1;
}
