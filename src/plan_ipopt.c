/* plan_ipopt.c: the planner on Ipopt: each start's guess, transcription
 * (shooting.h) and solve (solve_ipopt.c), the derivative check, and the
 * verdict on the verified gait; the starts in worker processes
 * (plan_starts.c) when there are several. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_guess.h"
#include "plan_history.h"
#include "plan_impl.h"
#include "schedule_impl.h"
#include "plan_descent.h"
#include "plan_newton.h"
#include "shooting.h"
#include "solve_ipopt.h"

/* --- the derivative check ---------------------------------------------------------------- */

/* Values of the constraints (rows 0..m-1) and the objective (row m) at z. */
static rr_Status all_values(rr_Shooting *sh, const double *z, double *out) {
  rr_Status st = rr_shooting_constraints(sh, z, out);
  if (st == RR_OK) st = rr_shooting_objective(sh, z, out + rr_shooting_ncon(sh));
  return st;
}

/* Column j of the derivative of all_values by Richardson-extrapolated central
 * differences, (4 D_h - D_2h) / 3: truncation O(h^4), so h = 1e-5 can be
 * large against the integration noise (about 1e-11 / h at rtol 1e-12). */
static rr_Status fd_column(rr_Shooting *sh, const double *z0, int j, double *z, double *a,
                           double *b, double *col) {
  const int n = rr_shooting_nvar(sh), m1 = rr_shooting_ncon(sh) + 1;
  const double h = 1e-5 * fmax(1.0, fabs(z0[j]));
  rr_Status st = RR_OK;
  for (int level = 1; level <= 2 && st == RR_OK; level++) {
    memcpy(z, z0, (size_t)n * sizeof(double));
    z[j] = z0[j] + level * h;
    st = all_values(sh, z, a);
    z[j] = z0[j] - level * h;
    if (st == RR_OK) st = all_values(sh, z, b);
    for (int i = 0; i < m1 && st == RR_OK; i++) {
      double d = (a[i] - b[i]) / (2 * level * h);
      col[i] = level == 1 ? d : (4 * col[i] - d) / 3;
    }
  }
  return st;
}

/* The largest error of the analytic constraint Jacobian and objective
 * gradient against differences, relative to the largest entry of its row. */
static rr_Status jacobian_check(rr_Shooting *sh, const double *z0, double *worst, char *err,
                                size_t errlen) {
  const int n = rr_shooting_nvar(sh), m = rr_shooting_ncon(sh), nnz = rr_shooting_nnz(sh);
  const int m1 = m + 1;
  int *row = malloc((size_t)(2 * nnz) * sizeof(int)), *col = row ? row + nnz : NULL;
  double *J = malloc((size_t)nnz * sizeof(double)), *z = malloc((size_t)n * sizeof(double));
  double *work = malloc((size_t)(3 * m1) * sizeof(double));
  double *dense = calloc((size_t)n * (size_t)m1, sizeof(double));
  double *fd = calloc((size_t)n * (size_t)m1, sizeof(double));
  double *rowmax = calloc((size_t)m1, sizeof(double));
  rr_Status st = (row && J && z && work && dense && fd && rowmax) ? RR_OK : RR_ERR_MEMORY;
  *worst = 0;
  if (st == RR_OK) {
    rr_shooting_jacobian_structure(sh, row, col);
    st = rr_shooting_jacobian(sh, z0, J);
  }
  for (int k = 0; k < nnz && st == RR_OK; k++) dense[(size_t)row[k] * n + col[k]] += J[k];
  if (st == RR_OK) st = rr_shooting_gradient(sh, z0, dense + (size_t)m * n);
  for (int j = 0; j < n && st == RR_OK; j++) {
    st = fd_column(sh, z0, j, z, work, work + m1, work + 2 * m1);
    for (int i = 0; i < m1 && st == RR_OK; i++) {
      double v = work[2 * m1 + i];
      fd[(size_t)i * n + j] = v;
      rowmax[i] = fmax(rowmax[i], fmax(fabs(v), fabs(dense[(size_t)i * n + j])));
    }
  }
  for (int i = 0; i < m1 && st == RR_OK; i++)
    for (int j = 0; j < n; j++) {
      double e = fabs(fd[(size_t)i * n + j] - dense[(size_t)i * n + j]) / (rowmax[i] + 1e-12);
      if (e > *worst) *worst = e;
    }
  if (st != RR_OK) snprintf(err, errlen, "derivative check: %s", rr_shooting_error(sh));
  free(row);
  free(J);
  free(z);
  free(work);
  free(dense);
  free(fd);
  free(rowmax);
  return st;
}

