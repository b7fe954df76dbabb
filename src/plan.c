/* plan.c: planning end to end: initial guesses, the solver, and the honest
 * verification of what it returns. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "plan_guess.h"
#include "plan_impl.h"
#include "rootless/dynamics.h"
#include "rr_math.h"
#include "shooting.h"
#include "solve_ipopt.h"
#include "solve_nlopt.h"

rr_PlanOptions rr_default_plan_options(void) {
  rr_PlanOptions o;
  memset(&o, 0, sizeof o);
  o.horizon = 10.0;
  o.horizon_bounds[0] = 1.0;
  o.horizon_bounds[1] = 30.0;
  o.segments = RR_PLAN_SEGMENTS_AUTO;
  o.mode = RR_PLAN_CONSTANT;
  o.objective = RR_OBJECTIVE_EFFORT;
  o.terminal = RR_TERMINAL_EQUALITY;
  const double b[4][2] = {{0.0, 1.0}, {0.5, 12.0}, {-RR_PI, RR_PI}, {-0.5, 0.5}};
  memcpy(o.bounds, b, sizeof b);
  o.joint_limit = 1.2;
  o.torque_limit = 0.0;
  o.starts = 1;
  o.derivative_check = 0;
  o.rtol = 1e-7;
  o.atol = 1e-9;
  o.verify_rtol = 1e-10;
  o.verify_atol = 1e-12;
  o.sens_errcon = 0;
  o.energy_smoothing = 1e-2;
  o.threads = 0;
  snprintf(o.solver, sizeof o.solver, "ipopt");
  o.nlopt.maxeval = 2000;
  o.nlopt.xtol_rel = 1e-8;
  o.nlopt.ftol_abs = 1e-12;
  o.nlopt.maxtime = 0.0;
  o.nlopt.weight_heading = 0.01;
  o.nlopt.weight_objective = 0.0;
  o.nlopt.seed = 1;
  return o;
}

int rr_plan_auto_segments(const rr_PlanOptions *o) {
  /* a schedule's nodes and the torque limit's checks sit on the segment
   * boundaries: as many as before auto was the default */
  if (o->mode == RR_PLAN_SCHEDULE || o->torque_limit > 0) return RR_PLAN_AUTO_SCHEDULE_SEGMENTS;
  double T = o->objective == RR_OBJECTIVE_TIME ? o->horizon_bounds[1] : o->horizon;
  if (!(T > RR_PLAN_AUTO_SINGLE_HORIZON)) return 1;
  double S = ceil(T / RR_PLAN_AUTO_SINGLE_HORIZON);
  return S < 1000 ? (int)S : 1000;
}

rr_Target rr_default_target(void) {
  rr_Target t;
  t.pose[0] = t.pose[1] = t.pose[2] = NAN;
  t.point = RR_TARGET_HEAD;
  t.tol_position = 1e-3;
  t.tol_heading = 1e-2;
  return t;
}

#define FAIL(...)                                              \
  do {                                                         \
    if (err && errlen > 0) snprintf(err, (size_t)errlen, __VA_ARGS__); \
    return RR_ERR_INPUT;                                       \
  } while (0)

