/* plan_descent.c: the objective minimized along the constraints from a
 * feasible gait (the polish after a reach; issues 13.2 and 14.2).
 *
 * A reach leaves a gait z on the constraints: the terminal pose (2 or 3
 * rows) for 4 gait parameters in a constant gait, so the feasible set near z
 * is a curve or a surface. Ipopt warm-started there (the barrier at its
 * initial mu, and a filter that trades the objective against the
 * violation) leaves the constraints and ends where it will: on the shipped
 * forward problem at 261 times the effort of the gait it started from
 * (results/BENCHMARKS.md, "Reach first from the own guess"). This is a
 * feasible descent instead (a reduced-gradient method with a quasi-Newton
 * model, as GRG and feasible SQP are): every iterate is on the
 * constraints (within the tolerance), every accepted one lowers the
 * Lagrangian, and the result is the iterate of the lowest objective, so
 * never worse than the reach's gait.
 *
 * In the variables scaled by their bounds' widths (u = z / D), at a
 * feasible z with the gradient g, the Jacobian J_A of the active rows (the
 * equalities, and the inequalities at their bound), their residuals r
 * (within the tolerance) and B a model of the Lagrangian's Hessian, the step
 * is the equality-constrained QP's,
 *
 *   min g^T d + 1/2 d^T B d   s.t.   J_A d = -r,
 *   d = -B^-1 (g + J_A^T lambda),  (J_A B^-1 J_A^T) lambda = r - J_A B^-1 g,
 *
 * over the variables free to move (one on a bound whose step would leave it
 * is held, and the step computed again), cut to a radius on each variable
 * (of its bounds' width) and to the first bound it crosses. The trial is
 * taken back onto the constraints (restore: chord steps with z's Jacobian
 * over the free variables, plain runs; where they do not halve the
 * violation, rr__plan_newton: a tangent step leaves the rows at second
 * order), and kept when the Lagrangian f + lambda^T r falls by at least
 * ARMIJO of the QP's predicted decrease for it, on the restoring run and on
 * the trial's sensitivity run (which gives the next step's Jacobian and
 * gradient); else the step is halved, at most HALVINGS times. An active
 * inequality is held at its bound (no multiplier sign test), a bound by the
 * step's sign. The model: beta I at first (the first step RADIUS0 long),
 * then damped BFGS updates (Powell's) from the change of the Lagrangian's
 * gradient at the new point's least-squares multipliers. The radius doubles
 * after a kept step it cut; after halvings of a step it cut it becomes the
 * step kept. It stops when the predicted decrease is under DESC_TOL of |f|
 * (converged), after maxit steps, when no halving descends, or when the
 * progress callback asks; the result is the kept iterate of the lowest
 * objective. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "data_impl.h"
#include "plan_descent.h"
#include "plan_history.h"
#include "plan_impl.h"
#include "plan_newton.h"

#define RESTORE_STEPS 4 /* Gauss-Newton steps back onto the constraints, per trial */
#define NEWTON_STEPS 3  /* ... then Gauss-Newton steps with the Jacobian, when those fail */
#define HALVINGS 4      /* a step halved at most this often before the descent stops */
#define ARMIJO 1e-4     /* the share of the predicted decrease a trial must achieve */
#define DESC_TOL 1e-4   /* converged: the predicted decrease under this share of |f| */
#define RADIUS0 0.05    /* the first step, of each variable's bounds' width */
#define RADIUS_MAX 0.25 /* the largest step, likewise */
#define SNAP 1e-8       /* a variable this near a bound (of its width) is held there */
#define POWELL 0.2      /* damped BFGS: s^T y kept at least this share of s^T B s */

