/* test_plan.c: the planner: its whole constraint Jacobian and objective
 * gradient against central differences (every transcription variant), a
 * target it must reach (the end pose of a known gait, planned from another
 * guess), a target it cannot reach, the verdict on a gait whose verification
 * run fails, the result file round trip, and the solver history a result
 * records (every start's, bounded). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "rootless/dynamics.h"
#include "rootless/plan.h"
#include "rootless/result.h"
#include "plan_impl.h"
#include "plan_history.h"
#include "test_util.h"

static rr_PlanProblem problem(const rr_Model *m) {
  rr_PlanProblem p;
  memset(&p, 0, sizeof p);
  p.model = m;
  p.gait.amplitude = 0.5;
  p.gait.frequency = 6.0;
  p.gait.phase_lag = -1.0;
  p.gait.offset = 0.05;
  p.phase0 = 0.3;
  p.target = rr_default_target();
  return p;
}

static rr_PlanOptions quick_options(void) {
  rr_PlanOptions o = rr_default_plan_options();
  o.horizon = 1.5;
  o.segments = 1;
  return o;
}

/* a target the problem's own gait reaches over o's horizon, to be planned
 * from another guess (A 0.4, beta -0.8) */
static rr_PlanProblem reachable(const rr_Model *m, const rr_PlanOptions *o) {
  rr_PlanProblem p = problem(m);
  tu_end_pose(&p, &p.gait, o->horizon, p.target.pose);
  p.gait.amplitude = 0.4;
  p.gait.phase_lag = -0.8;
  return p;
}

/* the largest |tau_j| of gait p->gait over [0, T], sampled every dt
 * independently of the planner: a compliant 5-link robot (10 states) */
static double peak_torque_of(const rr_PlanProblem *p, double T, double dt) {
  rr_Gait g = rr_gait_constant(&p->gait, p->phase0);
  double y[14], ref[4], refd[4], tau[4], peak = 0;
  rr_Sim *sim = tu_start_sim(p, &g, y);
  for (double t = 0; t <= T + 1e-12; t += dt) {
    if (t > 0) assert_int_equal(rr_sim_advance(sim, t, y), RR_OK);
    rr_gait_reference(&g, t, 4, ref, refd, NULL);
    rr_drive_torques(p->model, y + 3, y + 7 + 3, ref, refd, tau);
    for (int j = 0; j < 4; j++) peak = fmax(peak, fabs(tau[j]));
  }
  rr_sim_destroy(sim);
  return peak;
}