/* --- one start with Ipopt ---------------------------------------------------------------------- */

/* How a start from its own guess begins (the landing pass of rr__plan_ipopt):
 * as usual; with its Gauss-Newton correction alone, no Ipopt after it when it
 * does not land; without the plain correction, which already failed; or as
 * usual but as the reach of rr__plan_reach_fallback, whose own guess walks
 * the path of targets, not Levenberg-Marquardt (measured on problems/bench:
 * the polish from Levenberg-Marquardt's gait found 2 and 1.5 times the
 * effort, on the soft and the undamped turns, the two problems where the
 * fallback runs); or as the polish of the reached gait its warm start is:
 * by the descent along the constraints (plan_descent.c) where plan.polish
 * is descent and it applies, else by Ipopt. */
enum { LAND_USUAL, LAND_ONLY, LAND_TRIED, LAND_FALLBACK, LAND_POLISH };

/* land: LAND_*; under LAND_ONLY a failed path of targets leaves its last
 * stage's gait in *keep (*kept = 1), and under LAND_TRIED Ipopt starts from
 * from (that gait, or NULL for the guess itself) */
static rr_Status ipopt_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             const rr__PlanGuesses *guesses, int land, rr_GaitParams *keep,
                             int *kept, const rr_GaitParams *from, rr_Shooting *sh, int k,
                             int starts, rr_PlanCallback cb, void *user,
                             const volatile sig_atomic_t *interrupt, int stall, rr_PlanResult *r,
                             char *err, size_t errlen) {
  const int n = rr_shooting_nvar(sh);
  double *z = malloc((size_t)n * sizeof(double));
  rr_GaitParams guess;
  const rr_GaitParams *params = &guess;
  int nnodes = 1;
  double T = opt->horizon;
  int K = rr__schedule_nodes(opt);
  if (!z || !rr__plan_result_alloc(r, K)) {
    free(z);
    return RR_ERR_MEMORY;
  }
  const char *source = "warm";
  if (k == 0 && prob->warm_params) {
    params = prob->warm_params;
    nnodes = prob->warm_nnodes;
    if (prob->warm_horizon > 0 && opt->objective == RR_OBJECTIVE_TIME) T = prob->warm_horizon;
  } else {
    rr__plan_guess_start(guesses, prob, opt, k, &guess, &source);
  }
  snprintf(r->guess, sizeof r->guess, "%s", source);
  r->guess_gait = params[0];
  const int own = !(k == 0 && prob->warm_params); /* the start's own guess, not a warm one */
  const int polish = land == LAND_POLISH && !own;
  if (!own) land = LAND_USUAL;
  /* the guess's path of targets failed in the landing pass: on from its last stage */
  if (from && land == LAND_TRIED) guess = *from;
  rr_Status st = rr_shooting_guess(sh, params, nnodes, T, z);
  r->start = k;
  if (st != RR_OK) {
    r->status = RR_PLAN_FAILED;
    snprintf(r->message, sizeof r->message, "start %d: %s", k, rr_shooting_error(sh));
    free(z);
    return st == RR_ERR_INTERRUPTED ? st : RR_OK;
  }
  if (opt->derivative_check && k == 0 && land != LAND_ONLY) {
    /* differences of adaptive integrations carry their global error over 2h:
     * at rtol 1e-12 (errors ~1e-11) and h = 1e-5 that noise is ~1e-6, while
     * the truncation error (h^2/6 times the third derivative) stays ~1e-10 */
    st = rr_shooting_set_accuracy(sh, 1e-12, 1e-14, 1);
    if (st == RR_OK) st = jacobian_check(sh, z, &r->jacobian_check, err, errlen);
    if (st == RR_OK) st = rr_shooting_set_accuracy(sh, opt->rtol, opt->atol, opt->sens_errcon);
    if (st != RR_OK) {
      free(z);
      return st;
    }
  }
  /* the constraints to a tenth of the target's tolerance, or 1e-4 */
  double viol = 0.1 * prob->target.tol_position;
  if (!isnan(prob->target.pose[2])) viol = fmin(viol, 0.1 * prob->target.tol_heading);
  /* the polish of a reached gait along the constraints: over the gait
   * alone (no node states, a fixed horizon), with sensitivities (the
   * descent's restorations are Gauss-Newton steps on them) */
  if (polish && opt->polish == RR_POLISH_DESCENT && rr_shooting_nvar(sh) == rr_shooting_ngait(sh) &&
      !rr_shooting_differences(sh) && opt->objective != RR_OBJECTIVE_NONE &&
      opt->objective != RR_OBJECTIVE_TIME) {
    const rr__DescentReport rep = {cb, user, k, starts};
    if (!rr__plan_descend_start(prob, opt, sh, z, fmin(viol, 1e-4), &rep, interrupt, r, &st) && st == RR_OK &&
        r->status != RR_PLAN_NOT_REACHED) {
      r->status = RR_PLAN_NOT_REACHED; /* the verification's message, and what failed */
      const size_t at = strlen(r->message);
      snprintf(r->message + at, sizeof r->message - at, "%sthe descent along the constraints failed",
               at ? "; " : "");
    }
    free(z);
    return st;
  }
  /* a warm start, or any first start without an objective: Gauss-Newton
   * onto the constraints first (plan_newton.c) */
  char newton[300] = "";
  /* a simulated guess of the map in the reach phase, ending more than a body
   * length from the target: along a path of targets from where it ends
   * (plan_homotopy.c), and Ipopt from as far as that got; a nearer one gets
   * the plain correction below, which the path's first stage would repeat.
   * The problem's own guess in a plan without an objective and without the
   * map (a near target) goes along the path as well: its first stage is the
   * plain correction, so where that lands nothing changes */
  const int map_path = rr__plan_reach_first_applies(guesses, prob, k) && guesses->gap[k] > guesses->length;
  const int own_path = k == 0 && own && !(guesses && guesses->used_map);
  const int path = land != LAND_TRIED && opt->newton && opt->objective == RR_OBJECTIVE_NONE &&
                   (map_path || own_path);
  const int plain = !path && (land == LAND_ONLY ||
                              (k == 0 && opt->newton &&
                               (!own || (opt->objective == RR_OBJECTIVE_NONE && land != LAND_TRIED))));
  /* the own guess's path in single shooting (no node states) is
   * Levenberg-Marquardt instead (plan_newton.c; measured on problems/bench:
   * every reach the path or Ipopt made, in 0.17 to 1.18 of the RHS
   * evaluations); with node states, whose continuity rows it was not
   * measured on, the path as before */
  const int lm = path && own_path && !map_path && land != LAND_FALLBACK &&
                 rr_shooting_nvar(sh) == rr_shooting_ngait(sh);
  if (path || plain) {
    int steps = lm     ? RR_PLAN_LM_STEPS
                : path ? RR_PLAN_PATH_STEPS
                : prob->warm_params ? RR_PLAN_NEWTON_STEPS
                                    : RR_PLAN_REACH_STEPS;
    const double rho = guesses ? guesses->length / sqrt(12.0) : 0;
    /* Ipopt goes on from as far as a map guess's path got; from the problem's
     * own guess's path only when it got at least half the way (measured on
     * problems/bench: from 12% of the way the undamped turn ended infeasible,
     * from its guess it reaches) */
    const int keep_z = !path || lm ? RR_PLAN_KEEP_START : map_path ? RR_PLAN_KEEP_BEST : RR_PLAN_KEEP_HALFWAY;
    const int method = lm ? RR_PLAN_CORRECT_LM : path ? RR_PLAN_CORRECT_PATH : RR_PLAN_CORRECT_NEWTON;
    int landed = rr__plan_newton_start(prob, opt, sh, z, keep_z, steps, fmin(viol, 1e-4), method, rho,
                                       interrupt, r, &st, newton, sizeof newton);
    if (landed || st != RR_OK || land == LAND_ONLY) {
      if (!landed && st == RR_OK) {
        /* the landing pass: Ipopt comes later, if no other guess lands, from
         * as far as the path got (z holds its best stage) */
        if (path && keep) {
          int nn;
          double Tz;
          rr_shooting_decode(sh, z, r->params, r->times, r->phases, &nn, &Tz);
          if (nn == 1) {
            *keep = r->params[0];
            *kept = 1;
          }
        }
        r->status = RR_PLAN_NOT_REACHED;
        snprintf(r->message, sizeof r->message, "the Gauss-Newton correction did not land (%.300s)",
                 newton);
      }
      free(z);
      return st;
    }
  }
  rr_IpoptOutcome out;
  rr__History hist;
  if (!rr__history_init(&hist, k)) {
    free(z);
    return RR_ERR_MEMORY;
  }
  st = rr_solve_ipopt(sh, opt, fmin(viol, 1e-4), z, stall, cb, user, k, starts, interrupt, &hist,
                      &out, err, errlen);
  if (st == RR_OK && !rr__history_into(r, &hist)) st = RR_ERR_MEMORY;
  rr__history_free(&hist);
  if (st != RR_OK) {
    free(z);
    return st;
  }
  snprintf(r->solver, sizeof r->solver, "ipopt");
  r->solver_code = out.code;
  snprintf(r->solver_status, sizeof r->solver_status, "%s", out.status);
  r->iterations = out.iterations;
  r->solver_objective = out.objective;
  r->mode = opt->mode;
  r->phase0 = prob->phase0;
  int nn;
  rr_shooting_decode(sh, z, r->params, r->times, r->phases, &nn, &r->horizon);
  free(z);
  if (out.interrupted) return RR_ERR_INTERRUPTED;

  if (!rr__plan_verified(prob, opt, r, interrupt, "returned gait", NULL, NULL, 0, &st)) return st;
  int over = rr__plan_torque_exceeded(opt, r);
  if (rr__plan_within(prob, r) && !over) {
    r->status = RR_PLAN_REACHED;
    snprintf(r->message, sizeof r->message, "verified within the tolerance (Ipopt: %s)", out.status);
  } else if (over && rr__plan_within(prob, r)) {
    r->status = RR_PLAN_NOT_REACHED;
    /* more segments help where nodes can go, not in the start-up transient
     * of the initial state (the first 1% of the horizon) */
    int early = r->peak_torque_time < 0.01 * r->horizon;
    snprintf(r->message, sizeof r->message,
             "the verified pose is within the tolerance, but the torque limit %.4g N m holds only "
             "at the shooting nodes: between them |tau_%d| peaks at %.4g N m at t = %.4g s; %s "
             "(Ipopt: %s)",
             opt->torque_limit, r->peak_torque_joint, r->peak_torque, r->peak_torque_time,
             early ? "that is in the start-up transient of the initial state, which more "
                     "plan.segments do not reach"
                   : "more plan.segments put nodes there",
             out.status);
  } else {
    r->status = out.infeasible ? RR_PLAN_INFEASIBLE : RR_PLAN_NOT_REACHED;
    newton[0] = '\0'; /* the miss is the story */
    snprintf(r->message, sizeof r->message,
             "the verified pose misses the target by %.3g m and %.3g rad (Ipopt: %s%s%.300s)",
             r->err_position, r->err_heading, out.status, out.eval_error[0] ? "; last failed evaluation: " : "",
             out.eval_error);
    size_t at = strlen(r->message);
    if (over && at < sizeof r->message)
      snprintf(r->message + at, sizeof r->message - at,
               "; the torque limit %.4g N m, kept at the nodes, is exceeded between them: |tau_%d| "
               "peaks at %.4g N m at t = %.4g s",
               opt->torque_limit, r->peak_torque_joint, r->peak_torque, r->peak_torque_time);
  }
  size_t at = strlen(r->message);
  if (newton[0] && at < sizeof r->message)
    snprintf(r->message + at, sizeof r->message - at, "; the %s's %s correction "
             "did not land (%.200s), so Ipopt took over",
             prob->warm_params ? "warm start" : "initial guess", lm ? "Levenberg-Marquardt" : "Gauss-Newton",
             newton);
  return RR_OK;
}