typedef struct Desc {
  int n, m, nnz;
  double *zl, *zu, *gl, *gu, *D; /* bounds; each variable's scale (0: fixed) */
  int *row, *col, *act, *idx;    /* the Jacobian's structure; active rows; free variables */
  double *vals, *c;              /* the Jacobian's values and the rows, at the last evaluation */
  double *J, *g, *Jn, *gn;       /* scaled dense Jacobian (m x n) and gradient at z, at a trial */
  double *zt, *zb, *B, *I, *BF, *LF, *V, *S, *SL, *w, *lam, *res, *rest, *rr, *d, *s, *y, *Bs;
  int *rows; /* the rows a restoration step corrects */
} Desc;

static void desc_free(Desc *q) {
  free(q->zl);
  free(q->row);
}

static int desc_alloc(Desc *q, rr_Shooting *sh) {
  memset(q, 0, sizeof *q);
  q->n = rr_shooting_nvar(sh);
  q->m = rr_shooting_ncon(sh);
  q->nnz = rr_shooting_nnz(sh);
  const size_t n = (size_t)q->n, m = (size_t)q->m, nnz = (size_t)q->nnz;
  /* one block of doubles, one of ints, carved below in this order */
  const size_t nd = 3 * n + 2 * m + nnz + m + 2 * m * n + 2 * n + n + 4 * n * n + n * m + 2 * m * m +
                    n + 4 * m + 5 * n;
  q->zl = malloc(nd * sizeof(double));
  q->row = malloc((2 * nnz + 2 * m + n + 1) * sizeof(int));
  if (!q->zl || !q->row) {
    desc_free(q);
    return -1;
  }
  double *p = q->zl + n;
  q->zu = p, p += n;
  q->D = p, p += n;
  q->gl = p, p += m;
  q->gu = p, p += m;
  q->vals = p, p += nnz;
  q->c = p, p += m;
  q->J = p, p += m * n;
  q->Jn = p, p += m * n;
  q->g = p, p += n;
  q->gn = p, p += n;
  q->zt = p, p += n;
  q->zb = p, p += n;
  q->B = p, p += n * n;
  q->I = p, p += n * n;
  q->BF = p, p += n * n;
  q->LF = p, p += n * n;
  q->V = p, p += n * m;
  q->S = p, p += m * m;
  q->SL = p, p += m * m;
  q->w = p, p += n;
  q->lam = p, p += m;
  q->res = p, p += m;
  q->rest = p, p += m;
  q->rr = p, p += m;
  q->d = p, p += n;
  q->s = p, p += n;
  q->y = p, p += n;
  q->Bs = p;
  q->col = q->row + nnz;
  q->act = q->col + nnz;
  q->idx = q->act + m;
  q->rows = q->idx + n;
  rr_shooting_bounds(sh, q->zl, q->zu, q->gl, q->gu);
  rr_shooting_jacobian_structure(sh, q->row, q->col);
  for (size_t j = 0; j < n; j++) {
    double width = q->zu[j] - q->zl[j];
    q->D[j] = width == 0 ? 0.0 : width < 1e18 ? width : 1.0;
    for (size_t k = 0; k < n; k++) q->I[j * n + k] = j == k;
  }
  return 0;
}

/* the values at z (one sensitivity run, or its cache): f, the scaled
 * gradient gs (n) and the scaled dense Jacobian Js (m x n); q->c the rows */
static rr_Status evaluate(Desc *q, rr_Shooting *sh, const double *z, double *f, double *gs, double *Js) {
  rr_Status st = rr_shooting_jacobian(sh, z, q->vals);
  if (st == RR_OK) st = rr_shooting_constraints(sh, z, q->c);
  if (st == RR_OK) st = rr_shooting_objective(sh, z, f);
  if (st == RR_OK) st = rr_shooting_gradient(sh, z, gs);
  if (st != RR_OK) return st;
  int finite = isfinite(*f);
  memset(Js, 0, (size_t)q->m * (size_t)q->n * sizeof(double));
  for (int k = 0; k < q->nnz; k++) {
    Js[(size_t)q->row[k] * q->n + q->col[k]] += q->vals[k] * q->D[q->col[k]];
    finite = finite && isfinite(q->vals[k]);
  }
  for (int j = 0; j < q->n; j++) {
    gs[j] *= q->D[j];
    finite = finite && isfinite(gs[j]);
  }
  for (int i = 0; i < q->m; i++) finite = finite && isfinite(q->c[i]);
  return finite ? RR_OK : RR_ERR_SOLVER;
}