static void check_derivatives(rr_PlanProblem *p, rr_PlanOptions *o, const char *what) {
  rr_PlanResult r;
  char err[512];
  o->derivative_check = 1;
  rr_SolverOption one = {"max_iter", RR_OPT_INTEGER, 0, 0, ""};
  o->ipopt.n = 1;
  o->ipopt.items = &one; /* the check is at the guess: no need to solve */
  assert_int_equal(rr_plan(p, o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  if (!(r.jacobian_check >= 0 && r.jacobian_check < 1e-4))
    fail_msg("%s: Jacobian and gradient differ from central differences by %.3g", what,
             r.jacobian_check);
  rr_plan_result_free(&r);
}

static void test_derivatives(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  p.target.pose[0] = 0.2;
  p.target.pose[1] = 0.05;
  p.target.pose[2] = 0.3;
  rr_PlanOptions o = quick_options();
  check_derivatives(&p, &o, "constant, single shooting");
  o = quick_options();
  o.segments = 3;
  o.torque_limit = 5.0;
  check_derivatives(&p, &o, "constant, 3 segments, torque limits");
  o = quick_options();
  o.segments = 3;
  o.mode = RR_PLAN_SCHEDULE;
  o.objective = RR_OBJECTIVE_ENERGY;
  /* this small robot's joint powers are ~1 W: a 1e-2 W smoothing of max(P, 0)
   * is a near-kink that differences resolve only to ~5e-5 */
  o.energy_smoothing = 1.0;
  check_derivatives(&p, &o, "schedule, 3 segments, energy");
  o = quick_options();
  o.mode = RR_PLAN_SCHEDULE;
  o.nodes = 3;
  check_derivatives(&p, &o, "schedule in one segment, 3 nodes");
  o = quick_options();
  o.segments = 2;
  o.objective = RR_OBJECTIVE_TIME;
  o.horizon_bounds[0] = 0.5;
  o.horizon_bounds[1] = 3.0;
  check_derivatives(&p, &o, "free horizon, 2 segments");
  p.target.point = RR_TARGET_COM;
  o = quick_options();
  o.segments = 2;
  check_derivatives(&p, &o, "centre of mass target");
  p.nominal_rates = RR_RATES_MOMENTUM_FREE;
  check_derivatives(&p, &o, "momentum-free start");
  /* a single-shooting schedule of more than two nodes from a momentum-free
   * start: the initial state's differences perturb every node (they were
   * copied into room for two) */
  o = quick_options();
  o.mode = RR_PLAN_SCHEDULE;
  o.nodes = 4;
  check_derivatives(&p, &o, "momentum-free start, schedule in one segment, 4 nodes");
  rr_model_destroy(m);

  m = tu_rod(RR_DRIVE_PRESCRIBED, 1);
  p = problem(m);
  p.target.pose[0] = 0.2;
  p.target.pose[1] = 0.05;
  p.target.point = RR_TARGET_COM;
  o = quick_options();
  o.segments = 2;
  check_derivatives(&p, &o, "prescribed drive, centre of mass");
  rr_model_destroy(m);
}

/* the objective at iteration 0 of each start (the guess's own value) */
typedef struct FirstObjectives {
  double obj[8];
} FirstObjectives;

static int record_first(const rr_PlanProgress *pr, void *user) {
  FirstObjectives *f = user;
  if (pr->iteration == 0 && pr->start >= 0 && pr->start < 8) f->obj[pr->start] = pr->objective;
  return 0;
}

/* A warm start is start 0 and moves the rest one on: start 1 is then the
 * problem's own gait (a fallback when the warm gait is far off), start 2
 * the first Halton guess. Compared by each start's objective at its guess. */
static void test_warm_start_order(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = quick_options();
  tu_end_pose(&p, &p.gait, o.horizon, p.target.pose);
  rr_SolverOption none = {"max_iter", RR_OPT_INTEGER, 0, 0, ""};
  o.ipopt.n = 1;
  o.ipopt.items = &none;
  o.threads = 1; /* one process: every start's progress reaches the callback */
  o.starts = 2;
  o.newton = 0; /* start 0 goes to Ipopt too, not to the Gauss-Newton correction */
  FirstObjectives cold = {{0}}, warm = {{0}};
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, record_first, &cold, NULL, &r, err, sizeof err), RR_OK);
  rr_plan_result_free(&r);
  rr_GaitParams far = {0.05, 0.5, 1.5, -0.4};
  p.warm_params = &far;
  p.warm_nnodes = 1;
  o.starts = 3;
  assert_int_equal(rr_plan(&p, &o, record_first, &warm, NULL, &r, err, sizeof err), RR_OK);
  rr_plan_result_free(&r);
  int first = cold.obj[0] != 0 ? 0 : 1; /* progress counts starts from 0 or 1 */
  assert_true(cold.obj[first] > 0 && cold.obj[first + 1] > 0 && warm.obj[first] > 0);
  assert_true(fabs(warm.obj[first] - cold.obj[first]) > 1e-6 * cold.obj[first]);
  assert_true(fabs(warm.obj[first + 1] - cold.obj[first]) <= 1e-12 * cold.obj[first]);
  assert_true(fabs(warm.obj[first + 2] - cold.obj[first + 1]) <= 1e-12 * cold.obj[first + 1]);
  rr_model_destroy(m);
}