typedef struct StartCtx {
  const rr_PlanProblem *prob;
  const rr_PlanOptions *opt;
  const volatile sig_atomic_t *interrupt;
  int threads;
  int starts;                     /* the most this plan may run (its progress's "of how many") */
  const rr__PlanGuesses *guesses; /* the global first guess (plan_guess.c) */
  int land_only;                  /* the landing pass runs */
  int fallback;                   /* rr__plan_reach_fallback runs */
  unsigned tried;                 /* bit k: guess k's correction failed in it */
  unsigned kept;                  /* bit k: and its path of targets got to from[k] */
  rr_GaitParams from[RR_GUESS_MAX];
} StartCtx;

/* one start's context with its progress callback (rr__PlanSolveFn's ctx) */
typedef struct SolveCtx {
  StartCtx *c;
  rr_PlanCallback cb;
  void *user;
} SolveCtx;

/* one start, with its own transcription: the unit a worker process runs */
/* one start from guess k of prob, with its own transcription */
static rr_Status solve_start(void *vctx, const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             int k, int how, rr_PlanResult *r) {
  const SolveCtx *sc = vctx;
  StartCtx *c = sc->c;
  char err[512] = "";
  r->jacobian_check = -1;
  rr_Shooting *sh = rr_shooting_create(prob, opt, c->threads, err, sizeof err);
  if (!sh) {
    snprintf(r->message, sizeof r->message, "%s", err[0] ? err : "out of memory");
    return RR_ERR_MEMORY;
  }
  rr_shooting_set_interrupt(sh, c->interrupt);
  const int mine = k < RR_GUESS_MAX;
  const int land = c->land_only                   ? LAND_ONLY
                   : mine && (c->tried >> k & 1u) ? LAND_TRIED
                   : c->fallback                  ? LAND_FALLBACK
                                                  : LAND_USUAL;
  int kept = 0;
  rr_GaitParams keep;
  const rr_GaitParams *from = land == LAND_TRIED && (c->kept >> k & 1u) ? &c->from[k] : NULL;
  rr_Status st = ipopt_start(prob, opt, c->guesses, how == RR_SOLVE_POLISH ? LAND_POLISH : land, &keep,
                             &kept, from, sh, k, c->starts, sc->cb, sc->user, c->interrupt,
                             how == RR_SOLVE_REACH ? RR_GUESS_REACH_STALL_FROM : 0, r, err, sizeof err);
  if (kept && c->land_only && mine) {
    c->from[k] = keep;
    c->kept |= 1u << k;
  }
  if (st != RR_OK && err[0]) snprintf(r->message, sizeof r->message, "%s", err);
  rr_ShootingWork w;
  rr_shooting_work(sh, &w);
  r->simulations += w.simulations;
  r->rhs_evaluations += w.rhs_evaluations;
  rr_shooting_destroy(sh);
  return st;
}