/* the active rows at the feasible point whose rows are q->c: the
 * equalities, and the inequalities within tol of (or past) a bound; their
 * count */
static int active_rows(Desc *q, double tol) {
  int na = 0;
  for (int i = 0; i < q->m; i++)
    if (q->gl[i] == q->gu[i] || q->c[i] <= q->gl[i] + tol || q->c[i] >= q->gu[i] - tol) q->act[na++] = i;
  return na;
}

/* the active rows' residuals at the rows q->c (their distance to the bound
 * they are held at) into res (na) */
static void residuals(const Desc *q, int na, double *res) {
  for (int r = 0; r < na; r++) {
    const int i = q->act[r];
    const double lo = q->c[i] - q->gl[i], hi = q->c[i] - q->gu[i];
    res[r] = q->gl[i] == q->gu[i] || fabs(lo) < fabs(hi) ? lo : hi;
  }
}

/* The multipliers lam (na) and the step d (n, scaled; 0 on held variables)
 * of the QP with the model M (n x n: B, or I for the least-squares
 * multipliers) over the free variables q->idx[0..nf-1], for the na active
 * rows of Js, their residuals res (J_A d = -res; NULL: 0) and the gradient
 * gs. 0, or -1 when a factorization fails. */
static int qp_solve(Desc *q, const double *M, const double *Js, const double *res, const double *gs, int nf,
                    int na) {
  const int n = q->n;
  const int *ix = q->idx;
  for (int a = 0; a < nf; a++)
    for (int b = 0; b < nf; b++) q->BF[a * nf + b] = M[(size_t)ix[a] * n + ix[b]];
  if (rru_cholesky(nf, q->BF, q->LF) != 0) return -1;
  for (int a = 0; a < nf; a++) q->w[a] = gs[ix[a]]; /* w = B^-1 g */
  rru_cholesky_solve(nf, q->LF, q->w);
  for (int r = 0; r < na; r++) { /* column r of V = B^-1 J_A^T */
    double *v = q->d;            /* scratch */
    for (int a = 0; a < nf; a++) v[a] = Js[(size_t)q->act[r] * n + ix[a]];
    rru_cholesky_solve(nf, q->LF, v);
    for (int a = 0; a < nf; a++) q->V[(size_t)a * na + r] = v[a];
  }
  double trace = 0;
  for (int r = 0; r < na; r++) /* S = J_A V */
    for (int t = 0; t < na; t++) {
      double sum = 0;
      for (int a = 0; a < nf; a++) sum += Js[(size_t)q->act[r] * n + ix[a]] * q->V[(size_t)a * na + t];
      q->S[r * na + t] = sum;
      if (r == t) trace += sum;
    }
  for (int r = 0; r < na; r++) q->S[r * na + r] += 1e-12 * (trace > 0 ? trace / na : 1.0);
  if (na > 0 && rru_cholesky(na, q->S, q->SL) != 0) return -1;
  for (int r = 0; r < na; r++) { /* lam = -S^-1 J_A w */
    double sum = 0;
    for (int a = 0; a < nf; a++) sum += Js[(size_t)q->act[r] * n + ix[a]] * q->w[a];
    q->lam[r] = (res ? res[r] : 0.0) - sum;
  }
  if (na > 0) rru_cholesky_solve(na, q->SL, q->lam);
  memset(q->d, 0, (size_t)n * sizeof(double));
  for (int a = 0; a < nf; a++) { /* d = -(w + V lam) */
    double sum = q->w[a];
    for (int r = 0; r < na; r++) sum += q->V[(size_t)a * na + r] * q->lam[r];
    q->d[ix[a]] = -sum;
  }
  return 0;
}

