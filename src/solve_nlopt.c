/* solve_nlopt.c: the derivative-free baselines: NLopt on single shooting.
 *
 * The variables are the gait parameters alone, (A, omega, beta, gamma) for a
 * constant gait or at each of the K nodes of a schedule (4 K), and the
 * horizon T with the time objective; each within plan.bounds (and
 * plan.horizon_bounds). A parameter whose bounds coincide is held there and
 * not shown to NLopt (BOBYQA and others reject lb = ub). Each cost
 * evaluation is one simulation of the whole horizon from the initial state
 * at the iterating tolerance (plan.rtol, BDF, as Ipopt's transcription):
 *
 *   f = |p - p*|^2 + w_h wrap(phi - phi*)^2 + w_o J
 *
 * with p the target point (head tip or centre of mass), free components left
 * out, w_h = plan.nlopt.weight_heading ((m/rad)^2), w_o =
 * plan.nlopt.weight_objective and J the plan objective (effort, energy
 * smoothed by plan.energy_smoothing, or T). |A| + |gamma| <= q_max is kept
 * by projection: an amplitude above q_max - |gamma| is simulated (and
 * returned) as that bound, so every algorithm sees the same feasible set. A simulation that fails costs
 * PENALTY. With w_o = 0 (or objective none) the run stops once f is below
 * the value that puts both errors within a tenth of the tolerance (Ipopt's
 * constraint tolerance), else by plan.nlopt's rules alone. The best point
 * of each start is then verified by rr__plan_verify, as Ipopt's is. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nlopt.h>

#include "plan_history.h"
#include "plan_impl.h"
#include "schedule_impl.h"
#include "rootless/dynamics.h"
#include "rr_math.h"
#include "solve_nlopt.h"

#define PENALTY 1e10   /* the cost of a gait whose simulation fails */
#define STOP_FRACTION 0.1 /* of the tolerance: where a pure reaching run stops */
#define REPORT_EVERY 50   /* evaluations between progress reports */

typedef struct Algorithm {
  const char *name;
  nlopt_algorithm alg;
  int global;
} Algorithm;

static const Algorithm ALGORITHMS[] = {
    {"cobyla", NLOPT_LN_COBYLA, 0},     {"bobyqa", NLOPT_LN_BOBYQA, 0},
    {"neldermead", NLOPT_LN_NELDERMEAD, 0}, {"sbplx", NLOPT_LN_SBPLX, 0},
    {"direct", NLOPT_GN_DIRECT_L, 1},   {"crs2", NLOPT_GN_CRS2_LM, 1},
    {"isres", NLOPT_GN_ISRES, 1},
};
#define NALGORITHMS ((int)(sizeof ALGORITHMS / sizeof ALGORITHMS[0]))

static const Algorithm *find_algorithm(const char *alg) {
  for (int i = 0; i < NALGORITHMS; i++)
    if (strcmp(alg, ALGORITHMS[i].name) == 0) return &ALGORITHMS[i];
  return NULL;
}

int rr__nlopt_known(const char *alg) { return find_algorithm(alg) != NULL; }

const char *rr__nlopt_names(void) {
  return "cobyla, bobyqa, neldermead, sbplx (local), direct, crs2, isres (global)";
}

/* --- the cost function ---------------------------------------------------------- */

typedef struct Cost {
  const rr_PlanProblem *prob;
  const rr_PlanOptions *opt;
  const rr_Model *m;
  rr_Sim *sim;
  rr_Data *d;
  int K, time_free, dim, nfree;
  int *free_idx;        /* (nfree) the full variables NLopt moves */
  double *full;         /* (dim) every variable; the held ones at their bound */
  double *lo, *hi;      /* (dim) */
  rr_GaitParams *gp;    /* (K) the decoded gait */
  double *gt;           /* (K) its node times */
  double *y, *th;       /* (nstates), (N + 2) */
  double T;             /* the decoded horizon */
  nlopt_opt o;
  /* this start */
  int start, starts;
  long evals;
  double best_f, best_err;
  double *best_x;       /* (nfree) */
  int stopped;          /* the callback asked to stop */
  rr__History hist;     /* every improvement of best_f */
  long improved;        /* the evaluation of the last one */
  /* every start */
  long failures;
  double sims;
  long rhs;
  char last_error[512];
  rr_PlanCallback cb;
  void *user;
  const volatile sig_atomic_t *interrupt;
  double t0;
} Cost;