/* one start: the unit a worker process runs; from a map guess, reach
 * first, then minimize (plan_guess.c) */
static rr_Status run_start(void *vctx, int k, rr_PlanCallback cb, void *user, rr_PlanResult *r) {
  StartCtx *c = vctx;
  SolveCtx sc = {c, cb, user};
  rr_PlanProblem aimed = *c->prob;
  rr__plan_guess_aim(c->guesses, k, &aimed);
  if (rr__plan_reach_first_applies(c->guesses, &aimed, k))
    return rr__plan_reach_first(solve_start, &sc, &aimed, c->opt, k, c->interrupt, r);
  rr_Status st = solve_start(&sc, &aimed, c->opt, k, RR_SOLVE_FULL, r);
  /* a minimizing solve from the start's own guess that ended in a point of
   * local infeasibility: reach, then minimize (plan_guess.c); not after an
   * iteration limit or a stop, and not for a warm start, whose fallback is
   * this solve */
  if (st == RR_OK && c->opt->objective != RR_OBJECTIVE_NONE && !(k == 0 && aimed.warm_params) &&
      r->status == RR_PLAN_INFEASIBLE) {
    c->fallback = 1;
    st = rr__plan_reach_fallback(solve_start, &sc, &aimed, c->opt, k, c->interrupt, r);
    c->fallback = 0;
  }
  return st;
}