/* the free variables at z: the scaled ones (q->idx); their count */
static int free_vars(Desc *q) {
  int nf = 0;
  for (int j = 0; j < q->n; j++)
    if (q->D[j] > 0) q->idx[nf++] = j;
  return nf;
}

/* of the nf free variables, those the step d would move off a bound they
 * are on (or within SNAP of) dropped; the count left */
static int hold(Desc *q, const double *z, const double *d, int nf) {
  int kept = 0;
  for (int a = 0; a < nf; a++) {
    const int j = q->idx[a];
    const double near = SNAP * q->D[j];
    if ((z[j] <= q->zl[j] + near && d[j] < 0) || (z[j] >= q->zu[j] - near && d[j] > 0)) continue;
    q->idx[kept++] = j;
  }
  return kept;
}

/* the QP step at z with the model B: the variables a step would move off
 * their bounds held, and it computed again; the number of free variables
 * (at most na: no direction left), or -1 when a factorization fails */
static int step(Desc *q, const double *z, int na) {
  int nf = free_vars(q);
  for (;;) {
    if (nf <= na) return nf;
    if (qp_solve(q, q->B, q->J, q->res, q->g, nf, na) != 0) return -1;
    const int left = hold(q, z, q->d, nf);
    if (left == nf) return nf;
    nf = left;
  }
}

static double dot(int n, const double *a, const double *b) {
  double s = 0;
  for (int j = 0; j < n; j++) s += a[j] * b[j];
  return s;
}

/* the gradient of the Lagrangian, gs + Js_A^T lam, into out (n) */
static void lagrangian_gradient(const Desc *q, const double *Js, const double *gs, int na, double *out) {
  for (int j = 0; j < q->n; j++) {
    double s = gs[j];
    for (int r = 0; r < na; r++) s += Js[(size_t)q->act[r] * q->n + j] * q->lam[r];
    out[j] = s;
  }
}