/* the full variables of x, and the gait and horizon they describe */
static void decode(Cost *c, const double *x) {
  for (int i = 0; i < c->nfree; i++) c->full[c->free_idx[i]] = x[i];
  const double qmax = c->opt->joint_limit, Alo = c->opt->bounds[0][0];
  c->T = c->time_free ? c->full[4 * c->K] : c->opt->horizon;
  for (int k = 0; k < c->K; k++) {
    const double *v = c->full + 4 * k;
    double room = qmax - fabs(v[3]);
    c->gp[k].amplitude = v[0] > room ? fmax(room, Alo) : v[0];
    c->gp[k].frequency = v[1];
    c->gp[k].phase_lag = v[2];
    c->gp[k].offset = v[3];
    c->gt[k] = rr__schedule_time(k, c->K, c->T);
  }
}

static rr_Gait decoded_gait(const Cost *c) {
  if (c->K == 1) return rr_gait_constant(&c->gp[0], c->prob->phase0);
  rr_Gait g = {c->K, c->gt, c->gp, c->prob->phase0, NULL, 0};
  return g;
}

/* the reached point and heading, and the objective, of the end state in c->y */
static rr_Status end_pose(Cost *c, const rr_Gait *g, double pose[3], double *J) {
  double head[3], com[2], q[RR_NQUAD];
  rr_state_coordinates(c->m, g, c->T, c->y, c->th);
  rr_head_pose(c->m, c->th, head);
  pose[0] = head[0];
  pose[1] = head[1];
  pose[2] = head[2];
  if (c->prob->target.point == RR_TARGET_COM) {
    rr_Status st = rr_center_of_mass(c->m, c->d, c->th, com);
    if (st != RR_OK) return st;
    pose[0] = com[0];
    pose[1] = com[1];
  }
  rr_sim_quadratures(c->sim, q, NULL);
  const rr_Objective ob = c->opt->objective;
  *J = ob == RR_OBJECTIVE_EFFORT ? q[RR_QUAD_EFFORT]
       : ob == RR_OBJECTIVE_ENERGY ? q[RR_QUAD_ENERGY]
       : ob == RR_OBJECTIVE_TIME   ? c->T
                                   : 0.0;
  return RR_OK;
}

/* one simulation of the decoded gait; *f its cost, *e its larger error */
static rr_Status simulate(Cost *c, double *f, double *e) {
  char err[256] = "";
  rr_Gait g = decoded_gait(c);
  rr_Status st = rr_initial_state_data(c->m, c->d, &g, 0.0, c->prob->head, c->prob->nominal_rates,
                                       c->y, err, sizeof err);
  if (st == RR_OK && (st = rr_sim_reset(c->sim, 0.0, c->y, &g)) == RR_OK) {
    /* the work, counted once the integrator has started (the counters are its own) */
    st = rr_sim_advance(c->sim, c->T, c->y);
    rr_SimStats ss;
    rr_sim_stats(c->sim, &ss);
    c->sims += 1.0;
    c->rhs += ss.rhs_evals + ss.tangent_evals;
  }
  double pose[3], J = 0, ep, eh;
  if (st == RR_OK) st = end_pose(c, &g, pose, &J);
  if (st != RR_OK) {
    snprintf(c->last_error, sizeof c->last_error, "%s", err[0] ? err : rr_sim_error(c->sim));
    return st;
  }
  rr__plan_errors(&c->prob->target, pose, &ep, &eh);
  *f = ep * ep + c->opt->nlopt.weight_heading * eh * eh + c->opt->nlopt.weight_objective * J;
  *e = fmax(ep, eh);
  return RR_OK;
}

static void stop(Cost *c) {
  if (c->o) nlopt_force_stop(c->o);
}

static void report(Cost *c) {
  if (!c->cb) return;
  rr_PlanProgress p = {c->start, c->starts, (int)c->evals, c->best_f, c->best_err, rr__plan_wall() - c->t0};
  if (c->cb(&p, c->user)) {
    c->stopped = 1;
    stop(c);
  }
}

static double cost_fn(unsigned n, const double *x, double *grad, void *data) {
  (void)n;
  (void)grad; /* derivative-free algorithms only */
  Cost *c = data;
  if (c->interrupt && *c->interrupt) {
    stop(c);
    return PENALTY;
  }
  decode(c, x);
  double f = PENALTY, e = HUGE_VAL;
  rr_Status st = simulate(c, &f, &e);
  c->evals++;
  if (st == RR_ERR_INTERRUPTED) {
    stop(c);
    return PENALTY;
  }
  if (st != RR_OK || !isfinite(f)) {
    c->failures++;
    f = PENALTY;
  }
  if (f < c->best_f) {
    c->best_f = f;
    c->best_err = e;
    memcpy(c->best_x, x, (size_t)c->nfree * sizeof(double));
    rr__history_add(&c->hist, (int)c->evals, f, e);
    c->improved = c->evals;
  }
  if (c->evals == 1 || c->evals % REPORT_EVERY == 0) report(c);
  return f;
}