static void test_reaches_target(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanOptions o = quick_options();
  /* a target the problem's gait reaches, planned from a different guess */
  rr_PlanProblem p = reachable(m, &o);
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  if (r.status != RR_PLAN_REACHED)
    fail_msg("status %s: %s", rr_plan_status_str(r.status), r.message);
  assert_true(r.err_position <= p.target.tol_position);
  assert_true(r.err_heading <= p.target.tol_heading);
  /* the reported gait, simulated independently, lands where the result says */
  rr_PlanProblem q = p;
  q.gait = r.params[0];
  double again[3];
  tu_end_pose(&q, &q.gait, r.horizon, again);
  assert_true(hypot(again[0] - p.target.pose[0], again[1] - p.target.pose[1]) <= p.target.tol_position);
  assert_true(fabs(again[0] - r.head[0]) < 1e-8 && fabs(again[1] - r.head[1]) < 1e-8);
  assert_true(r.iterations > 0 && r.simulations > 0 && r.rhs_evaluations > 0);
  /* the verification's peak |tau_j| is the trajectory's, not the last node's */
  double peak = peak_torque_of(&q, r.horizon, 1e-3);
  assert_true(r.peak_torque_joint >= 1 && r.peak_torque_joint <= 4);
  assert_true(r.peak_torque_time >= 0 && r.peak_torque_time <= r.horizon);
  if (!(fabs(r.peak_torque - peak) <= 1e-3 * peak))
    fail_msg("peak torque %.9g, sampled independently %.9g", r.peak_torque, peak);
  rr_plan_result_free(&r);

  /* a torque limit the end node meets but the motion does not: the node
   * constraint holds at T only (one segment), so the plan must not count */
  p.gait.amplitude = 0.4;
  p.gait.phase_lag = -0.8;
  o.torque_limit = 0.9 * peak;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  /* (it finds a gait that reaches with the end torque within the limit,
   * peaking at 0.0197 N m against 0.0177 at t = 0.18 s) */
  if (r.status == RR_PLAN_REACHED)
    fail_msg("reached with |tau| %.6g against the limit %.6g: %s", r.peak_torque, o.torque_limit, r.message);
  assert_true(r.peak_torque > o.torque_limit * (1 + RR_PLAN_TORQUE_SLACK));
  assert_true(r.err_position <= p.target.tol_position && r.err_heading <= p.target.tol_heading);
  assert_non_null(strstr(r.message, "holds only at the shooting nodes"));
  assert_non_null(strstr(r.message, "plan.segments"));
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* A warm start from a plan to a nearby target lands by Gauss-Newton steps
 * on the terminal constraints: at most 6 simulations, the verification
 * included (issue 14.3); the full solve from the same warm start takes more. */
static void test_warm_newton(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanOptions o = quick_options();
  rr_PlanProblem p = reachable(m, &o);
  rr_PlanResult cold, r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &cold, err, sizeof err), RR_OK);
  assert_int_equal(cold.status, RR_PLAN_REACHED);
  /* 4 mm and 3 mm away (the robot crawls ~0.1 m in the horizon) */
  p.target.pose[0] += 0.004;
  p.target.pose[1] -= 0.003;
  p.warm_params = cold.params;
  p.warm_nnodes = cold.nnodes;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  if (r.status != RR_PLAN_REACHED) fail_msg("warm: %s", r.message);
  assert_string_equal(r.solver_status, "Newton_Converged");
  if (!(r.simulations <= 6)) fail_msg("warm start: %g simulations", r.simulations);
  assert_true(r.iterations >= 1 && r.err_position <= p.target.tol_position);
  double newton_sims = r.simulations;
  rr_plan_result_free(&r);
  o.newton = 0;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_equal(r.status, RR_PLAN_REACHED);
  assert_string_not_equal(r.solver_status, "Newton_Converged");
  assert_true(r.simulations > newton_sims);
  rr_plan_result_free(&r);
  rr_plan_result_free(&cold);
  rr_model_destroy(m);
}