/* B updated by damped BFGS from the step s and the gradient change y */
static void bfgs(Desc *q) {
  const int n = q->n;
  for (int i = 0; i < n; i++) q->Bs[i] = dot(n, q->B + (size_t)i * n, q->s);
  const double sBs = dot(n, q->s, q->Bs);
  double sy = dot(n, q->s, q->y);
  if (!(sBs > 0)) return;
  if (sy < POWELL * sBs) { /* Powell's damping: y moved toward B s */
    const double th = (1 - POWELL) * sBs / (sBs - sy);
    for (int i = 0; i < n; i++) q->y[i] = th * q->y[i] + (1 - th) * q->Bs[i];
    sy = dot(n, q->s, q->y);
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      q->B[(size_t)i * n + j] += q->y[i] * q->y[j] / sy - q->Bs[i] * q->Bs[j] / sBs;
}

/* The trial zt taken back onto the constraints by chord steps: the
 * minimum-norm step for the rows off their bounds at zt (the equalities and
 * any inequality past a bound) with the Jacobian at the step's start (q->J,
 * scaled) over the step's nf free variables (q->idx: one held on a bound
 * stays there), each a plain run, at most RESTORE_STEPS, while each at least
 * halves the violation. 1 when every row is then within tol (q->c the rows
 * at zt, its objective in the same run's cache), 0 when not (or a run
 * failed), -1 with *st on an interruption or out of memory. */
static int restore(Desc *q, rr_Shooting *sh, double tol, int nf, double *zt, rr_Status *st) {
  const int n = q->n;
  const int *ix = q->idx;
  double before = HUGE_VAL;
  for (int it = 0;; it++) {
    *st = rr_shooting_constraints(sh, zt, q->c);
    if (*st == RR_ERR_INTERRUPTED || *st == RR_ERR_MEMORY) return -1;
    if (*st != RR_OK) {
      *st = RR_OK; /* a failed run: the trial is rejected */
      return 0;
    }
    int nr = 0;
    const double worst = rr__plan_violation(q->m, q->c, q->gl, q->gu, q->rows, q->rr, &nr, NULL);
    if (!isfinite(worst)) return 0; /* a row not finite */
    if (worst <= tol) return 1;
    if (it == RESTORE_STEPS || worst > 0.5 * before) return 0;
    before = worst;
    double trace = 0; /* A = J_R J_R^T over the free columns, factored into SL */
    for (int a = 0; a < nr; a++)
      for (int b = 0; b <= a; b++) {
        const double *ja = q->J + (size_t)q->rows[a] * n, *jb = q->J + (size_t)q->rows[b] * n;
        double v = 0;
        for (int c = 0; c < nf; c++) v += ja[ix[c]] * jb[ix[c]];
        q->S[a * nr + b] = q->S[b * nr + a] = v;
        if (a == b) trace += v;
      }
    for (int a = 0; a < nr; a++) q->S[a * nr + a] += 1e-12 * (trace > 0 ? trace / nr : 1.0);
    if (rru_cholesky(nr, q->S, q->SL) != 0) return 0;
    rru_cholesky_solve(nr, q->SL, q->rr);
    for (int c = 0; c < nf; c++) {
      const int j = ix[c];
      double du = 0;
      for (int a = 0; a < nr; a++) du -= q->J[(size_t)q->rows[a] * n + j] * q->rr[a];
      zt[j] = fmin(fmax(zt[j] + q->D[j] * du, q->zl[j]), q->zu[j]);
    }
  }
}

rr_Status rr__plan_descend(rr_Shooting *sh, double tol, int maxit, const rr__DescentReport *rep, double *z,
                           rr__DescentOutcome *out) {
  memset(out, 0, sizeof *out);
  Desc q;
  if (desc_alloc(&q, sh) != 0) return RR_ERR_MEMORY;
  const int n = q.n;
  const double t0 = rr__plan_wall();
  double f = 0;
  rr_Status st = evaluate(&q, sh, z, &f, q.g, q.J);
  out->f0 = out->f = f;
  if (st != RR_OK) {
    if (st != RR_ERR_INTERRUPTED && st != RR_ERR_MEMORY)
      snprintf(out->why, sizeof out->why, "the start's sensitivity run failed: %.200s", rr_shooting_error(sh));
    goto done;
  }
  memcpy(q.zb, z, (size_t)n * sizeof(double)); /* the iterate of the lowest objective */
  int na = active_rows(&q, tol);
  residuals(&q, na, q.res);
  double radius = RADIUS0;
  int scaled = 0; /* B's first scale set (beta I, then the first step's curvature) */
  memset(q.B, 0, (size_t)n * n * sizeof(double));
  for (int j = 0; j < n; j++) q.B[(size_t)j * n + j] = 1.0;
  for (;;) {
    int nf = step(&q, z, na);
    if (nf < 0) {
      snprintf(out->why, sizeof out->why, "the step's system could not be factored");
      break;
    }
    if (nf <= na) {
      out->converged = 1;
      snprintf(out->why, sizeof out->why, "no direction along the constraints is free");
      break;
    }
    /* its size, and the share of it that reaches the nearest bound it crosses */
    double size = 0, reach = 1.0;
    for (int j = 0; j < n; j++) {
      size = fmax(size, fabs(q.d[j]));
      const double to = q.d[j] < 0 ? q.zl[j] - z[j] : q.d[j] > 0 ? q.zu[j] - z[j] : 0.0;
      if (q.D[j] > 0 && q.d[j] != 0 && fabs(q.d[j] * q.D[j]) > fabs(to)) reach = fmin(reach, to / (q.d[j] * q.D[j]));
    }
    if (!scaled) { /* beta I: the first step about RADIUS0 long, computed again */
      const double beta = size / RADIUS0;
      if (!(beta > 0) || !isfinite(beta)) {
        out->converged = 1;
        snprintf(out->why, sizeof out->why, "the projected gradient is zero");
        break;
      }
      for (int j = 0; j < n; j++) q.B[(size_t)j * n + j] = beta;
      scaled = 1;
      continue;
    }
    /* the merit f + lam^T res (the Lagrangian: its first-order change with
     * the residuals left by the restorations is nil) and the QP's predicted
     * decrease of it for the step alpha d: -(alpha g^T d + alpha^2 d^T B d / 2)
     * + alpha lam^T res (the residuals cut by alpha) */
    const double lr = dot(na, q.lam, q.res), phi = f + lr;
    for (int i = 0; i < n; i++) q.Bs[i] = dot(n, q.B + (size_t)i * n, q.d);
    const double gd = dot(n, q.g, q.d), dBd = dot(n, q.d, q.Bs);
    const double pred = -(gd + 0.5 * dBd) + lr;
    if (!(pred > DESC_TOL * fabs(f))) {
      out->converged = 1;
      snprintf(out->why, sizeof out->why, "the predicted decrease %.3g is under %g of the objective", pred,
               DESC_TOL);
      break;
    }
    if (out->iterations == maxit) {
      snprintf(out->why, sizeof out->why, "%d steps (the cap), the predicted decrease still %.3g", maxit, pred);
      break;
    }
    /* the step cut to the radius, and to the first bound it crosses (held
     * there by the next step when that would leave it) */
    const int cut = size > radius;
    double alpha = fmin(cut ? radius / size : 1.0, reach), ft = f;
    int kept = 0, h = 0;
    for (;;) {
      for (int j = 0; j < n; j++) q.zt[j] = fmin(fmax(z[j] + alpha * q.d[j] * q.D[j], q.zl[j]), q.zu[j]);
      int on = restore(&q, sh, tol, nf, q.zt, &st);
      if (on < 0) break;
      if (!on) { /* the chord is not enough where the constraints curve: Newton steps */
        rr__NewtonOutcome nw;
        for (int j = 0; j < n; j++) q.zt[j] = fmin(fmax(z[j] + alpha * q.d[j] * q.D[j], q.zl[j]), q.zu[j]);
        st = rr__plan_newton(sh, tol, NEWTON_STEPS, q.zt, &nw);
        if (st != RR_OK) break;
        on = nw.converged;
      }
      /* the merit test twice: on the plain run that restored the trial (or
       * the Newton steps' last run), then on the trial's sensitivity run,
       * which z's values came from too; a failed run rejects the trial */
      const double predt = -(alpha * gd + 0.5 * alpha * alpha * dBd) + alpha * lr;
      for (int pass = 0; on && pass < 2 && st == RR_OK; pass++) {
        st = pass ? evaluate(&q, sh, q.zt, &ft, q.gn, q.Jn) : rr_shooting_constraints(sh, q.zt, q.c);
        if (st == RR_OK && pass == 0) st = rr_shooting_objective(sh, q.zt, &ft);
        if (st == RR_OK) residuals(&q, na, q.rest); /* the same rows at the trial */
        kept = st == RR_OK && isfinite(ft) && predt > 0 && ft + dot(na, q.lam, q.rest) <= phi - ARMIJO * predt;
        if (!kept) break;
      }
      if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) break;
      if (st != RR_OK) kept = 0;
      st = RR_OK;
      if (kept || h == HALVINGS) break;
      h++;
      alpha *= 0.5;
    }
    if (st != RR_OK) break;
    if (!kept) {
      snprintf(out->why, sizeof out->why,
               "no step along the constraints lowered the objective (%d halvings)", HALVINGS);
      break;
    }
    out->iterations++;
    /* the radius: twice after a step it cut that was kept whole, the step
     * kept after halvings of a step it cut (not of one cut at a bound) */
    const int by_radius = cut && radius / size <= reach;
    radius = h == 0 && cut ? fmin(RADIUS_MAX, 2 * radius) : h > 0 && by_radius ? alpha * size : radius;
    /* the model, from the Lagrangian's gradient at both points with the new
     * point's least-squares multipliers (the QP with the identity) */
    for (int j = 0; j < n; j++) q.s[j] = q.D[j] > 0 ? (q.zt[j] - z[j]) / q.D[j] : 0.0;
    na = active_rows(&q, tol); /* q.c: the rows at the trial */
    residuals(&q, na, q.res);
    const int nfm = free_vars(&q);
    if (nfm > na && qp_solve(&q, q.I, q.Jn, NULL, q.gn, nfm, na) == 0) {
      lagrangian_gradient(&q, q.Jn, q.gn, na, q.y);
      lagrangian_gradient(&q, q.J, q.g, na, q.Bs);
      for (int j = 0; j < n; j++) q.y[j] -= q.Bs[j];
      const double sy = dot(n, q.s, q.y);
      if (out->iterations == 1 && sy > 0) { /* the first curvature seen replaces beta */
        const double gamma = dot(n, q.y, q.y) / sy;
        for (int j = 0; j < n; j++) q.B[(size_t)j * n + j] = gamma;
      }
      bfgs(&q);
    }
    memcpy(z, q.zt, (size_t)n * sizeof(double));
    memcpy(q.g, q.gn, (size_t)n * sizeof(double));
    memcpy(q.J, q.Jn, (size_t)q.m * n * sizeof(double));
    f = ft;
    if (f < out->f) {
      out->f = f;
      memcpy(q.zb, z, (size_t)n * sizeof(double));
    }
    if (rep && rep->cb) {
      double worst = 0;
      for (int r = 0; r < na; r++) worst = fmax(worst, fabs(q.res[r]));
      const rr_PlanProgress pr = {rep->start, rep->starts, out->iterations, f, worst,
                                  rr__plan_wall() - t0};
      if (rep->cb(&pr, rep->user)) {
        snprintf(out->why, sizeof out->why, "stopped by the progress callback after %d steps", out->iterations);
        break;
      }
    }
  }
  memcpy(z, q.zb, (size_t)n * sizeof(double));
done:
  desc_free(&q);
  return st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY ? st : RR_OK;
}