/* --- set-up -------------------------------------------------------------------- */

static void cost_free(Cost *c) {
  free(c->free_idx);
  free(c->full);
  free(c->gp);
  free(c->y);
  free(c->best_x);
  rr_data_destroy(c->d);
  rr_sim_destroy(c->sim);
}

static rr_Status cost_init(Cost *c, const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                           char *err, size_t errlen) {
  memset(c, 0, sizeof *c);
  c->prob = prob;
  c->opt = opt;
  c->m = prob->model;
  c->K = rr__schedule_nodes(opt);
  c->time_free = opt->objective == RR_OBJECTIVE_TIME;
  c->dim = 4 * c->K + c->time_free;
  const int nx = rr_model_nstates(c->m), n = rr_model_ncoords(c->m);
  rr_SimOptions so = rr__plan_sim_options(prob, opt->rtol, opt->atol);
  c->sim = rr_sim_create(c->m, &so, err, errlen);
  if (!c->sim) return RR_ERR_INPUT;
  rr_Status st = rr_sim_set_energy_smoothing(c->sim, opt->energy_smoothing);
  if (st != RR_OK) {
    snprintf(err, errlen, "plan.energy_smoothing: %s", rr_sim_error(c->sim));
    return st;
  }
  c->d = rr_data_create(c->m);
  c->free_idx = malloc((size_t)c->dim * sizeof(int));
  c->full = malloc((size_t)(3 * c->dim + c->K) * sizeof(double));
  c->gp = malloc((size_t)c->K * sizeof(rr_GaitParams));
  c->y = malloc((size_t)(nx + n) * sizeof(double));
  c->best_x = malloc((size_t)c->dim * sizeof(double));
  if (!c->d || !c->free_idx || !c->full || !c->gp || !c->y || !c->best_x) {
    snprintf(err, errlen, "out of memory");
    return RR_ERR_MEMORY;
  }
  c->lo = c->full + c->dim;
  c->hi = c->lo + c->dim;
  c->gt = c->hi + c->dim;
  c->th = c->y + nx;
  for (int v = 0; v < c->dim; v++) {
    const double *b = v < 4 * c->K ? opt->bounds[v % 4] : opt->horizon_bounds;
    c->lo[v] = b[0];
    c->hi[v] = b[1];
    c->full[v] = b[0];
    if (b[1] > b[0]) c->free_idx[c->nfree++] = v;
  }
  return RR_OK;
}

/* start k's point: the problem's gait (or the warm start) for k = 0, then
 * rr__plan_guess's spread, into x (nfree) */
static void start_point(Cost *c, int k, double *x) {
  const rr_PlanProblem *prob = c->prob;
  for (int i = 0; i < c->K; i++) {
    rr_GaitParams p;
    if (k == 0 && prob->warm_params) {
      p = prob->warm_params[rr__schedule_nearest(i, c->K, prob->warm_nnodes)];
    } else {
      rr__plan_guess(prob, c->opt, k, &p);
    }
    memcpy(c->full + 4 * i, &p, sizeof p);
  }
  if (c->time_free)
    c->full[4 * c->K] = k == 0 && prob->warm_horizon > 0 ? prob->warm_horizon : c->opt->horizon;
  for (int i = 0; i < c->nfree; i++) {
    int v = c->free_idx[i];
    x[i] = fmin(fmax(c->full[v], c->lo[v]), c->hi[v]);
  }
}

/* f at or below this puts every constrained error within STOP_FRACTION of
 * its tolerance; -HUGE_VAL (never) when the objective is in the cost */
static double stop_value(const rr_PlanProblem *prob, const rr_PlanOptions *opt) {
  if (opt->nlopt.weight_objective > 0 && opt->objective != RR_OBJECTIVE_NONE) return -HUGE_VAL;
  const rr_Target *t = &prob->target;
  double s = HUGE_VAL, a = STOP_FRACTION;
  if (!isnan(t->pose[0]) || !isnan(t->pose[1])) s = pow(a * t->tol_position, 2);
  if (!isnan(t->pose[2])) s = fmin(s, opt->nlopt.weight_heading * pow(a * t->tol_heading, 2));
  return s;
}