/* A plan without an objective tries the correction from its own guess
 * first: a reach needs nothing else (issue 14.2); plan.newton false is
 * Ipopt alone, as before. */
static void test_reach_newton(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = quick_options();
  o.objective = RR_OBJECTIVE_NONE;
  tu_end_pose(&p, &p.gait, o.horizon, p.target.pose);
  p.gait.amplitude = 0.45;
  p.gait.phase_lag = -0.9;
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  if (r.status != RR_PLAN_REACHED) fail_msg("reach: %s", r.message);
  assert_string_equal(r.solver_status, "Newton_Converged");
  assert_non_null(strstr(r.message, "initial guess corrected"));
  assert_true(r.err_position <= p.target.tol_position && r.objective == 0);
  rr_plan_result_free(&r);
  o.newton = 0;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_equal(r.status, RR_PLAN_REACHED);
  assert_string_not_equal(r.solver_status, "Newton_Converged");
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* When the correction cannot land (here: a target out of reach), the full
 * solve takes over from the warm start and says so. */
static void test_warm_newton_fallback(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = quick_options();
  p.target.pose[0] = 5.0;
  p.target.pose[1] = 0.0;
  rr_GaitParams warm = p.gait;
  p.warm_params = &warm;
  p.warm_nnodes = 1;
  rr_SolverOption cap = {"max_iter", RR_OPT_INTEGER, 0, 30, ""};
  o.ipopt.n = 1;
  o.ipopt.items = &cap;
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_not_equal(r.status, RR_PLAN_REACHED);
  assert_string_not_equal(r.solver_status, "Newton_Converged");
  assert_true(r.iterations > 0);
  /* the Newton trials are counted too: more than Ipopt's own iterations */
  assert_true(r.simulations > r.iterations);
  rr_plan_result_free(&r);

  rr_model_destroy(m);
}

static void test_unreachable(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = quick_options();
  /* 5 m in 1.5 s: far beyond anything a 0.5 m robot can crawl */
  p.target.pose[0] = 5.0;
  p.target.pose[1] = 0.0;
  rr_SolverOption cap = {"max_iter", RR_OPT_INTEGER, 0, 60, ""};
  o.ipopt.n = 1;
  o.ipopt.items = &cap;
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_not_equal(r.status, RR_PLAN_REACHED);
  assert_true(r.err_position > 1.0);
  assert_non_null(strstr(r.message, "beyond reach")); /* plan.guess auto: the map's verdict */
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* rr__plan_verified: a verification run that fails (three steps allowed)
 * is r's verdict "failed" with the words every planner uses, or only words
 * in the caller's buffer; a run that succeeds says nothing */
static void test_verification_verdict(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = quick_options();
  rr_SimOptions few = rr_default_sim_options();
  few.max_steps = 3;
  p.sim = &few;
  rr_PlanResult r;
  memset(&r, 0, sizeof r);
  assert_true(rr__plan_result_alloc(&r, 1));
  r.params[0] = p.gait;
  r.phases[0] = r.phase0 = p.phase0;
  r.horizon = o.horizon;
  r.mode = RR_PLAN_CONSTANT;
  const char *words = "the verification run of the returned gait failed: ";
  rr_Status st = RR_ERR_SOLVER;
  r.status = RR_PLAN_REACHED;
  assert_int_equal(rr__plan_verified(&p, &o, &r, NULL, "returned gait", NULL, NULL, 0, &st), 0);
  assert_int_equal(st, RR_OK);
  assert_int_equal(r.status, RR_PLAN_FAILED);
  assert_int_equal(strncmp(r.message, words, strlen(words)), 0);
  assert_true(strlen(r.message) > strlen(words));
  char plain[512];
  snprintf(plain, sizeof plain, "%s", r.message);
  /* a note follows the error in parentheses */
  assert_int_equal(rr__plan_verified(&p, &o, &r, NULL, "returned gait", "NLopt x", NULL, 0, &st), 0);
  size_t n = strlen(r.message);
  assert_true(n > 10 && strcmp(r.message + n - 10, " (NLopt x)") == 0);
  assert_int_equal(strncmp(r.message, plain, strlen(plain)), 0); /* the same words before it */
  assert_int_equal(n, strlen(plain) + 10);
  /* words to a buffer of the caller's leave r's status and message alone */
  char why[300] = "";
  r.status = RR_PLAN_REACHED;
  snprintf(r.message, sizeof r.message, "kept");
  assert_int_equal(rr__plan_verified(&p, &o, &r, NULL, "corrected gait", NULL, why, sizeof why, &st), 0);
  assert_int_equal(st, RR_OK);
  assert_int_equal(r.status, RR_PLAN_REACHED);
  assert_string_equal(r.message, "kept");
  assert_non_null(strstr(why, "the verification run of the corrected gait failed: "));
  /* the integrator's default steps: verified, nothing said */
  p.sim = NULL;
  why[0] = '\0';
  assert_int_equal(rr__plan_verified(&p, &o, &r, NULL, "corrected gait", NULL, why, sizeof why, &st), 1);
  assert_int_equal(st, RR_OK);
  assert_string_equal(why, "");
  assert_string_equal(r.message, "kept");
  assert_true(isfinite(r.err_position) && r.simulations == 1.0);
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

static void test_bad_options(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = quick_options();
  rr_PlanResult r;
  char err[512];
  /* no target at all */
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "target.pose"));
  p.target.pose[0] = INFINITY;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  p.target.pose[0] = 0.1;
  o.bounds[1][0] = 5;
  o.bounds[1][1] = 1;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "plan.bounds.frequency"));
  o = quick_options();
  rr_SolverOption bogus = {"no_such_option", RR_OPT_NUMBER, 1.0, 0, ""};
  o.ipopt.n = 1;
  o.ipopt.items = &bogus;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "plan.ipopt.no_such_option"));
  rr_model_destroy(m);
}