int rr__plan_descend_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_Shooting *sh,
                           double *z, double tol, const rr__DescentReport *rep,
                           const volatile sig_atomic_t *interrupt, rr_PlanResult *r, rr_Status *st) {
  rr__DescentOutcome ds;
  *st = rr__plan_descend(sh, tol, RR_PLAN_DESCENT_STEPS, rep, z, &ds);
  if (*st != RR_OK) return 0;
  int nn;
  rr_shooting_decode(sh, z, r->params, r->times, r->phases, &nn, &r->horizon);
  r->mode = opt->mode;
  r->phase0 = prob->phase0;
  snprintf(r->solver, sizeof r->solver, "ipopt");
  r->solver_code = 0;
  snprintf(r->solver_status, sizeof r->solver_status, ds.converged ? "Descent_Converged" : "Descent_Stopped");
  r->iterations = ds.iterations;
  if (!rr__plan_verified(prob, opt, r, interrupt, "descended gait", NULL, NULL, 0, st)) return 0;
  r->solver_objective = ds.f;
  if (!rr__history_push(r, ds.iterations, ds.f, 0.0)) {
    *st = RR_ERR_MEMORY;
    return 0;
  }
  if (!rr__plan_within(prob, r) || rr__plan_torque_exceeded(opt, r)) {
    r->status = RR_PLAN_NOT_REACHED;
    snprintf(r->message, sizeof r->message,
             "the gait descended along the constraints verified %.3g m and %.3g rad off%s", r->err_position,
             r->err_heading, rr__plan_torque_exceeded(opt, r) ? ", over the torque limit" : "");
    return 0;
  }
  r->status = RR_PLAN_REACHED;
  snprintf(r->message, sizeof r->message,
           "verified within the tolerance: minimized along the constraints from a reached gait by %d "
           "descent step%s, the objective %.4g to %.4g (%s)",
           ds.iterations, ds.iterations == 1 ? "" : "s", ds.f0, ds.f, ds.why);
  return 1;
}