/* The landing pass, before Ipopt runs from any guess: each map guess, in
 * order, gets its Gauss-Newton correction alone (the path of targets for one
 * over a body length off, the plain correction for a nearer one; a few
 * simulations where it stalls), and the first that lands is polished
 * (rr__plan_polish) into *r, its index in *k; guesses lo to most - 1 (the
 * first round, or the second). Ipopt's capped iterations (20 then) from a
 * guess that does not land cost tens of
 * simulations: on r8-left-15s the first two guesses spent 290 there while
 * the third landed in 8 Gauss-Newton steps (results/BENCHMARKS.md). The
 * failed attempts' work goes to *sims and *rhs, and c->tried marks them so
 * their later starts skip the correction, from the last stage of a failed
 * path (c->from) as before the pass. *k = -1 when none landed. */
static rr_Status landing_pass(StartCtx *c, int lo, int most, rr_PlanCallback cb, void *user, int *k,
                              rr_PlanResult *r, double *sims, long *rhs) {
  SolveCtx sc = {c, cb, user};
  rr_PlanOptions reach = *c->opt;
  reach.objective = RR_OBJECTIVE_NONE;
  const rr__PlanGuesses *g = c->guesses;
  rr_Status st = RR_OK;
  *k = -1;
  c->land_only = 1;
  for (int j = lo; j < most && j < RR_GUESS_MAX && *k < 0 && st == RR_OK; j++) {
    if (!rr__plan_reach_first_applies(g, c->prob, j)) continue;
    rr_PlanProblem aimed = *c->prob;
    rr__plan_guess_aim(g, j, &aimed);
    rr_PlanResult a;
    rr__plan_result_blank(&a);
    st = solve_start(&sc, &aimed, &reach, j, RR_SOLVE_FULL, &a);
    if (st == RR_OK && a.status == RR_PLAN_REACHED) {
      *k = j;
      *r = a;
      c->land_only = 0;
      if (c->opt->objective != RR_OBJECTIVE_NONE)
        st = rr__plan_polish(solve_start, &sc, &aimed, c->opt, j, c->interrupt, r);
      return st;
    }
    if (st != RR_OK) {
      *r = a; /* its message says why */
      break;
    }
    c->tried |= 1u << j;
    *sims += a.simulations;
    *rhs += a.rhs_evaluations;
    rr_plan_result_free(&a);
  }
  c->land_only = 0;
  return st;
}