static rr_Status configure(Cost *c, const Algorithm *a, int k, char *err, size_t errlen) {
  nlopt_opt o = nlopt_create(a->alg, (unsigned)c->nfree);
  if (!o) {
    snprintf(err, errlen, "NLopt could not create %s in %d dimensions", a->name, c->nfree);
    return RR_ERR_MEMORY;
  }
  double *lb = c->best_x; /* scratch until the run starts */
  for (int i = 0; i < c->nfree; i++) lb[i] = c->lo[c->free_idx[i]];
  nlopt_result r = nlopt_set_lower_bounds(o, lb);
  for (int i = 0; i < c->nfree; i++) lb[i] = c->hi[c->free_idx[i]];
  if (r > 0) r = nlopt_set_upper_bounds(o, lb);
  const rr_NloptOptions *no = &c->opt->nlopt;
  if (r > 0) r = nlopt_set_min_objective(o, cost_fn, c);
  if (r > 0) r = nlopt_set_maxeval(o, no->maxeval > 2147483647L ? 2147483647 : (int)no->maxeval);
  if (r > 0) r = nlopt_set_xtol_rel(o, no->xtol_rel);
  if (r > 0) r = nlopt_set_ftol_abs(o, no->ftol_abs);
  if (r > 0) r = nlopt_set_maxtime(o, no->maxtime);
  if (r > 0) r = nlopt_set_stopval(o, stop_value(c->prob, c->opt));
  if (r <= 0) {
    snprintf(err, errlen, "plan.nlopt: NLopt rejected a setting for %s: %s", a->name,
             nlopt_get_errmsg(o) ? nlopt_get_errmsg(o) : nlopt_result_to_string(r));
    nlopt_destroy(o);
    return RR_ERR_INPUT;
  }
  /* the global algorithms draw from NLopt's one generator: a fixed seed per start */
  if (a->global) nlopt_srand((unsigned long)no->seed + (unsigned long)k);
  c->o = o;
  return RR_OK;
}

/* --- one start ---------------------------------------------------------------- */

/* the best point of the start into r (its gait, horizon and NLopt's report) */
static rr_Status fill_result(Cost *c, const Algorithm *a, nlopt_result res, rr_PlanResult *r) {
  if (!rr__plan_result_alloc(r, c->K)) return RR_ERR_MEMORY;
  decode(c, c->best_x);
  memcpy(r->params, c->gp, (size_t)c->K * sizeof(rr_GaitParams));
  memcpy(r->times, c->gt, (size_t)c->K * sizeof(double));
  rr_Gait g = decoded_gait(c);
  if (c->K > 1) rr_gait_node_phases(&g, r->phases);
  else r->phases[0] = c->prob->phase0;
  snprintf(r->solver, sizeof r->solver, "nlopt:%s", a->name);
  r->solver_code = (int)res;
  snprintf(r->solver_status, sizeof r->solver_status, "%s", nlopt_result_to_string(res));
  r->mode = c->opt->mode;
  r->phase0 = c->prob->phase0;
  r->horizon = c->T;
  r->iterations = (int)c->evals;
  r->solver_objective = c->best_f;
  /* the history ends at the last evaluation, with the best cost so far */
  if (c->improved != c->evals) rr__history_add(&c->hist, (int)c->evals, c->best_f, c->best_err);
  return rr__history_into(r, &c->hist) ? RR_OK : RR_ERR_MEMORY;
}

/* verify r and set its status and message */
static rr_Status judge(Cost *c, const Algorithm *a, rr_PlanResult *r) {
  char what[160];
  snprintf(what, sizeof what, "NLopt %s: %s after %ld evaluations", a->name, r->solver_status,
           c->evals);
  if (!(c->best_f < PENALTY)) {
    r->status = RR_PLAN_FAILED;
    snprintf(r->message, sizeof r->message, "every simulation failed (%s); the last: %.280s", what,
             c->last_error);
    return RR_OK;
  }
  rr_Status st;
  if (!rr__plan_verified(c->prob, c->opt, r, c->interrupt, "returned gait", what, NULL, 0, &st))
    return st;
  if (rr__plan_within(c->prob, r)) {
    r->status = RR_PLAN_REACHED;
    snprintf(r->message, sizeof r->message, "verified within the tolerance (%s)", what);
  } else {
    r->status = RR_PLAN_NOT_REACHED;
    snprintf(r->message, sizeof r->message,
             "the verified pose misses the target by %.3g m and %.3g rad (%s)", r->err_position,
             r->err_heading, what);
  }
  return RR_OK;
}

