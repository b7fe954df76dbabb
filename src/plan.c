/* plan.c: rr_plan, the dispatcher: the plan options (defaults and checks),
 * then the Ipopt planner (plan_ipopt.c) or the NLopt baseline
 * (solve_nlopt.c). What the two share is in plan_common.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_impl.h"
#include "rr_math.h"
#include "schedule_impl.h"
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
  o.newton = 1;
  o.polish = RR_POLISH_DESCENT;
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
  /* the torque limit's checks sit on the segment boundaries: as many as
   * before auto was the default */
  if (o->torque_limit > 0) return RR_PLAN_AUTO_SCHEDULE_SEGMENTS;
  double T = o->objective == RR_OBJECTIVE_TIME ? o->horizon_bounds[1] : o->horizon;
  /* a schedule's nodes need not be segment boundaries: over one segment
   * (RR_PLAN_AUTO_SCHEDULE_NODES of them) it reached problems/far's targets
   * in schedule mode where ten segments stalled (results/BENCHMARKS.md) */
  if (!(T > RR_PLAN_AUTO_SINGLE_HORIZON)) return 1;
  if (o->mode == RR_PLAN_SCHEDULE) return RR_PLAN_AUTO_SCHEDULE_SEGMENTS;
  double S = ceil(T / RR_PLAN_AUTO_SINGLE_HORIZON);
  return S < 1000 ? (int)S : 1000;
}

rr_PlanOptions rr_plan_resolved(const rr_PlanOptions *o) {
  rr_PlanOptions r = *o;
  if (r.segments == RR_PLAN_SEGMENTS_AUTO) {
    r.segments = rr_plan_auto_segments(o);
    if (r.mode == RR_PLAN_SCHEDULE && r.segments == 1 && r.nodes == 0) r.nodes = RR_PLAN_AUTO_SCHEDULE_NODES;
  }
  return r;
}

int rr_plan_nodes(const rr_PlanOptions *o) {
  const rr_PlanOptions r = rr_plan_resolved(o);
  return rr__schedule_nodes(&r);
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
    if (err && errlen) snprintf(err, errlen, __VA_ARGS__);     \
    return RR_ERR_INPUT;                                       \
  } while (0)

rr_Status rr_plan_options_check(const rr_PlanOptions *o, const rr_Target *t, char *err,
                                size_t errlen) {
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
  if (o->polish < RR_POLISH_DESCENT || o->polish > RR_POLISH_IPOPT) FAIL("plan.polish: must be descent or ipopt");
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


rr_Status rr_plan(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                  void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                  char *err, size_t errlen) {
  char dummy[8]; /* err may be NULL: the planners below write to a buffer */
  if (!err || !errlen) {
    err = dummy;
    errlen = sizeof dummy;
  }
  rr__plan_result_blank(out); /* an error return leaves no reach behind */
  err[0] = '\0';
  rr_Status st = rr_plan_options_check(opt, &prob->target, err, errlen);
  if (st != RR_OK) return st;
  if (prob->nmap_motions < 0 || (prob->nmap_motions > 0 && !prob->map_motions)) {
    snprintf(err, errlen, "map_motions: NULL with nmap_motions %d", prob->nmap_motions);
    return RR_ERR_INPUT;
  }
  /* plan.segments auto (and a schedule's nodes with it), resolved once:
   * every layer below sees a count */
  rr_PlanOptions resolved = rr_plan_resolved(opt);
  if (strcmp(opt->solver, "ipopt") != 0)
    st = rr__plan_nlopt(prob, &resolved, cb, user, interrupt, out, err, errlen);
  else
    st = rr__plan_ipopt(prob, &resolved, cb, user, interrupt, out, err, errlen);
  out->segments = resolved.segments;
  /* a stop asked for while the last start ended, or a fallback skipped for
   * it: the plan is what was done by then, said to be partial */
  if (st == RR_OK && interrupt && *interrupt) {
    st = RR_ERR_INTERRUPTED;
    snprintf(err, errlen, "interrupted");
  }
  return st;
}
