/* test_nlopt.c: the NLopt baselines: every algorithm on a target it can
 * reach (the end position of a known gait, planned from another guess), the
 * result's fields and work counts, determinism of the global algorithms,
 * held parameters and the |A| + |gamma| <= q_max projection, schedules, an
 * unreachable target, bad input and the interrupt flag. */
#include <math.h>
#include <signal.h>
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

static const char *ALGS[] = {"cobyla", "bobyqa", "neldermead", "sbplx", "direct", "crs2", "isres"};
#define NALGS ((int)(sizeof ALGS / sizeof ALGS[0]))

/* the small robot of test_util.h with prescribed joints: ~1 ms a run */
static rr_Model *robot(void) { return tu_rod(RR_DRIVE_PRESCRIBED, 0); }

static rr_GaitParams gait(double A, double w, double b, double g) {
  rr_GaitParams p = {A, w, b, g};
  return p;
}

static rr_PlanProblem problem(const rr_Model *m, rr_GaitParams guess) {
  rr_PlanProblem p;
  memset(&p, 0, sizeof p);
  p.model = m;
  p.gait = guess;
  p.phase0 = 1.0;
  p.target = rr_default_target();
  return p;
}

static rr_PlanOptions options(const char *alg) {
  rr_PlanOptions o = rr_default_plan_options();
  o.horizon = 2.0;
  o.segments = 1;
  o.objective = RR_OBJECTIVE_NONE;
  o.nlopt.maxeval = 400;
  snprintf(o.solver, sizeof o.solver, "nlopt:%s", alg);
  return o;
}

/* the end head pose of a gait over T, at a tight tolerance */
static void end_pose(const rr_Model *m, rr_GaitParams gp, double phase0, double T, double pose[3]) {
  rr_SimOptions so = rr_default_sim_options();
  so.rtol = 1e-10;
  so.atol = 1e-12;
  char err[256];
  rr_Sim *sim = rr_sim_create(m, &so, err, sizeof err);
  assert_non_null(sim);
  rr_Gait g = rr_gait_constant(&gp, phase0);
  double y[6], head[3] = {0, 0, 0};
  assert_int_equal(rr_initial_state(m, &g, 0, head, RR_RATES_ZERO, y, err, sizeof err), RR_OK);
  assert_int_equal(rr_sim_reset(sim, 0, y, &g), RR_OK);
  assert_int_equal(rr_sim_advance(sim, T, y), RR_OK);
  rr_head_pose(m, y, pose);
  rr_sim_destroy(sim);
}

static rr_Status plan(const rr_PlanProblem *p, const rr_PlanOptions *o, rr_PlanResult *r) {
  char err[512] = "";
  rr_Status st = rr_plan(p, o, NULL, NULL, NULL, r, err, sizeof err);
  if (st != RR_OK && st != RR_ERR_INPUT) fail_msg("rr_plan: %s: %s", rr_status_str(st), err);
  return st;
}

/* the position (heading free) reached by (0.6, 3, -1.5, 0.1), from (0.5, 4, -1, 0) */
static void every_algorithm_plans(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.5, 4.0, -1.0, 0.0));
  double pose[3];
  end_pose(m, gait(0.6, 3.0, -1.5, 0.1), p.phase0, 2.0, pose);
  p.target.pose[0] = pose[0];
  p.target.pose[1] = pose[1];
  for (int a = 0; a < NALGS; a++) {
    rr_PlanOptions o = options(ALGS[a]);
    o.nlopt.maxeval = 1500;
    rr_PlanResult r;
    assert_int_equal(plan(&p, &o, &r), RR_OK);
    char want[32];
    snprintf(want, sizeof want, "nlopt:%s", ALGS[a]);
    assert_string_equal(r.solver, want);
    /* the local algorithms reach it; in this budget the global ones (which
     * ignore or barely use the guess) must at least come within 2 cm */
    if (a < 4 ? r.status != RR_PLAN_REACHED : !(r.err_position < 0.02))
      fail_msg("%s: %s: %s", ALGS[a], rr_plan_status_str(r.status), r.message);
    /* a local algorithm stops at a tenth of the tolerance (f <= 1e-8 m^2) */
    if (a < 4 && (strcmp(r.solver_status, "STOPVAL_REACHED") || !(r.solver_objective <= 1e-8)))
      fail_msg("%s: %s, f = %g", ALGS[a], r.solver_status, r.solver_objective);
    if (a < 4) assert_true(r.err_position <= p.target.tol_position);
    /* one simulation per evaluation, and the verification */
    assert_int_equal(r.mode, RR_PLAN_CONSTANT);
    assert_int_equal(r.nnodes, 1);
    /* (CRS2 checks maxeval between its steps and may run over by a few) */
    if (!(r.iterations > 0 && r.iterations <= 1500 + 10))
      fail_msg("%s: %d evaluations for maxeval 1500", ALGS[a], r.iterations);
    assert_true(fabs(r.simulations - (r.iterations + 1)) < 1e-9);
    assert_true(r.rhs_evaluations > 10L * r.iterations);
    assert_true(r.wall_time > 0);
    for (int k = 0; k < 4; k++) {
      const double *v = &r.params[0].amplitude + k;
      assert_true(*v >= o.bounds[k][0] && *v <= o.bounds[k][1]);
    }
    rr_plan_result_free(&r);
  }
  rr_model_destroy(m);
}