/* no start of the n so far ended in an error (an interrupt among them) */
static int all_ran(const rr_Status *sts, int n) {
  for (int k = 0; k < n; k++)
    if (sts[k] != RR_OK) return 0;
  return 1;
}

/* The map's further guesses lo to hi - 1, one start at a time, while none
 * has reached (*reached) and every start so far ran (sts); *ran follows. */
static void further_starts(StartCtx *c, int lo, int hi, rr_PlanCallback cb, void *user,
                           rr_PlanResult *res, rr_Status *sts, int *ran, int *reached) {
  for (int k = lo; k < hi && !*reached && all_ran(sts, k); k++) {
    sts[k] = run_start(c, k, cb, user, &res[k]);
    *ran = k + 1;
    *reached = sts[k] == RR_OK && res[k].status == RR_PLAN_REACHED;
  }
}

static rr_Status plan_from_guesses(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                   rr_PlanCallback cb, void *user,
                                   const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                                   char *err, size_t errlen) {
  double t0 = rr__plan_wall();
  rr_Status st = RR_OK;
  if (opt->torque_limit > 0 && rr_model_drive(prob->model) != RR_DRIVE_COMPLIANT) {
    snprintf(err, errlen, "plan.torque_limit: supported with drive.type compliant only");
    return RR_ERR_INPUT;
  }
  /* the starts: in worker processes when there are several and the cores
   * allow (MUMPS is not thread-safe), else one after another here */
  int cores = rr__plan_threads(opt);
  int workers = opt->starts > 1 && cores > 1 ? (opt->starts < cores ? opt->starts : cores) : 1;
  /* --- the global first guess (plan_guess.c): where the starts begin, or
   * the verdict that the target is beyond reach ----------------------------- */
  rr__PlanGuesses guesses;
  st = rr__plan_guesses(prob, opt, interrupt, &guesses, err, (int)errlen);
  if (st != RR_OK) return st;
  if (guesses.beyond_reach) {
    st = rr__plan_beyond_reach(prob, opt, &guesses, interrupt, out, err, (int)errlen);
    out->wall_time = rr__plan_wall() - t0;
    return st;
  }
  /* ---------------------------------------------------------------------------- */
  StartCtx ctx;
  memset(&ctx, 0, sizeof ctx);
  ctx.prob = prob;
  ctx.opt = opt;
  ctx.interrupt = interrupt;
  ctx.threads = workers > 1 ? 1 : cores;
  ctx.guesses = &guesses;
  /* the first round's starts, and both rounds' (plan_guess.c) */
  const int most = rr__plan_guess_fallbacks(&guesses, opt, RR_GUESS_TRIES);
  const int all = rr__plan_guess_fallbacks(&guesses, opt, RR_GUESS_TRIES_ALL);
  ctx.starts = all;
  rr_PlanResult *res = calloc((size_t)all, sizeof *res);
  rr_Status *sts = calloc((size_t)all, sizeof *sts);
  if (!res || !sts) {
    free(res);
    free(sts);
    return RR_ERR_MEMORY;
  }
  for (int k = 0; k < all; k++) rr__plan_result_blank(&res[k]);
  int ran = opt->starts, first = -1, settled = 0;
  double land_sims = 0;
  long land_rhs = 0;
  /* with plan.starts 1 only: more starts are all run, wherever they run */
  const int land = opt->starts == 1 && opt->newton && guesses.used_map;
  if (land) {
    sts[0] = landing_pass(&ctx, 0, most, cb, user, &first, &res[0], &land_sims, &land_rhs);
    settled = sts[0] != RR_OK || first >= 0; /* landed (res[0] is guess first's plan), or stopped */
  }
  if (settled) {
    ran = 1;
  } else if (workers > 1) {
    /* each slot holds its start's status and message, a start not run too */
    (void)rr__plan_starts_parallel(opt->starts, workers, run_start, &ctx, cb, user, interrupt, res,
                                   sts);
  } else {
    for (int k = 0; k < opt->starts; k++) {
      sts[k] = run_start(&ctx, k, cb, user, &res[k]);
      if (sts[k] != RR_OK) {
        ran = k + 1;
        break;
      }
    }
  }
  /* the map's further guesses, one at a time, while none has reached */
  int reached = 0;
  for (int k = 0; k < ran; k++) reached |= sts[k] == RR_OK && res[k].status == RR_PLAN_REACHED;
  if (!settled) further_starts(&ctx, ran, most, cb, user, res, sts, &ran, &reached);
  /* the second round, when the first reached nothing: the map's other
   * guesses, their landing pass, then their starts one at a time. A plan
   * the first round reaches is as it was; only misses pay for it */
  if (!settled && !reached && ran == most && all > most && all_ran(sts, ran)) {
    if (land) {
      int second = -1;
      sts[ran] = landing_pass(&ctx, most, all, cb, user, &second, &res[ran], &land_sims, &land_rhs);
      if (sts[ran] != RR_OK || second >= 0) {
        first = second;
        settled = 1;
        ran++;
      }
    }
    if (!settled) further_starts(&ctx, most, all, cb, user, res, sts, &ran, &reached);
  }
  /* the best verified result; the work of every start counts */
  int best = -1;
  double sims = 0, jc = -1;
  long rhs = 0;
  for (int k = 0; k < ran; k++) {
    sims += res[k].simulations;
    rhs += res[k].rhs_evaluations;
    if (res[k].jacobian_check > jc) jc = res[k].jacobian_check;
    if (sts[k] != RR_OK) {
      if (st == RR_OK) {
        st = sts[k];
        snprintf(err, errlen, "%s", res[k].message);
      }
      continue;
    }
    if (best < 0 || rr__plan_better(&res[k], &res[best])) best = k;
  }
  /* every start's history, in start order, not just the winner's */
  rr_PlanIterate *history = NULL;
  int nhistory = 0;
  if (best >= 0 && !rr__history_gather(res, ran, &history, &nhistory) && st == RR_OK) {
    st = RR_ERR_MEMORY;
    snprintf(err, errlen, "out of memory");
  }
  if (best >= 0) {
    rr__plan_take(out, &res[best]);
    free(out->history);
    out->history = history;
    out->nhistory = nhistory;
  }
  for (int k = 0; k < all; k++) rr_plan_result_free(&res[k]);
  free(res);
  free(sts);
  if (best < 0) return st != RR_OK ? st : RR_ERR_SOLVER;
  if (st == RR_ERR_INPUT) return st;
  out->jacobian_check = jc;
  out->starts = first >= 0 ? first + 1 : ran;
  out->simulations = sims + guesses.simulations + land_sims;
  rr__plan_guess_report(&guesses, prob, opt, out);
  out->rhs_evaluations = rhs + guesses.rhs_evaluations + land_rhs;
  out->wall_time = rr__plan_wall() - t0;
  return st;
}

