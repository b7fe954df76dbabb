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
#include "rootless/dynamics.h"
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
  r->params = NULL;
  r->times = r->phases = NULL;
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


void rr__plan_take(rr_PlanResult *dst, rr_PlanResult *src) {
  rr_plan_result_free(dst);
  *dst = *src;
  memset(src, 0, sizeof *src);
}