/* the same inputs give the same gait, counts and errors (fixed seed) */
static void global_algorithms_are_deterministic(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.1, 1.0, 2.0, 0.4)); /* a poor guess: the draws count */
  p.target.pose[0] = 0.12;
  p.target.pose[1] = 0.01;
  const char *algs[] = {"crs2", "isres", "direct", "cobyla"};
  for (int a = 0; a < 4; a++) {
    rr_PlanOptions o = options(algs[a]);
    o.nlopt.maxeval = 120;
    o.nlopt.seed = 7;
    rr_PlanResult r1, r2;
    assert_int_equal(plan(&p, &o, &r1), RR_OK);
    assert_int_equal(plan(&p, &o, &r2), RR_OK);
    assert_int_equal(r1.iterations, r2.iterations);
    assert_int_equal(r1.rhs_evaluations, r2.rhs_evaluations);
    assert_memory_equal(r1.params, r2.params, sizeof(rr_GaitParams));
    assert_true(r1.err_position == r2.err_position);
    if (!strcmp(algs[a], "crs2")) {
      /* and another seed draws another population */
      rr_PlanResult r3;
      o.nlopt.seed = 8;
      assert_int_equal(plan(&p, &o, &r3), RR_OK);
      assert_true(memcmp(r1.params, r3.params, sizeof(rr_GaitParams)) != 0);
      rr_plan_result_free(&r3);
    }
    rr_plan_result_free(&r1);
    rr_plan_result_free(&r2);
  }
  rr_model_destroy(m);
}

/* lo = hi holds a parameter; A is projected onto A <= q_max - |gamma| */
static void held_parameters_and_projection(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.9, 4.0, -1.0, 0.0));
  p.target.pose[0] = 0.3;
  p.target.pose[1] = 0.0;
  rr_PlanOptions o = options("bobyqa");
  o.nlopt.maxeval = 150;
  o.bounds[1][0] = o.bounds[1][1] = 4.0; /* omega held at 4 */
  o.bounds[3][0] = o.bounds[3][1] = 0.4; /* gamma held at 0.4 */
  o.joint_limit = 1.0;                   /* so A <= 0.6 */
  rr_PlanResult r;
  assert_int_equal(plan(&p, &o, &r), RR_OK);
  assert_true(r.params[0].frequency == 4.0);
  assert_true(r.params[0].offset == 0.4);
  assert_true(r.params[0].amplitude <= 0.6 + 1e-15);
  assert_true(r.iterations > 0);
  rr_plan_result_free(&r);
  /* every parameter held: the one gait there is, simulated once */
  for (int k = 0; k < 4; k++) o.bounds[k][0] = o.bounds[k][1] = (&p.gait.amplitude)[k];
  o.bounds[0][0] = o.bounds[0][1] = 0.5;
  assert_int_equal(plan(&p, &o, &r), RR_OK);
  assert_int_equal(r.iterations, 1);
  assert_true(r.params[0].amplitude == 0.5 && r.params[0].phase_lag == -1.0);
  assert_int_equal(r.status, RR_PLAN_NOT_REACHED);
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* a schedule: 4 variables per node, node times spread over the horizon, the
 * phases the integrals of omega; and a free horizon with the time objective */