rr_Status rr_plan_options_check(const rr_PlanOptions *o, const rr_Target *t, char *err,
                                int errlen) {
  static const char *names[4] = {"amplitude", "frequency", "phase_lag", "offset"};
  static const char *comp[3] = {"x", "y", "phi"};
  if (!(o->horizon > 0) || !isfinite(o->horizon)) FAIL("plan.horizon: must be a finite time > 0 s");
  if (o->segments < 0 || o->segments > 1000) FAIL("plan.segments: must be auto or in [1, 1000]");
  const int S = o->segments == RR_PLAN_SEGMENTS_AUTO ? rr_plan_auto_segments(o) : o->segments;
  if (o->nodes != 0 && (o->mode != RR_PLAN_SCHEDULE || S != 1) && o->nodes != S + 1)
    FAIL("plan.nodes: a schedule has plan.segments + 1 nodes unless plan.segments is 1");
  if (o->nodes < 0 || o->nodes == 1 || o->nodes > 1000) FAIL("plan.nodes: must be 0 (automatic) or in [2, 1000]");
  for (int k = 0; k < 4; k++)
    if (!(o->bounds[k][0] <= o->bounds[k][1]) || !isfinite(o->bounds[k][0]) ||
        !isfinite(o->bounds[k][1]))
      FAIL("plan.bounds.%s: need finite lo <= hi, got [%g, %g]", names[k], o->bounds[k][0],
           o->bounds[k][1]);
  if (o->bounds[0][0] < 0)
    FAIL("plan.bounds.amplitude: must be >= 0 (a negative amplitude is a phase shift of pi), "
         "got %g", o->bounds[0][0]);
  if (!(o->joint_limit > 0)) FAIL("plan.joint_limit: must be > 0 rad");
  if (!(o->energy_smoothing > 0) || !isfinite(o->energy_smoothing))
    FAIL("plan.energy_smoothing: must be a finite power > 0 W");
  if (o->objective == RR_OBJECTIVE_TIME) {
    if (o->mode != RR_PLAN_CONSTANT) FAIL("plan.objective: time needs plan.mode constant");
    if (!(o->horizon_bounds[0] > 0) || !(o->horizon_bounds[0] <= o->horizon_bounds[1]))
      FAIL("plan.horizon_bounds: need 0 < lo <= hi, got [%g, %g]", o->horizon_bounds[0],
           o->horizon_bounds[1]);
  }
  if (o->starts < 1 || o->starts > 256) FAIL("plan.starts: must be in [1, 256]");
  if (o->guess < RR_GUESS_AUTO || o->guess > RR_GUESS_PROBLEM) FAIL("plan.guess: must be auto, map or problem");
  if (!(o->rtol >= RR_RTOL_MIN && o->rtol <= RR_RTOL_MAX))
    FAIL("plan.rtol: must be in [%g, %g], got %.15g", RR_RTOL_MIN, RR_RTOL_MAX, o->rtol);
  if (!(o->atol >= RR_ATOL_MIN && o->atol <= RR_ATOL_MAX))
    FAIL("plan.atol: must be in [%g, %g], got %.15g", RR_ATOL_MIN, RR_ATOL_MAX, o->atol);
  if (!(o->verify_rtol >= RR_RTOL_MIN && o->verify_rtol <= RR_RTOL_MAX))
    FAIL("plan.verify_rtol: must be in [%g, %g], got %.15g", RR_RTOL_MIN, RR_RTOL_MAX,
         o->verify_rtol);
  if (!(o->verify_atol >= RR_ATOL_MIN && o->verify_atol <= RR_ATOL_MAX))
    FAIL("plan.verify_atol: must be in [%g, %g], got %.15g", RR_ATOL_MIN, RR_ATOL_MAX,
         o->verify_atol);
  if (strcmp(o->solver, "ipopt") != 0 &&
      (strncmp(o->solver, "nlopt:", 6) != 0 || !rr__nlopt_known(o->solver + 6)))
    FAIL("plan.solver: unknown solver '%s' (ipopt, or nlopt:ALG with ALG one of %s)", o->solver,
         rr__nlopt_names());
  if (!t) return RR_OK;
  int constrained = 0;
  for (int a = 0; a < 3; a++) {
    if (isnan(t->pose[a])) continue;
    constrained++;
    if (!isfinite(t->pose[a])) FAIL("target.pose: %s is not a finite number", comp[a]);
  }
  if (!constrained)
    FAIL("target.pose: no target (every component free); give target.pose in the problem "
         "or --target X,Y,PHI");
  if (!(t->tol_position > 0) || !(t->tol_heading > 0))
    FAIL("target.tolerance: position and heading must be > 0");
  return RR_OK;
}

const char *rr_plan_status_str(rr_PlanStatus s) {
  switch (s) {
    case RR_PLAN_REACHED: return "reached";
    case RR_PLAN_NOT_REACHED: return "not_reached";
    case RR_PLAN_INFEASIBLE: return "infeasible";
    case RR_PLAN_FAILED: return "failed";
  }
  return "unknown";
}

void rr_plan_result_free(rr_PlanResult *r) {
  if (!r) return;
  free(r->params);
  free(r->times);
  free(r->phases);
  r->params = NULL;
  r->times = r->phases = NULL;
}

rr_Gait rr_plan_result_gait(const rr_PlanResult *r) {
  rr_Gait g = {r->nnodes, r->times, r->params, r->phase0, NULL, 0};
  if (r->nnodes == 1) g = rr_gait_constant(&r->params[0], r->phase0);
  return g;
}