/* A plan from a motion library's map (out) that reached nothing, followed
 * by the plan from the grid's map (the library's motion is steady motion,
 * not what the first cycles do): the better of the two, with the work,
 * starts and history of both, the second's starts numbered on. */
static rr_Status grid_after_library(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                    rr_PlanCallback cb, void *user,
                                    const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                                    char *err, size_t errlen) {
  rr_PlanProblem grid = *prob;
  grid.map_motions = NULL;
  grid.nmap_motions = 0;
  rr_PlanResult second;
  rr__plan_result_blank(&second);
  rr_Status st = plan_from_guesses(&grid, opt, cb, user, interrupt, &second, err, errlen);
  if (!second.params) {
    rr_plan_result_free(&second); /* the library's result stands */
    return st;
  }
  /* the work of both, whichever result stands */
  const double sims = out->simulations + second.simulations;
  const double map_sims = out->map_simulations + second.map_simulations;
  const long rhs = out->rhs_evaluations + second.rhs_evaluations;
  const double wall = out->wall_time + second.wall_time;
  if (second.starts == 0) {
    /* the simulated map's verdict: beyond reach (no start ran); the
     * library's result stands, with the verdict */
    out->simulations = sims;
    out->map_simulations = map_sims;
    out->rhs_evaluations = rhs;
    out->wall_time = wall;
    snprintf(out->map_note, sizeof out->map_note,
             "no start from the motion library's map (starts 1 to %d) reached the target, and "
             "the gait-cycle map simulated after them puts it beyond reach",
             out->starts);
    rr_plan_result_free(&second);
    return st;
  }
  const double jc = fmax(out->jacobian_check, second.jacobian_check);
  const int first = out->starts, starts = out->starts + second.starts;
  for (int i = 0; i < second.nhistory; i++) second.history[i].start += out->starts;
  second.start += out->starts;
  if (!rr__history_append(out, &second)) {
    rr_plan_result_free(&second);
    snprintf(err, errlen, "out of memory");
    return RR_ERR_MEMORY;
  }
  const int won = rr__plan_better(&second, out);
  if (won) {
    rr_PlanIterate *h = out->history;
    const int nh = out->nhistory;
    out->history = NULL;
    out->nhistory = 0;
    rr__plan_take(out, &second);
    out->history = h;
    out->nhistory = nh;
  }
  rr_plan_result_free(&second);
  out->simulations = sims;
  out->map_simulations = map_sims;
  out->rhs_evaluations = rhs;
  out->wall_time = wall;
  out->jacobian_check = jc;
  out->starts = starts;
  snprintf(out->map, sizeof out->map, "%s", won ? "grid" : "library");
  snprintf(out->map_note, sizeof out->map_note,
           "no start from the motion library's map (starts 1 to %d) reached the target: the "
           "gait-cycle map was simulated and its guesses tried after them (starts %d to %d)",
           first, first + 1, starts);
  return st; /* an interrupt stops the fallback: what it had done is kept */
}

rr_Status rr__plan_ipopt(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                         void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                         char *err, size_t errlen) {
  rr_Status st = plan_from_guesses(prob, opt, cb, user, interrupt, out, err, errlen);
  if (st == RR_OK && out->status != RR_PLAN_REACHED && !strcmp(out->map, "library"))
    st = grid_after_library(prob, opt, cb, user, interrupt, out, err, errlen);
  return st;
}