static void schedules_and_free_horizon(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.5, 4.0, -1.0, 0.0));
  double pose[3];
  end_pose(m, gait(0.6, 3.0, -1.5, 0.1), p.phase0, 2.0, pose);
  memcpy(p.target.pose, pose, sizeof pose);
  rr_PlanOptions o = options("bobyqa");
  o.mode = RR_PLAN_SCHEDULE;
  o.nodes = 3;
  o.nlopt.maxeval = 1500;
  rr_PlanResult r;
  assert_int_equal(plan(&p, &o, &r), RR_OK);
  if (r.status != RR_PLAN_REACHED) fail_msg("schedule: %s", r.message);
  assert_int_equal(r.mode, RR_PLAN_SCHEDULE);
  assert_int_equal(r.nnodes, 3);
  assert_true(r.times[0] == 0.0 && fabs(r.times[1] - 1.0) < 1e-15 && r.times[2] == 2.0);
  assert_true(r.phases[0] == p.phase0);
  double psi1 = p.phase0 + 0.5 * 1.0 * (r.params[0].frequency + r.params[1].frequency);
  assert_true(fabs(r.phases[1] - psi1) < 1e-12);
  rr_plan_result_free(&r);

  o = options("sbplx");
  o.objective = RR_OBJECTIVE_TIME;
  o.horizon_bounds[0] = 1.0;
  o.horizon_bounds[1] = 3.0;
  o.nlopt.weight_objective = 1e-6;
  o.nlopt.maxeval = 300;
  assert_int_equal(plan(&p, &o, &r), RR_OK);
  assert_true(r.horizon >= 1.0 && r.horizon <= 3.0);
  assert_true(fabs(r.objective - r.horizon) < 1e-15);
  /* with the objective in the cost there is no early stop */
  assert_string_not_equal(r.solver_status, "STOPVAL_REACHED");
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* too far for 2 s: not reached, never a success */
static void unreachable_is_not_reached(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.5, 4.0, -1.0, 0.0));
  p.target.pose[0] = 4.0;
  p.target.pose[1] = 0.0;
  for (int a = 0; a < NALGS; a++) {
    rr_PlanOptions o = options(ALGS[a]);
    o.nlopt.maxeval = 60;
    o.starts = 2;
    rr_PlanResult r;
    assert_int_equal(plan(&p, &o, &r), RR_OK);
    assert_int_equal(r.status, RR_PLAN_NOT_REACHED);
    assert_true(r.err_position > 1.0);
    assert_int_equal(r.starts, 2);
    assert_true(r.start == 0 || r.start == 1);
    assert_true(r.simulations > r.iterations); /* both starts counted */
    assert_non_null(strstr(r.message, "misses the target"));
    rr_plan_result_free(&r);
  }
  rr_model_destroy(m);
}

static void bad_input(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.5, 4.0, -1.0, 0.0));
  p.target.pose[0] = 0.1;
  p.target.pose[2] = 0.0;
  char err[512];
  rr_PlanResult r;
  rr_PlanOptions o = options("simplex");
  assert_int_equal(rr_plan_options_check(&o, NULL, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "nlopt:simplex"));
  assert_non_null(strstr(err, "cobyla"));
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  o = options("cobyla");
  o.torque_limit = 1.0;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "torque_limit"));
  o = options("cobyla");
  o.nlopt.weight_heading = 0; /* a heading target with no weight on it */
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "weight_heading"));
  rr_model_destroy(m);
}

/* progress reports come, and a raised flag stops the run */
static int count_reports(const rr_PlanProgress *pr, void *user) {
  int *n = user;
  (*n)++;
  assert_true(pr->iteration >= 1 && pr->elapsed >= 0);
  return 0;
}

static void progress_and_interrupt(void **state) {
  (void)state;
  rr_Model *m = robot();
  rr_PlanProblem p = problem(m, gait(0.5, 4.0, -1.0, 0.0));
  p.target.pose[0] = 4.0;
  rr_PlanOptions o = options("neldermead");
  o.nlopt.maxeval = 120;
  rr_PlanResult r;
  char err[512];
  int n = 0;
  assert_int_equal(rr_plan(&p, &o, count_reports, &n, NULL, &r, err, sizeof err), RR_OK);
  assert_true(n >= 3); /* the first evaluation, then every 50 */
  rr_plan_result_free(&r);
  volatile sig_atomic_t flag = 1;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, &flag, &r, err, sizeof err), RR_ERR_INTERRUPTED);
  rr_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_algorithm_plans),
      cmocka_unit_test(global_algorithms_are_deterministic),
      cmocka_unit_test(held_parameters_and_projection),
      cmocka_unit_test(schedules_and_free_horizon),
      cmocka_unit_test(unreachable_is_not_reached),
      cmocka_unit_test(bad_input),
      cmocka_unit_test(progress_and_interrupt),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