static double wall(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rr__plan_threads(const rr_PlanOptions *o) {
  if (o->threads > 0) return o->threads;
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return 1;
#endif
}

/* --- verification ----------------------------------------------------------------- */

static double wrap(double a) { return fabs(remainder(a, 2.0 * RR_PI)); }

void rr__plan_errors(const rr_Target *t, const double reached[3], double *pos, double *head) {
  double dx = isnan(t->pose[0]) ? 0 : reached[0] - t->pose[0];
  double dy = isnan(t->pose[1]) ? 0 : reached[1] - t->pose[1];
  *pos = hypot(dx, dy);
  *head = isnan(t->pose[2]) ? 0 : wrap(reached[2] - t->pose[2]);
}

/* joint torques at (t, y): the compliant drive's, or for the prescribed drive
 * the torques that hold the joints on the reference (as in the trajectory
 * CSV, rr_observe); ref holds 3 nj, acc 3 */
static rr_Status torques_at(const rr_Model *m, rr_Data *d, const rr_Gait *g, double t,
                            const double *y, double *ref, double *acc, double *tau) {
  const int nj = rr_model_njoints(m), n = nj + 3;
  rr_gait_reference(g, t, nj, ref, ref + nj, ref + 2 * nj);
  if (rr_model_drive(m) == RR_DRIVE_COMPLIANT) {
    rr_drive_torques(m, y + 3, y + n + 3, ref, ref + nj, tau);
    return RR_OK;
  }
  return rr_forward_dynamics_prescribed(m, d, y, y + 3, ref, ref + nj, ref + 2 * nj, acc, tau);
}

static rr_Status peak_torque(const rr_Model *m, rr_Data *d, const rr_Gait *g, double t,
                             const double *y, double *work, rr_PlanResult *r) {
  const int nj = rr_model_njoints(m);
  double *tau = work + 3 * nj + 3;
  rr_Status st = torques_at(m, d, g, t, y, work, work + 3 * nj, tau);
  for (int j = 0; j < nj && st == RR_OK; j++)
    if (fabs(tau[j]) > r->peak_torque || r->peak_torque_joint == 0) {
      r->peak_torque = fabs(tau[j]);
      r->peak_torque_time = t;
      r->peak_torque_joint = j + 1;
    }
  return st;
}

rr_Status rr__plan_verify(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                          rr_PlanResult *r, const volatile sig_atomic_t *interrupt, char *err,
                          int errlen) {
  const rr_Model *m = prob->model;
  rr_SimOptions so = rr_default_sim_options();
  so.rtol = opt->verify_rtol;
  so.atol = opt->verify_atol;
  so.max_steps = 2000000;
  rr_Sim *sim = rr_sim_create(m, &so, err, errlen);
  rr_Data *d = rr_data_create(m);
  const int nx = rr_model_nstates(m), nj = rr_model_njoints(m);
  double *y = malloc((size_t)(nx + 3 + nj + 4 * nj + 3) * sizeof(double)), *th = y ? y + nx : NULL;
  double *work = y ? th + 3 + nj : NULL;
  rr_Status st = (sim && d && y) ? RR_OK : RR_ERR_MEMORY;
  rr_Gait g = rr_plan_result_gait(r);
  r->peak_torque = r->peak_torque_time = 0.0;
  r->peak_torque_joint = 0;
  if (st == RR_OK)
    st = rr_initial_state(m, &g, 0.0, prob->head, prob->nominal_rates, y, err, errlen);
  if (st == RR_OK) {
    rr_sim_set_interrupt(sim, interrupt);
    st = rr_sim_set_energy_smoothing(sim, opt->energy_smoothing);
  }
  if (st == RR_OK) st = rr_sim_reset(sim, 0.0, y, &g);
  /* the torques along the way, sampled finer than the trajectory CSV's
   * default output step: the torque limit is a constraint at the nodes only */
  double T = r->horizon;
  long samples = RR_PLAN_TORQUE_SAMPLES;
  if (T / RR_PLAN_TORQUE_STEP > (double)samples) samples = (long)ceil(T / RR_PLAN_TORQUE_STEP);
  if (st == RR_OK) st = peak_torque(m, d, &g, 0.0, y, work, r);
  for (long i = 1; i <= samples && st == RR_OK; i++) {
    double t = i == samples ? T : T * (double)i / (double)samples;
    st = rr_sim_advance(sim, t, y);
    if (st == RR_OK) st = peak_torque(m, d, &g, t, y, work, r);
    /* max_steps bounds each advance; the whole run gets the same bound */
    rr_SimStats ss;
    rr_sim_stats(sim, &ss);
    if (st == RR_OK && ss.steps > so.max_steps) {
      if (err)
        snprintf(err, (size_t)errlen, "the verification run took more than %ld steps by t = %.6g s",
                 so.max_steps, t);
      st = RR_ERR_INTEGRATOR;
    }
  }
  if (st != RR_OK) r->peak_torque = r->peak_torque_time = 0.0, r->peak_torque_joint = 0;
  if (st != RR_OK && sim && err && err[0] == '\0') snprintf(err, (size_t)errlen, "%s", rr_sim_error(sim));
  if (st == RR_OK) {
    memcpy(th, y, 3 * sizeof(double));
    if (rr_model_drive(m) == RR_DRIVE_COMPLIANT) memcpy(th + 3, y + 3, (size_t)nj * sizeof(double));
    else rr_gait_reference(&g, r->horizon, nj, th + 3, NULL, NULL);
    rr_head_pose(m, th, r->head);
    st = rr_center_of_mass(m, d, th, r->com);
  }
  if (st == RR_OK) {
    double q[RR_NQUAD];
    rr_sim_quadratures(sim, q, NULL);
    r->objective = opt->objective == RR_OBJECTIVE_EFFORT   ? q[RR_QUAD_EFFORT]
                   : opt->objective == RR_OBJECTIVE_ENERGY ? q[RR_QUAD_ENERGY]
                   : opt->objective == RR_OBJECTIVE_TIME   ? r->horizon
                                                           : 0.0;
    int com = prob->target.point == RR_TARGET_COM;
    r->reached[0] = com ? r->com[0] : r->head[0];
    r->reached[1] = com ? r->com[1] : r->head[1];
    r->reached[2] = r->head[2];
    rr__plan_errors(&prob->target, r->reached, &r->err_position, &r->err_heading);
    rr_SimStats ss;
    rr_sim_stats(sim, &ss);
    r->simulations += 1.0;
    r->rhs_evaluations += ss.rhs_evals + ss.tangent_evals;
  }
  free(y);
  rr_data_destroy(d);
  rr_sim_destroy(sim);
  return st;
}

int rr__plan_torque_exceeded(const rr_PlanOptions *opt, const rr_PlanResult *r) {
  return opt->torque_limit > 0 && r->peak_torque > opt->torque_limit * (1.0 + RR_PLAN_TORQUE_SLACK);
}

int rr__plan_within(const rr_PlanProblem *prob, const rr_PlanResult *r) {
  return r->err_position <= prob->target.tol_position && r->err_heading <= prob->target.tol_heading;
}

/* --- initial guesses -------------------------------------------------------------------- */

static double halton(int k, int base) {
  double f = 1, r = 0;
  for (int i = k; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

/* start k: the problem's gait for k = 0, then a Halton sequence over the
 * bounds, each kept within |A| + |gamma| <= q_max. With a warm start, the
 * warm gait is start 0 (the callers' business) and everything moves one on:
 * start 1 is the problem's gait, so that a far warm start has a fallback. */
void rr__plan_guess(const rr_PlanProblem *prob, const rr_PlanOptions *o, int k,
                    rr_GaitParams *out) {
  double p[4] = {prob->gait.amplitude, prob->gait.frequency, prob->gait.phase_lag, prob->gait.offset};
  static const int bases[4] = {2, 3, 5, 7};
  if (prob->warm_params && k > 0) k--;
  if (k > 0)
    for (int d = 0; d < 4; d++)
      p[d] = o->bounds[d][0] + (o->bounds[d][1] - o->bounds[d][0]) * halton(k, bases[d]);
  for (int d = 0; d < 4; d++) p[d] = fmin(fmax(p[d], o->bounds[d][0]), o->bounds[d][1]);
  double room = o->joint_limit - fabs(p[3]);
  if (p[0] > room) p[0] = fmax(room, o->bounds[0][0]);
  out->amplitude = p[0];
  out->frequency = p[1];
  out->phase_lag = p[2];
  out->offset = p[3];
}

static int result_alloc(rr_PlanResult *r, int nnodes) {
  r->params = calloc((size_t)nnodes, sizeof(rr_GaitParams));
  r->times = calloc((size_t)nnodes, sizeof(double));
  r->phases = calloc((size_t)nnodes, sizeof(double));
  r->nnodes = nnodes;
  return r->params && r->times && r->phases;
}

/* is a better than b? reached first, then the objective, then the error */
int rr__plan_better(const rr_PlanResult *a, const rr_PlanResult *b) {
  int ra = a->status == RR_PLAN_REACHED, rb = b->status == RR_PLAN_REACHED;
  if (ra != rb) return ra;
  if (ra) return a->objective < b->objective;
  if ((a->status == RR_PLAN_FAILED) != (b->status == RR_PLAN_FAILED)) return b->status == RR_PLAN_FAILED;
  return a->err_position + a->err_heading < b->err_position + b->err_heading;
}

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
                                int errlen) {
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
  if (st != RR_OK) snprintf(err, (size_t)errlen, "derivative check: %s", rr_shooting_error(sh));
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

static rr_Status ipopt_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             const rr__PlanGuesses *guesses, rr_Shooting *sh, int k,
                             rr_PlanCallback cb, void *user,
                             const volatile sig_atomic_t *interrupt, rr_PlanResult *r,
                             char *err, int errlen) {
  const int n = rr_shooting_nvar(sh), S = opt->segments;
  double *z = malloc((size_t)n * sizeof(double));
  rr_GaitParams guess;
  const rr_GaitParams *params = &guess;
  int nnodes = 1;
  double T = opt->horizon;
  int K = opt->mode != RR_PLAN_SCHEDULE ? 1 : S == 1 ? (opt->nodes >= 2 ? opt->nodes : 2) : S + 1;
  if (!z || !result_alloc(r, K)) {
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
  rr_Status st = rr_shooting_guess(sh, params, nnodes, T, z);
  r->start = k;
  if (st != RR_OK) {
    r->status = RR_PLAN_FAILED;
    snprintf(r->message, sizeof r->message, "start %d: %s", k, rr_shooting_error(sh));
    free(z);
    return st == RR_ERR_INTERRUPTED ? st : RR_OK;
  }
  if (opt->derivative_check && k == 0) {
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
  rr_IpoptOutcome out;
  st = rr_solve_ipopt(sh, opt, fmin(viol, 1e-4), z, cb, user, k, opt->starts, interrupt, &out,
                      err, errlen);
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

  char verr[512] = "";
  st = rr__plan_verify(prob, opt, r, interrupt, verr, sizeof verr);
  if (st == RR_ERR_INTERRUPTED) return st;
  if (st != RR_OK) {
    r->status = RR_PLAN_FAILED;
    snprintf(r->message, sizeof r->message, "the verification run of the returned gait failed: %.400s", verr);
    return RR_OK;
  }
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
    r->status = out.code == 2 /* Infeasible_Problem_Detected */ ? RR_PLAN_INFEASIBLE : RR_PLAN_NOT_REACHED;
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
  return RR_OK;
}

/* --- rr_plan ---------------------------------------------------------------------------------- */

static void take(rr_PlanResult *dst, rr_PlanResult *src) {
  rr_plan_result_free(dst);
  *dst = *src;
  memset(src, 0, sizeof *src);
}

typedef struct StartCtx {
  const rr_PlanProblem *prob;
  const rr_PlanOptions *opt;
  rr_PlanCallback cb;
  void *user;
  const volatile sig_atomic_t *interrupt;
  int threads;
  const rr__PlanGuesses *guesses; /* the global first guess (plan_guess.c) */
} StartCtx;

/* one start from guess k of prob, with its own transcription */
static rr_Status solve_start(void *vctx, const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             int k, rr_PlanResult *r) {
  const StartCtx *c = vctx;
  char err[512] = "";
  r->jacobian_check = -1;
  rr_Shooting *sh = rr_shooting_create(prob, opt, c->threads, err, sizeof err);
  if (!sh) {
    snprintf(r->message, sizeof r->message, "%s", err[0] ? err : "out of memory");
    return RR_ERR_MEMORY;
  }
  rr_shooting_set_interrupt(sh, c->interrupt);
  rr_Status st = ipopt_start(prob, opt, c->guesses, sh, k, c->cb, c->user, c->interrupt, r, err,
                             sizeof err);
  if (st != RR_OK && err[0]) snprintf(r->message, sizeof r->message, "%s", err);
  rr_ShootingWork w;
  rr_shooting_work(sh, &w);
  r->simulations += w.simulations;
  r->rhs_evaluations += w.rhs_evaluations;
  rr_shooting_destroy(sh);
  return st;
}

/* one start, with its own transcription: the unit a worker process runs;
 * from a map guess, reach first, then minimize (plan_guess.c) */
static rr_Status run_start(void *vctx, int k, rr_PlanResult *r) {
  const StartCtx *c = vctx;
  if (rr__plan_reach_first_applies(c->guesses, c->prob, c->opt, k))
    return rr__plan_reach_first(solve_start, vctx, c->prob, c->opt, k, c->interrupt, r);
  return solve_start(vctx, c->prob, c->opt, k, r);
}

rr_Status rr_plan(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                  void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                  char *err, int errlen) {
  double t0 = wall();
  memset(out, 0, sizeof *out);
  out->jacobian_check = -1;
  if (err && errlen > 0) err[0] = '\0';
  rr_Status st = rr_plan_options_check(opt, &prob->target, err, errlen);
  if (st != RR_OK) return st;
  /* plan.segments auto, resolved once: every layer below sees a count */
  rr_PlanOptions resolved = *opt;
  if (resolved.segments == RR_PLAN_SEGMENTS_AUTO) resolved.segments = rr_plan_auto_segments(opt);
  opt = &resolved;
  if (strcmp(opt->solver, "ipopt") != 0) {
    st = rr__plan_nlopt(prob, opt, cb, user, interrupt, out, err, errlen);
    out->segments = opt->segments;
    return st;
  }
  if (opt->torque_limit > 0 && rr_model_drive(prob->model) != RR_DRIVE_COMPLIANT) {
    snprintf(err, (size_t)errlen, "plan.torque_limit: supported with drive.type compliant only");
    return RR_ERR_INPUT;
  }
  /* the starts: in worker processes when there are several and the cores
   * allow (MUMPS is not thread-safe), else one after another here */
  int cores = rr__plan_threads(opt);
  int workers = opt->starts > 1 && cores > 1 ? (opt->starts < cores ? opt->starts : cores) : 1;
  /* --- the global first guess (plan_guess.c): where the starts begin, or
   * the verdict that the target is beyond reach ----------------------------- */
  rr__PlanGuesses guesses;
  st = rr__plan_guesses(prob, opt, interrupt, &guesses, err, errlen);
  if (st != RR_OK) return st;
  if (guesses.beyond_reach) {
    st = rr__plan_beyond_reach(prob, opt, &guesses, interrupt, out, err, errlen);
    out->segments = opt->segments;
    out->wall_time = wall() - t0;
    return st;
  }
  /* --------------------------------------------------------------------------- */
  StartCtx ctx = {prob, opt, cb, user, interrupt, workers > 1 ? 1 : cores, &guesses};
  rr_PlanResult *res = calloc((size_t)opt->starts, sizeof *res);
  rr_Status *sts = calloc((size_t)opt->starts, sizeof *sts);
  if (!res || !sts) {
    free(res);
    free(sts);
    return RR_ERR_MEMORY;
  }
  int ran = opt->starts;
  if (workers > 1) {
    st = rr__plan_starts_parallel(opt->starts, workers, run_start, &ctx, res, sts);
  } else {
    for (int k = 0; k < opt->starts; k++) {
      res[k].jacobian_check = -1;
      sts[k] = run_start(&ctx, k, &res[k]);
      if (sts[k] != RR_OK) {
        ran = k + 1;
        break;
      }
    }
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
        snprintf(err, (size_t)errlen, "%s", res[k].message);
      }
      continue;
    }
    if (best < 0 || rr__plan_better(&res[k], &res[best])) best = k;
  }
  if (best >= 0) take(out, &res[best]);
  for (int k = 0; k < opt->starts; k++) rr_plan_result_free(&res[k]);
  free(res);
  free(sts);
  if (best < 0) return st != RR_OK ? st : RR_ERR_SOLVER;
  if (st == RR_ERR_INPUT) return st;
  out->jacobian_check = jc;
  out->starts = ran;
  out->simulations = sims + guesses.simulations;
  out->rhs_evaluations = rhs + guesses.rhs_evaluations;
  out->segments = opt->segments;
  out->wall_time = wall() - t0;
  return st;
}