static rr_Status run_start(Cost *c, const Algorithm *a, int k, rr_PlanResult *r, char *err,
                           size_t errlen) {
  double *x = malloc((size_t)(c->nfree > 0 ? c->nfree : 1) * sizeof(double));
  if (!x || !rr__history_init(&c->hist, k)) {
    free(x);
    return RR_ERR_MEMORY;
  }
  c->improved = 0;
  c->start = k;
  c->evals = 0;
  c->stopped = 0;
  c->best_f = HUGE_VAL;
  c->best_err = HUGE_VAL;
  double sims0 = c->sims;
  long rhs0 = c->rhs;
  start_point(c, k, x);
  nlopt_result res = NLOPT_SUCCESS;
  if (c->nfree == 0) {
    cost_fn(0, x, NULL, c); /* nothing to move: the one gait there is */
  } else {
    rr_Status st = configure(c, a, k, err, errlen);
    if (st != RR_OK) {
      free(x);
      rr__history_free(&c->hist);
      return st;
    }
    double fmin = 0;
    res = nlopt_optimize(c->o, x, &fmin);
    nlopt_destroy(c->o);
    c->o = NULL;
  }
  free(x);
  if (c->interrupt && *c->interrupt) {
    rr__history_free(&c->hist);
    return RR_ERR_INTERRUPTED;
  }
  r->start = k;
  rr_Status st = fill_result(c, a, res, r);
  rr__history_free(&c->hist);
  r->simulations = c->sims - sims0;
  r->rhs_evaluations = c->rhs - rhs0;
  if (st == RR_OK) st = judge(c, a, r);
  return st;
}

/* --- the baseline ---------------------------------------------------------------- */

static rr_Status check(const rr_PlanProblem *prob, const rr_PlanOptions *opt, const Algorithm **a,
                       char *err, size_t errlen) {
  *a = strncmp(opt->solver, "nlopt:", 6) == 0 ? find_algorithm(opt->solver + 6) : NULL;
  if (!*a) {
    snprintf(err, errlen, "plan.solver: unknown NLopt algorithm '%s' (nlopt: %s)",
             opt->solver, rr__nlopt_names());
    return RR_ERR_INPUT;
  }
  if (opt->torque_limit > 0) {
    snprintf(err, errlen, "plan.torque_limit: not supported by the NLopt baselines "
                                  "(plan.solver ipopt supports it)");
    return RR_ERR_INPUT;
  }
  if (!isnan(prob->target.pose[2]) && !(opt->nlopt.weight_heading > 0)) {
    snprintf(err, errlen, "plan.nlopt.weight_heading: must be > 0 when the target "
                                  "constrains the heading");
    return RR_ERR_INPUT;
  }
  return RR_OK;
}

rr_Status rr__plan_nlopt(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                         void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                         char *err, size_t errlen) {
  const Algorithm *a;
  rr_Status st = check(prob, opt, &a, err, errlen);
  if (st != RR_OK) return st;
  Cost c;
  double t0 = rr__plan_wall();
  st = cost_init(&c, prob, opt, err, errlen);
  c.cb = cb;
  c.user = user;
  c.interrupt = interrupt;
  c.starts = opt->starts;
  c.t0 = t0;
  if (st == RR_OK) rr_sim_set_interrupt(c.sim, interrupt);
  rr_PlanResult best, cur, all; /* all: every start's history */
  memset(&best, 0, sizeof best);
  memset(&all, 0, sizeof all);
  int have = 0, ran = 0;
  double sims = 0;
  long rhs = 0;
  for (int k = 0; k < opt->starts && st == RR_OK; k++) {
    rr__plan_result_blank(&cur);
    ran = k + 1;
    st = run_start(&c, a, k, &cur, err, errlen);
    sims += cur.simulations;
    rhs += cur.rhs_evaluations;
    if (st == RR_OK && !rr__history_append(&all, &cur)) st = RR_ERR_MEMORY;
    if (st == RR_OK && (!have || rr__plan_better(&cur, &best))) {
      rr__plan_take(&best, &cur);
      have = 1;
    }
    rr_plan_result_free(&cur);
  }
  cost_free(&c);
  if (!have) {
    rr_plan_result_free(&best);
    rr_plan_result_free(&all);
    return st;
  }
  /* the work of every start and of its verification */
  *out = best;
  free(out->history);
  out->history = all.history;
  out->nhistory = all.nhistory;
  out->jacobian_check = -1;
  out->starts = ran; /* an interrupt may end the starts early */
  out->simulations = sims;
  out->rhs_evaluations = rhs;
  out->wall_time = rr__plan_wall() - t0;
  return st;
}