static void test_result_round_trip(void **state) {
  (void)state;
  rr_PlanResult r;
  memset(&r, 0, sizeof r);
  rr_GaitParams nodes[3] = {{0.1, 2, -1, 0.0}, {0.2, 3, -1.1, 0.1}, {0.3, 4, -1.2, -0.1}};
  double times[3] = {0, 1, 2}, phases[3] = {0.5, 3.0, 6.5};
  r.params = nodes;
  r.times = times;
  r.phases = phases;
  r.nnodes = 3;
  r.phase0 = 0.5;
  r.horizon = 2;
  r.status = RR_PLAN_NOT_REACHED;
  r.err_position = 0.25;
  r.simulations = 637.00000000007636; /* a sum of segment shares */
  r.peak_torque = 0.25;
  r.peak_torque_time = 3.5;
  r.peak_torque_joint = 4;
  snprintf(r.solver, sizeof r.solver, "ipopt");
  FILE *f = tmpfile();
  assert_int_equal(rr_result_write_json(&r, NULL, 0, f), RR_OK);
  long len = ftell(f);
  rewind(f);
  char *text = calloc((size_t)len + 1, 1);
  assert_int_equal(fread(text, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  /* horizon equivalents without the summation's noise; the peak torque kept */
  if (!strstr(text, "\"simulations\":\t637,")) fail_msg("simulations written as: %.80s", strstr(text, "\"simulations\""));
  assert_non_null(strstr(text, "\"peak_torque\":\t{"));
  assert_non_null(strstr(text, "\"joint\":\t4"));
  rr_PlanResult back;
  char err[256];
  assert_int_equal(rr_result_parse_json(text, "mem", &back, err, sizeof err), RR_OK);
  assert_int_equal(back.nnodes, 3);
  assert_int_equal(back.status, RR_PLAN_NOT_REACHED);
  for (int i = 0; i < 3; i++) {
    assert_true(back.params[i].amplitude == nodes[i].amplitude);
    assert_true(back.params[i].frequency == nodes[i].frequency);
    assert_true(back.times[i] == times[i] && back.phases[i] == phases[i]);
  }
  assert_true(back.horizon == 2 && back.err_position == 0.25);
  rr_plan_result_free(&back);
  free(text);
  /* and a malformed one says which field */
  assert_int_equal(rr_result_parse_json("{\"gait\": {\"mode\": \"constant\", \"phase0\": 0, "
                                        "\"amplitude\": \"big\"}}",
                                        "mem", &back, err, sizeof err),
                   RR_ERR_INPUT);
  assert_non_null(strstr(err, "gait.amplitude"));
}


/* --- the solver history --------------------------------------------------------- */

/* every progress report of a plan, as the history would hold it */
typedef struct Reports {
  int n;
  rr_PlanIterate it[512];
} Reports;

static int record_all(const rr_PlanProgress *pr, void *user) {
  Reports *rp = user;
  if (rp->n < 512) rp->it[rp->n++] = (rr_PlanIterate){pr->start, 0, pr->iteration, pr->objective,
                                                       pr->infeasibility};
  return 0;
}

/* The history of start k in r: its entries, each start's one run of
 * entries, iterations 0, 1, 2, ... (Ipopt's every iteration) */
static int start_history(const rr_PlanResult *r, int k, const rr_PlanIterate **first) {
  int n = 0;
  *first = NULL;
  for (int i = 0; i < r->nhistory; i++) {
    if (r->history[i].start != k) continue;
    if (!*first) *first = &r->history[i];
    if (&r->history[i] != *first + n) fail_msg("start %d: its history is not in one run", k);
    if (r->history[i].iteration != n || r->history[i].phase != 0)
      fail_msg("start %d: entry %d is iteration %d (phase %d)", k, n, r->history[i].iteration,
               r->history[i].phase);
    n++;
  }
  return n;
}

/* Ipopt, one start and two in worker processes: the history holds every
 * iteration of every start, equal to what the progress callback saw; its
 * last entry of the winning start is the result's iterations and the
 * objective Ipopt reported, its violation down from the guess's (inf_pr is
 * Ipopt's scaled violation of its slack form, not the verified error, so
 * within 10 times constr_viol_tol, 1e-4, not 1). */
static void test_history_ipopt(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanOptions o = quick_options();
  rr_PlanProblem p = reachable(m, &o);
  char err[512];
  for (int starts = 1; starts <= 2; starts++) {
    o.starts = starts;
    o.threads = 2; /* two starts: each in a worker process (plan_starts.c) */
    Reports seen = {0};
    rr_PlanResult r;
    assert_int_equal(rr_plan(&p, &o, record_all, &seen, NULL, &r, err, sizeof err), RR_OK);
    if (r.status != RR_PLAN_REACHED) fail_msg("%d starts: %s", starts, r.message);
    assert_string_equal(r.solver_status, "Solve_Succeeded");
    assert_int_equal(r.starts, starts);
    /* the callback's reports, start by start, are the history */
    int total = 0;
    for (int k = 0; k < starts; k++) {
      const rr_PlanIterate *h;
      int n = start_history(&r, k, &h);
      if (n < 2) fail_msg("%d starts: start %d has %d history entries", starts, k, n);
      total += n;
      int j = 0;
      for (int i = 0; i < seen.n; i++) {
        if (seen.it[i].start != k) continue;
        assert_true(j < n);
        assert_int_equal(seen.it[i].iteration, h[j].iteration);
        assert_true(seen.it[i].objective == h[j].objective);
        assert_true(seen.it[i].infeasibility == h[j].infeasibility);
        j++;
      }
      assert_int_equal(j, n);
      if (k != r.start) continue;
      const rr_PlanIterate *last = &h[n - 1];
      assert_int_equal(last->iteration, r.iterations);
      if (!(last->objective == r.solver_objective))
        fail_msg("last objective %.17g, Ipopt's %.17g", last->objective, r.solver_objective);
      if (!(last->infeasibility <= 1e-3 && last->infeasibility < h[0].infeasibility))
        fail_msg("last violation %g, first %g", last->infeasibility, h[0].infeasibility);
    }
    assert_int_equal(total, r.nhistory);
    rr_plan_result_free(&r);
    assert_null(r.history);
  }
  rr_model_destroy(m);
}

/* The caller's interrupt flag, set from the progress callback at the first
 * report of a start in a worker process. */
static volatile sig_atomic_t interrupted_flag;

static int interrupt_at_first(const rr_PlanProgress *pr, void *user) {
  (void)pr;
  (void)user;
  interrupted_flag = 1;
  return 0;
}

/* Starts in two worker processes, interrupted at the first report: the
 * pool stops the two running (SIGTERM, which ends them here: no handler)
 * and, of three, never hands out the third. No start finished: the plan
 * must say it was interrupted and must not report a reach (a slot left
 * zeroed, or a blank result, reads as RR_PLAN_REACHED, 0). */
static void test_interrupted_starts(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanOptions o = quick_options();
  rr_PlanProblem p = reachable(m, &o);
  for (int starts = 2; starts <= 3; starts++) {
    o.starts = starts;
    o.threads = 2;
    interrupted_flag = 0;
    rr_PlanResult r;
    char err[512] = "";
    rr_Status st =
        rr_plan(&p, &o, interrupt_at_first, NULL, &interrupted_flag, &r, err, sizeof err);
    assert_int_equal(interrupted_flag, 1);
    if (st != RR_ERR_INTERRUPTED)
      fail_msg("%d starts: status %d (%s), plan status %d: %s", starts, st, rr_status_str(st),
               r.status, r.message);
    /* each slot says why: killed by the interrupt's SIGTERM, or never run */
    if (!strstr(err, "stopped by the interrupt") && !strstr(err, "not run"))
      fail_msg("%d starts: error message: %s", starts, err);
    if (r.status == RR_PLAN_REACHED) fail_msg("%d starts: reported reached", starts);
    assert_null(r.params);
    rr_plan_result_free(&r);
  }
  rr_model_destroy(m);
}

/* NLopt: every improvement of the cost, then the last evaluation, so the
 * last entry is the result's evaluations and best cost. */
static void test_history_nlopt(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanOptions o = quick_options();
  rr_PlanProblem p = reachable(m, &o);
  snprintf(o.solver, sizeof o.solver, "nlopt:cobyla");
  o.nlopt.maxeval = 40;
  o.starts = 2;
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  int seen[2] = {0, 0};
  for (int i = 0; i < r.nhistory; i++) {
    const rr_PlanIterate *h = &r.history[i];
    assert_true(h->start == 0 || h->start == 1);
    if (i > 0 && h[-1].start == h->start) {
      assert_true(h->iteration > h[-1].iteration);
      assert_true(h->objective <= h[-1].objective); /* improvements only */
    } else {
      assert_int_equal(h->start, i == 0 ? 0 : 1); /* start 0's run, then start 1's */
      assert_int_equal(h->iteration, 1);          /* the first evaluation improves on nothing */
    }
    seen[h->start]++;
    if (h->start == r.start && (i + 1 == r.nhistory || h[1].start != h->start)) {
      assert_int_equal(h->iteration, r.iterations);
      assert_true(h->objective == r.solver_objective);
    }
  }
  assert_true(seen[0] >= 2 && seen[1] >= 2);
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* The recorder keeps a long solve bounded: 3000 iterations give at most
 * RR_PLAN_HISTORY_MAX + 1 entries, evenly spaced, the first and the last
 * kept; the result's JSON stays small and reads back bit for bit; a file
 * without a history (before it) still reads, a bad entry is named. */
static void test_history_bounded(void **state) {
  (void)state;
  rr__History h;
  assert_true(rr__history_init(&h, 3));
  for (int i = 0; i < 3000; i++) rr__history_add(&h, i, 1.0 / (i + 1), i == 7 ? NAN : 1e-3 * i);
  rr_PlanResult r;
  memset(&r, 0, sizeof r);
  rr_GaitParams g = {0.5, 3, -2, 0};
  double t0 = 0, ph = 0.1;
  r.params = &g;
  r.times = &t0;
  r.phases = &ph;
  r.nnodes = 1;
  r.horizon = 5;
  assert_true(rr__history_into(&r, &h));
  if (!(r.nhistory > 300 && r.nhistory <= RR_PLAN_HISTORY_MAX + 1)) fail_msg("%d entries", r.nhistory);
  assert_int_equal(r.history[0].iteration, 0);
  assert_int_equal(r.history[r.nhistory - 1].iteration, 2999);
  /* evenly spaced after iteration 7 (its NaN left out, the rest one on) */
  int step = r.history[2].iteration - r.history[1].iteration;
  assert_true(step >= 4);
  for (int i = 0; i + 1 < r.nhistory; i++) {
    assert_int_equal(r.history[i].start, 3);
    assert_true(r.history[i].iteration != 7 && isfinite(r.history[i].infeasibility));
    if (i > 0 && i + 2 < r.nhistory)
      assert_int_equal(r.history[i + 1].iteration - r.history[i].iteration, step);
  }
  char *text = rr_result_to_json(&r, NULL, 0);
  assert_non_null(text);
  size_t len = strlen(text);
  if (len > 64 * 1024) fail_msg("a 3000-iteration history makes %zu bytes of JSON", len);
  rr_PlanResult back;
  char err[256];
  assert_int_equal(rr_result_parse_json(text, "mem", &back, err, sizeof err), RR_OK);
  assert_int_equal(back.nhistory, r.nhistory);
  for (int i = 0; i < r.nhistory; i++) {
    const rr_PlanIterate *a = &back.history[i], *b = &r.history[i];
    assert_true(a->start == b->start && a->phase == b->phase && a->iteration == b->iteration);
    assert_true(a->objective == b->objective && a->infeasibility == b->infeasibility);
  }
  rr_plan_result_free(&back);
  free(text);
  free(r.history);
  const char *old = "{\"gait\": {\"mode\": \"constant\", \"phase0\": 0, \"amplitude\": 0.5, "
                    "\"frequency\": 3, \"phase_lag\": -2, \"offset\": 0}, \"horizon\": 5%s}";
  char doc[512];
  snprintf(doc, sizeof doc, old, "");
  assert_int_equal(rr_result_parse_json(doc, "mem", &back, err, sizeof err), RR_OK);
  assert_int_equal(back.nhistory, 0);
  assert_null(back.history);
  rr_plan_result_free(&back);
  snprintf(doc, sizeof doc, old, ", \"history\": [{\"start\": 0, \"iteration\": 0, \"objective\": 1, "
           "\"infeasibility\": 0}, {\"start\": 0, \"iteration\": -1, \"objective\": 1, "
           "\"infeasibility\": 0}]");
  assert_int_equal(rr_result_parse_json(doc, "mem", &back, err, sizeof err), RR_ERR_INPUT);
  if (!strstr(err, "history[1].iteration")) fail_msg("%s", err);
  assert_null(back.history);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_derivatives),      cmocka_unit_test(test_reaches_target),
      cmocka_unit_test(test_unreachable),      cmocka_unit_test(test_bad_options),
      cmocka_unit_test(test_result_round_trip), cmocka_unit_test(test_warm_start_order),
      cmocka_unit_test(test_warm_newton), cmocka_unit_test(test_warm_newton_fallback),
      cmocka_unit_test(test_reach_newton), cmocka_unit_test(test_verification_verdict),
      cmocka_unit_test(test_history_ipopt), cmocka_unit_test(test_interrupted_starts),
      cmocka_unit_test(test_history_nlopt),
      cmocka_unit_test(test_history_bounded),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
