/* plan_common.c: what every planner shares: the verification of a returned
 * gait, the initial guesses, and building and comparing results. Below both
 * the Ipopt planner (plan_ipopt.c) and the NLopt baseline (solve_nlopt.c);
 * it calls neither, nor the dispatcher (plan.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "plan_impl.h"
#include "rootless/replay.h"
#include "rr_math.h"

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
  free(r->history);
  r->params = NULL;
  r->times = r->phases = NULL;
  r->history = NULL;
  r->nhistory = 0;
}

rr_Gait rr_plan_result_gait(const rr_PlanResult *r) {
  rr_Gait g = {r->nnodes, r->times, r->params, r->phase0, NULL, 0};
  if (r->nnodes == 1) g = rr_gait_constant(&r->params[0], r->phase0);
  return g;
}

double rr__plan_wall(void) {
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

rr_SimOptions rr__plan_sim_options(const rr_PlanProblem *prob, double rtol, double atol) {
  rr_SimOptions so = prob->sim ? *prob->sim : rr_default_sim_options();
  so.rtol = rtol;
  so.atol = atol;
  return so;
}

rr_ReplayOptions rr_plan_replay_options(const rr_PlanProblem *prob, const rr_PlanOptions *opt) {
  rr_ReplayOptions o;
  memset(&o, 0, sizeof o);
  o.sim = rr__plan_sim_options(prob, opt->verify_rtol, opt->verify_atol);
  o.energy_smoothing = opt->energy_smoothing;
  /* the torques along the way, sampled finer than the trajectory CSV's
   * default output step: the torque limit is a constraint at the nodes only */
  o.torque_samples = RR_PLAN_TORQUE_SAMPLES;
  o.torque_step = RR_PLAN_TORQUE_STEP;
  return o;
}

rr_Status rr__plan_verify(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                          rr_PlanResult *r, const volatile sig_atomic_t *interrupt, char *err,
                          size_t errlen) {
  rr_ReplayOptions ro = rr_plan_replay_options(prob, opt);
  rr_Gait g = rr_plan_result_gait(r);
  rr_ReplayResult v;
  rr_Status st = rr_replay(prob->model, &g, r->horizon, prob->head, prob->nominal_rates, &ro, NULL,
                           NULL, interrupt, &v, err, errlen);
  r->peak_torque = v.peak_torque;
  r->peak_torque_time = v.peak_torque_time;
  r->peak_torque_joint = v.peak_torque_joint;
  if (st != RR_OK) return st;
  /* a pose or objective that is not a number would compare as no better
   * and no worse than any other (rr__plan_better): a failure, said so */
  for (int i = 0; i < 3; i++)
    if (!isfinite(v.head[i]) || (i < 2 && !isfinite(v.com[i]))) {
      snprintf(err, errlen, "the verification run ended at a non-finite pose");
      return RR_ERR_NONFINITE;
    }
  if (!isfinite(v.quad[RR_QUAD_EFFORT]) || !isfinite(v.quad[RR_QUAD_ENERGY])) {
    snprintf(err, errlen, "the verification run gave a non-finite effort or energy");
    return RR_ERR_NONFINITE;
  }
  memcpy(r->head, v.head, sizeof r->head);
  memcpy(r->com, v.com, sizeof r->com);
  r->objective = opt->objective == RR_OBJECTIVE_EFFORT   ? v.quad[RR_QUAD_EFFORT]
                 : opt->objective == RR_OBJECTIVE_ENERGY ? v.quad[RR_QUAD_ENERGY]
                 : opt->objective == RR_OBJECTIVE_TIME   ? r->horizon
                                                         : 0.0;
  int com = prob->target.point == RR_TARGET_COM;
  r->reached[0] = com ? r->com[0] : r->head[0];
  r->reached[1] = com ? r->com[1] : r->head[1];
  r->reached[2] = r->head[2];
  rr__plan_errors(&prob->target, r->reached, &r->err_position, &r->err_heading);
  r->simulations += 1.0;
  r->rhs_evaluations += v.stats.rhs_evals + v.stats.tangent_evals;
  return RR_OK;
}

int rr__plan_verified(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanResult *r,
                      const volatile sig_atomic_t *interrupt, const char *gait, const char *note,
                      char *why, size_t whylen, rr_Status *st) {
  char verr[512] = "";
  *st = rr__plan_verify(prob, opt, r, interrupt, verr, sizeof verr);
  if (*st == RR_OK) return 1;
  if (*st == RR_ERR_INTERRUPTED) return 0;
  *st = RR_OK;
  if (!why) {
    r->status = RR_PLAN_FAILED;
    why = r->message;
    whylen = sizeof r->message;
  }
  snprintf(why, whylen, "the verification run of the %s failed: %.*s%s%s%s", gait, note ? 280 : 400,
           verr, note ? " (" : "", note ? note : "", note ? ")" : "");
  return 0;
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

int rr__plan_result_alloc(rr_PlanResult *r, int nnodes) {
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


void rr__plan_result_blank(rr_PlanResult *r) {
  memset(r, 0, sizeof *r);
  r->status = RR_PLAN_FAILED;
  r->jacobian_check = -1;
}

void rr__plan_take(rr_PlanResult *dst, rr_PlanResult *src) {
  rr_plan_result_free(dst);
  *dst = *src;
  memset(src, 0, sizeof *src);
}

