/* test_plan_guess.c: the planner's global first guess (src/plan_guess.c,
 * src/gait_map.c), its verdict on targets beyond reach, plan.segments auto,
 * and single against multiple shooting on one target. */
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
#include "test_util.h"
#include "plan_newton.h"
#include "shooting.h"
#include "solve_ipopt.h"

#define RR_PI_TEST 3.14159265358979323846

/* a problem whose own gait (phase lag +1.5) carries the rod backwards */
static rr_PlanProblem problem(const rr_Model *m) {
  rr_PlanProblem p;
  memset(&p, 0, sizeof p);
  p.model = m;
  p.gait = (rr_GaitParams){0.5, 3.0, 1.5, 0.0};
  p.phase0 = 0.3;
  p.target = rr_default_target();
  return p;
}

/* the target: where the forward gait (A 0.6, omega 10, beta -1.2, gamma
 * 0.05) takes the rod in T */
static void forward_target(rr_PlanProblem *p, double T, double pose[3]) {
  const rr_GaitParams forward = {0.6, 10.0, -1.2, 0.05};
  tu_end_pose(p, &forward, T, pose);
  p->target.pose[0] = pose[0];
  p->target.pose[1] = pose[1];
}

/* the rod (*m, to destroy) and problem() aimed at forward_target's end at T */
static rr_PlanProblem forward_case(rr_Model **m, double T) {
  *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(*m);
  double pose[3];
  forward_target(&p, T, pose);
  return p;
}

static rr_PlanOptions options(double T) {
  rr_PlanOptions o = rr_default_plan_options();
  o.horizon = T;
  o.segments = 1;
  o.objective = RR_OBJECTIVE_NONE;
  o.threads = 1;
  static rr_SolverOption it = {"max_iter", RR_OPT_INTEGER, 0, 40, ""};
  o.ipopt.n = 1;
  o.ipopt.items = &it;
  return o;
}

/* A target three body lengths (1.5 m) ahead in 8 s, the end of a forward
 * gait: from the problem's backward gait Ipopt does not get there in 40
 * iterations; the map's guess does, and the result says it won. */
static void test_map_reaches_where_problem_gait_does_not(void **state) {
  (void)state;
  const double T = 8.0;
  rr_Model *m;
  rr_PlanProblem p = forward_case(&m, T);
  const double *pose = p.target.pose;
  assert_true(hypot(pose[0], pose[1]) > 1.5); /* three body lengths */
  double own[3];
  tu_end_pose(&p, &p.gait, T, own);
  assert_true(hypot(own[0] - pose[0], own[1] - pose[1]) > 1.0);

  char err[512];
  rr_PlanResult r;
  rr_PlanOptions o = options(T);
  o.guess = RR_GUESS_PROBLEM;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_not_equal(r.status, RR_PLAN_REACHED);
  assert_string_equal(r.guess, "problem");
  rr_plan_result_free(&r);

  o.guess = RR_GUESS_AUTO; /* the target is over a body length away: the map */
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_equal(r.status, RR_PLAN_REACHED);
  assert_string_equal(r.guess, "map");
  assert_true(r.guess_gait.phase_lag < 0); /* the forward family */
  assert_true(r.err_position <= p.target.tol_position);
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* Reach first (a map guess, then a minimizing solve from what reached):
 * the history keeps both solves of the start, the reach as phase 0 and the
 * minimizing one as phase 1 numbered on from it, so the start's last entry
 * is the result's iterations and the objective its solver reported (here
 * the reach is a Gauss-Newton landing, an entry, and the minimizing solve
 * Ipopt's iterations from the feasible gait). */
static void test_reach_first_history(void **state) {
  (void)state;
  const double T = 8.0;
  rr_Model *m;
  rr_PlanProblem p = forward_case(&m, T);
  char err[512];
  rr_PlanResult r;
  rr_PlanOptions o = options(T);
  o.objective = RR_OBJECTIVE_EFFORT;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  if (r.status != RR_PLAN_REACHED) fail_msg("%s", r.message);
  assert_string_equal(r.guess, "map");
  int n[2] = {0, 0}, last0 = -1;
  const rr_PlanIterate *end = NULL;
  for (int i = 0; i < r.nhistory; i++) {
    const rr_PlanIterate *h = &r.history[i];
    if (h->start != r.start) continue;
    assert_true(h->phase == 0 || h->phase == 1);
    if (end) assert_true(h->phase >= end->phase); /* the reach, then the minimizing solve */
    if (h->phase == 0) last0 = h->iteration;
    else assert_true(h->iteration >= last0);
    n[h->phase]++;
    end = h;
  }
  if (!(n[0] >= 1 && n[1] >= 1)) fail_msg("reach %d entries, minimizing %d", n[0], n[1]);
  assert_int_equal(end->iteration, r.iterations);
  assert_true(end->objective == r.solver_objective && end->objective > 0);
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* 30 m in 10 s is far beyond the rod's reach (about 4 m): not_reached at
 * once, with the reason and the distance it can cover, in a few simulations
 * (horizon equivalents: the map's screen and one verification) */
static void test_beyond_reach(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(m);
  p.target.pose[0] = 30.0;
  p.target.pose[1] = 0.0;
  rr_PlanOptions o = options(10.0);
  o.objective = RR_OBJECTIVE_EFFORT;
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_equal(r.status, RR_PLAN_NOT_REACHED);
  assert_non_null(strstr(r.message, "beyond reach"));
  assert_non_null(strstr(r.message, "cover at most"));
  assert_int_equal(r.iterations, 0);
  assert_true(r.simulations <= 15.0);
  assert_true(r.err_position > 25.0); /* the verified pose, honestly far */
  rr_plan_result_free(&r);
  /* plan.guess problem keeps today's behaviour: Ipopt runs */
  o.guess = RR_GUESS_PROBLEM;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_not_equal(r.status, RR_PLAN_REACHED);
  assert_null(strstr(r.message, "beyond reach"));
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* plan.segments auto: as documented in rootless/plan.h */
static void test_segments_auto(void **state) {
  (void)state;
  rr_PlanOptions o = rr_default_plan_options();
  assert_int_equal(o.segments, RR_PLAN_SEGMENTS_AUTO);
  for (double T = 1; T <= RR_PLAN_AUTO_SINGLE_HORIZON; T += 7) {
    o.horizon = T;
    assert_int_equal(rr_plan_auto_segments(&o), 1);
  }
  o.horizon = 2.5 * RR_PLAN_AUTO_SINGLE_HORIZON;
  assert_int_equal(rr_plan_auto_segments(&o), 3);
  assert_int_equal(rr_plan_nodes(&o), 1);
  /* a schedule: one segment of RR_PLAN_AUTO_SCHEDULE_NODES nodes, or the
   * nodes it names; beyond the single-shooting horizon, as before */
  o.mode = RR_PLAN_SCHEDULE;
  o.horizon = 5;
  assert_int_equal(rr_plan_auto_segments(&o), 1);
  assert_int_equal(rr_plan_resolved(&o).segments, 1);
  assert_int_equal(rr_plan_nodes(&o), RR_PLAN_AUTO_SCHEDULE_NODES);
  o.nodes = 4;
  assert_int_equal(rr_plan_nodes(&o), 4);
  o.nodes = 0;
  o.horizon = 2 * RR_PLAN_AUTO_SINGLE_HORIZON;
  assert_int_equal(rr_plan_auto_segments(&o), RR_PLAN_AUTO_SCHEDULE_SEGMENTS);
  assert_int_equal(rr_plan_nodes(&o), RR_PLAN_AUTO_SCHEDULE_SEGMENTS + 1);
  /* a segments count given is kept: one segment has 2 nodes unless told */
  o.horizon = 5;
  o.segments = 1;
  assert_int_equal(rr_plan_nodes(&o), 2);
  o.segments = 3;
  assert_int_equal(rr_plan_nodes(&o), 4);
  o.segments = RR_PLAN_SEGMENTS_AUTO;
  /* the torque limit's checks need the segment boundaries */
  o.torque_limit = 1.0;
  assert_int_equal(rr_plan_auto_segments(&o), RR_PLAN_AUTO_SCHEDULE_SEGMENTS);
  o.mode = RR_PLAN_CONSTANT;
  assert_int_equal(rr_plan_auto_segments(&o), RR_PLAN_AUTO_SCHEDULE_SEGMENTS);
  assert_int_equal(rr_plan_nodes(&o), 1);
  /* a plan says what it used */
  rr_Model *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(m);
  p.gait = (rr_GaitParams){0.5, 6.0, -1.0, 0.05};
  double pose[3];
  tu_end_pose(&p, &p.gait, 1.0, pose);
  p.target.pose[0] = pose[0];
  p.target.pose[1] = pose[1];
  rr_PlanOptions q = options(1.0);
  q.segments = RR_PLAN_SEGMENTS_AUTO;
  rr_PlanResult r;
  char err[512];
  assert_int_equal(rr_plan(&p, &q, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_equal(r.segments, 1);
  assert_int_equal(r.status, RR_PLAN_REACHED);
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* single and multiple shooting reach the same target, from the same guess */
static void test_single_and_multiple_shooting_agree(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(m);
  p.gait = (rr_GaitParams){0.5, 6.0, -1.0, 0.05};
  const rr_GaitParams goal = {0.55, 7.0, -1.1, 0.1};
  const double T = 2.0;
  double pose[3];
  tu_end_pose(&p, &goal, T, pose);
  memcpy(p.target.pose, pose, sizeof pose);
  for (int S = 1; S <= 4; S += 3) {
    rr_PlanOptions o = options(T);
    o.segments = S;
    o.guess = RR_GUESS_PROBLEM;
    rr_PlanResult r;
    char err[512];
    assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
    assert_int_equal(r.status, RR_PLAN_REACHED);
    assert_int_equal(r.segments, S);
    assert_true(r.err_position <= p.target.tol_position);
    assert_true(r.err_heading <= p.target.tol_heading);
    rr_plan_result_free(&r);
  }
  rr_model_destroy(m);
}

/* A gait that turns the rod by more than pi on its way, and the target its
 * end pose with the heading given as the wrapped angle in (-pi, pi]: the
 * same pose, and the verification accepts it. The planner aims at
 * the copy of the heading nearest the end of its simulated guess (here the
 * problem's own gait, exact), so the start is already on the target; aimed
 * at the wrapped value, Ipopt would have to unwind a whole turn. */
static void test_heading_modulo_two_pi(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(m);
  const double T = 10.0;
  p.gait = (rr_GaitParams){0.6, 10.0, -1.0, 0.2};
  double pose[3];
  tu_end_pose(&p, &p.gait, T, pose);
  assert_true(fabs(pose[2]) > RR_PI_TEST + 0.5); /* it turns more than half a turn */
  assert_true(hypot(pose[0], pose[1]) > 0.5);    /* a body length or more away */
  p.target.pose[0] = pose[0];
  p.target.pose[1] = pose[1];
  p.target.pose[2] = remainder(pose[2], 2.0 * RR_PI_TEST); /* in (-pi, pi] */
  char err[512];
  rr_PlanResult r;
  rr_PlanOptions o = options(T);
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_int_equal(r.status, RR_PLAN_REACHED);
  assert_true(r.iterations <= 2);
  assert_true(fabs(r.reached[2] - pose[2]) < 0.1); /* the whole turn kept */
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

/* Continuation in the target (src/plan_homotopy.c): from a gait whose end
 * is over a metre from the target, Gauss-Newton steps aimed at the target
 * itself stall, while the same steps along a path of targets from the
 * gait's own end get there; the transcription's target is restored.
 * Levenberg-Marquardt in its trust region (src/plan_newton.c, the reach
 * race's own-guess correction) lands from the same gait on the target
 * itself, no path needed, within the variable bounds. */
static void test_path_of_targets(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(m);
  const double T = 8.0;
  const rr_GaitParams from = {0.4, 12.0, -2.8, 0.2};
  double goal[3], start[3];
  forward_target(&p, T, goal);
  tu_end_pose(&p, &from, T, start);
  assert_true(hypot(goal[0] - start[0], goal[1] - start[1]) > 1.0);
  rr_PlanOptions o = options(T);
  char err[256];
  rr_Shooting *sh = rr_shooting_create(&p, &o, 1, err, sizeof err);
  assert_non_null(sh);
  const int n = rr_shooting_nvar(sh), mc = rr_shooting_ncon(sh);
  double *z0 = malloc((size_t)n * sizeof(double)), *z = malloc((size_t)n * sizeof(double));
  double *b = malloc((size_t)(2 * n + 3 * mc) * sizeof(double));
  assert_int_equal(rr_shooting_guess(sh, &from, 1, T, z0), RR_OK);
  rr__NewtonOutcome out;
  memcpy(z, z0, (size_t)n * sizeof(double));
  assert_int_equal(rr__plan_newton(sh, 1e-4, RR_PLAN_PATH_STEPS, z, &out), RR_OK);
  assert_false(out.converged);
  memcpy(z, z0, (size_t)n * sizeof(double));
  const double L = 0.5;
  assert_int_equal(rr__plan_homotopy(sh, L / sqrt(12.0), 1e-4, RR_PLAN_PATH_STEPS, 0.0, z, &out), RR_OK);
  assert_true(out.converged);
  assert_true(out.stages > 1);
  assert_true(out.lambda == 1.0);
  double *g = b, *gl = g + mc, *gu = gl + mc, *zl = gu + mc, *zu = zl + n;
  rr_shooting_bounds(sh, zl, zu, gl, gu);
  int first, comp[3];
  assert_int_equal(rr_shooting_terminal(sh, &first, comp), 2);
  assert_true(gl[first] == goal[0] && gl[first + 1] == goal[1]); /* restored */
  assert_int_equal(rr_shooting_constraints(sh, z, g), RR_OK);
  assert_true(hypot(g[first] - goal[0], g[first + 1] - goal[1]) < 2e-4);
  memcpy(z, z0, (size_t)n * sizeof(double));
  assert_int_equal(rr__plan_lm(sh, 1e-4, RR_PLAN_LM_STEPS, z, &out), RR_OK);
  printf("    from %.3g m off: Levenberg-Marquardt %s in %d steps%s%s\n",
         hypot(goal[0] - start[0], goal[1] - start[1]), out.converged ? "converged" : "did not converge",
         out.iterations, out.why[0] ? ": " : "", out.why);
  assert_true(out.converged);
  assert_int_equal(rr_shooting_constraints(sh, z, g), RR_OK);
  assert_true(fabs(g[first] - goal[0]) <= 1e-4 && fabs(g[first + 1] - goal[1]) <= 1e-4);
  for (int j = 0; j < n; j++) assert_true(z[j] >= zl[j] && z[j] <= zu[j]);
  free(z0), free(z), free(b);
  rr_shooting_destroy(sh);
  rr_model_destroy(m);
}

/* A transcription whose objective is no quadrature (reach, time) integrates
 * none (rr_sim_set_quadratures): its constraints and their Jacobian are bit
 * for bit an effort transcription's, for fewer RHS evaluations. */
static void test_reach_runs_no_quadratures(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  const double T = 2.0;
  double *g[2], *jac[2];
  long rhs[2];
  for (int k = 0; k < 2; k++) {
    rr_PlanOptions o = options(T);
    o.objective = k == 0 ? RR_OBJECTIVE_EFFORT : RR_OBJECTIVE_NONE;
    char err[256];
    rr_Shooting *sh = rr_shooting_create(&p, &o, 1, err, sizeof err);
    assert_non_null(sh);
    const int n = rr_shooting_nvar(sh), mc = rr_shooting_ncon(sh), nnz = rr_shooting_nnz(sh);
    double *z = malloc((size_t)n * sizeof(double));
    g[k] = malloc((size_t)mc * sizeof(double));
    jac[k] = malloc((size_t)nnz * sizeof(double));
    assert_int_equal(rr_shooting_guess(sh, &p.gait, 1, T, z), RR_OK);
    rr_ShootingWork w0, w1;
    rr_shooting_work(sh, &w0);
    assert_int_equal(rr_shooting_jacobian(sh, z, jac[k]), RR_OK);
    assert_int_equal(rr_shooting_constraints(sh, z, g[k]), RR_OK);
    rr_shooting_work(sh, &w1);
    rhs[k] = w1.rhs_evaluations - w0.rhs_evaluations;
    if (k == 1) {
      assert_memory_equal(g[0], g[1], (size_t)mc * sizeof(double));
      assert_memory_equal(jac[0], jac[1], (size_t)nnz * sizeof(double));
    }
    free(z);
    rr_shooting_destroy(sh);
  }
  printf("    one sensitivity run: %ld RHS evaluations with quadratures, %ld without\n", rhs[0],
         rhs[1]);
  assert_true(rhs[1] < rhs[0]);
  for (int k = 0; k < 2; k++) free(g[k]), free(jac[k]);
  rr_model_destroy(m);
}

/* The condensed linearization (rr_shooting_condensed) against central
 * differences of the transcription along the step it describes, from a
 * point off the continuity rows (node states and gait perturbed): along
 * dz(d gait) = (d gait, a_i + M_i d gait) in absolute variables, every row
 * but continuity's moves at rate gc + Jc . d gait - g, and the continuity
 * rows at -g (the step meets their linearization). Then it costs fewer RHS
 * evaluations than the sparse Jacobian at the same point. Every variant
 * condensing serves: lifted compliant joints with torque rows, a prescribed
 * drive with a centre-of-mass target, a schedule of 3 segments. */
static void check_condensed(rr_PlanProblem *p, rr_PlanOptions *o, const char *what) {
  char err[256];
  o->rtol = 1e-11;
  o->atol = 1e-13;
  rr_Shooting *sh = rr_shooting_create(p, o, 1, err, sizeof err);
  assert_non_null(sh);
  assert_true(rr_shooting_condensable(sh));
  const int n = rr_shooting_nvar(sh), mc = rr_shooting_ncon(sh), ng = rr_shooting_ngait(sh);
  const int nnz = rr_shooting_nnz(sh);
  double *z = malloc((size_t)(5 * n + 5 * mc + mc * ng + ng + nnz) * sizeof(double));
  double *za = z + n, *dza = za + n, *zp = dza + n, *zm = zp + n, *g = zm + n, *gc = g + mc;
  double *gp = gc + mc, *gm = gp + mc, *d = gm + mc, *Jc = d + mc, *dg = Jc + (size_t)mc * ng;
  double *jac = dg + ng, *M = malloc((size_t)n * ng * sizeof(double));
  assert_int_equal(rr_shooting_guess(sh, &p->gait, 1, o->horizon, z), RR_OK);
  for (int j = ng; j < n; j++) z[j] += 1e-3 * sin(1.0 + j); /* off the continuity rows */
  for (int j = 0; j < ng; j++) {
    z[j] += 0.01 * cos(j);
    dg[j] = 0.02 * sin(2.0 + j);
  }
  assert_int_equal(rr_shooting_condensed(sh, z, g, gc, Jc), RR_OK);
  rr_shooting_condensed_nodes(sh, dza, M); /* dza = a, then + M dg */
  for (int j = 0; j < n; j++)
    for (int l = 0; l < ng; l++) dza[j] += M[(size_t)j * ng + l] * dg[l];
  rr_shooting_to_abs(sh, z, za);
  /* the step is small (|d gait| 0.02, |a_i| ~1e-3): eps 1e-3 keeps the
   * integration noise (rtol / eps) and the truncation (eps^2) below 1e-7 */
  const double eps = 1e-3;
  for (int j = 0; j < n; j++) {
    zp[j] = za[j] + eps * dza[j];
    zm[j] = za[j] - eps * dza[j];
  }
  rr_shooting_from_abs(sh, zp, zp);
  rr_shooting_from_abs(sh, zm, zm);
  assert_int_equal(rr_shooting_constraints(sh, zp, gp), RR_OK);
  assert_int_equal(rr_shooting_constraints(sh, zm, gm), RR_OK);
  int first, comp[3];
  rr_shooting_terminal(sh, &first, comp);
  double worst = 0;
  for (int r = 0; r < mc; r++) {
    double want = -g[r];
    if (r >= first) {
      want = gc[r] - g[r];
      for (int l = 0; l < ng; l++) want += Jc[(size_t)r * ng + l] * dg[l];
    }
    d[r] = (gp[r] - gm[r]) / (2 * eps);
    double e = fabs(d[r] - want) / (1.0 + fabs(want));
    if (e > worst) worst = e;
  }
  printf("    %s: condensed rows against differences along their step: %.2g\n", what, worst);
  if (!(worst < 1e-6)) fail_msg("%s: condensed linearization off by %.3g", what, worst);
  rr_ShootingWork w0, w1, w2;
  rr_shooting_work(sh, &w0);
  assert_int_equal(rr_shooting_condensed(sh, zp, g, gc, Jc), RR_OK);
  rr_shooting_work(sh, &w1);
  assert_int_equal(rr_shooting_jacobian(sh, zm, jac), RR_OK);
  rr_shooting_work(sh, &w2);
  printf("    %s: RHS evaluations, condensed %ld, sparse Jacobian %ld\n", what,
         w1.rhs_evaluations - w0.rhs_evaluations, w2.rhs_evaluations - w1.rhs_evaluations);
  assert_true(w1.rhs_evaluations - w0.rhs_evaluations < w2.rhs_evaluations - w1.rhs_evaluations);
  free(z);
  free(M);
  rr_shooting_destroy(sh);
}

/* Ipopt's stall rule (the capped reach from a map guess): from iteration
 * `stall` on, a solve whose least violation of the last
 * RR_IPOPT_STALL_WINDOW iterations is not below RR_IPOPT_STALL_RATIO of the
 * least before them stops, "Stalled". A target far beyond what the rod
 * covers in 2 s stalls (without the rule Ipopt ends there
 * Infeasible_Problem_Detected after 29 iterations); a reachable one
 * converges with the rule on from the first iteration (in 17: the rule
 * looks from the 10th on), since a converging solve halves its violation
 * in every window. */
static void test_ipopt_stall_rule(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_PRESCRIBED, 0);
  rr_PlanProblem p = problem(m);
  rr_PlanOptions o = options(2.0);
  static rr_SolverOption it = {"max_iter", RR_OPT_INTEGER, 0, 200, ""};
  o.ipopt.items = &it;
  char err[256];
  for (int far = 1; far >= 0; far--) {
    if (far) {
      p.target.pose[0] = 30.0, p.target.pose[1] = 5.0; /* 30 m in 2 s */
    } else {
      double pose[3];
      const rr_GaitParams near = {0.6, 5.0, 1.2, 0.05}; /* near the problem's own (0.5, 3, 1.5, 0) */
      tu_end_pose(&p, &near, 2.0, pose);
      p.target.pose[0] = pose[0], p.target.pose[1] = pose[1];
    }
    rr_Shooting *sh = rr_shooting_create(&p, &o, 1, err, sizeof err);
    assert_non_null(sh);
    double z[8];
    assert_int_equal(rr_shooting_nvar(sh), 4);
    assert_int_equal(rr_shooting_guess(sh, &p.gait, 1, 2.0, z), RR_OK);
    rr_IpoptOutcome out;
    assert_int_equal(rr_solve_ipopt(sh, &o, 1e-5, z, far ? 12 : 1, NULL, NULL, 0, 1, NULL, NULL, &out,
                                    err, sizeof err), RR_OK);
    if (far) {
      if (!(out.stalled && out.iterations >= 12 && out.iterations < 200))
        fail_msg("far: %s after %d iterations, stalled %d", out.status, out.iterations, out.stalled);
      assert_string_equal(out.status, "Stalled");
    } else {
      if (out.stalled || out.code != 0) /* Solve_Succeeded */
        fail_msg("near: %s after %d iterations", out.status, out.iterations);
    }
    rr_shooting_destroy(sh);
  }
  rr_model_destroy(m);
}

static void test_condensed_linearization(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  p.target.pose[0] = -0.2, p.target.pose[1] = 0.05, p.target.pose[2] = 0.3;
  rr_PlanOptions o = options(2.0);
  o.segments = 3;
  o.torque_limit = 5.0;
  check_condensed(&p, &o, "compliant, lifted, torque rows");
  o = options(2.0);
  o.segments = 3;
  o.mode = RR_PLAN_SCHEDULE;
  check_condensed(&p, &o, "schedule, 3 segments");
  /* a schedule of 10 segments: its later segments would carry every earlier
   * node's directions, more than the sparse Jacobian's; not condensed */
  o.segments = 10;
  o.nodes = 11;
  char err[256];
  rr_Shooting *sh = rr_shooting_create(&p, &o, 1, err, sizeof err);
  assert_non_null(sh);
  assert_false(rr_shooting_condensable(sh));
  rr_shooting_destroy(sh);
  rr_model_destroy(m);
  m = tu_rod(RR_DRIVE_PRESCRIBED, 1);
  p = problem(m);
  p.target.pose[0] = -0.2, p.target.pose[1] = 0.05;
  p.target.point = RR_TARGET_COM;
  o = options(2.0);
  o.segments = 4;
  check_condensed(&p, &o, "prescribed, centre of mass");
  rr_model_destroy(m);
}

/* The condensed Gauss-Newton correction from a solved point whose node
 * states are off (continuity violated by 1e-3, the target met): it closes
 * them in a step or two, with the terminal box too (there every condensed
 * row holds, the gait need not move, and the step is a_i alone; it used to
 * end as "rank-deficient"), and what it reports is the violation of what it
 * returns. */
static void test_condensed_newton_closes_nodes(void **state) {
  (void)state;
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p = problem(m);
  const double T = 2.0;
  tu_end_pose(&p, &p.gait, T, p.target.pose);
  for (int box = 0; box < 2; box++) {
    rr_PlanOptions o = options(T);
    o.segments = 3;
    o.terminal = box ? RR_TERMINAL_BOX : RR_TERMINAL_EQUALITY;
    char err[256];
    rr_Shooting *sh = rr_shooting_create(&p, &o, 1, err, sizeof err);
    assert_non_null(sh);
    assert_true(rr_shooting_condensable(sh));
    const int n = rr_shooting_nvar(sh), mc = rr_shooting_ncon(sh), ng = rr_shooting_ngait(sh);
    double *z = malloc((size_t)(n + 3 * mc + 2 * n) * sizeof(double));
    double *g = z + n, *gl = g + mc, *gu = gl + mc, *zl = gu + mc, *zu = zl + n;
    assert_int_equal(rr_shooting_guess(sh, &p.gait, 1, T, z), RR_OK);
    for (int j = ng; j < n; j++) z[j] += 1e-3 * sin(3.0 + j);
    rr__NewtonOutcome out;
    assert_int_equal(rr__plan_newton(sh, 1e-6, 6, z, &out), RR_OK);
    if (!out.converged) fail_msg("%s: %s", box ? "box" : "equality", out.why);
    assert_true(out.iterations <= 3);
    rr_shooting_bounds(sh, zl, zu, gl, gu);
    assert_int_equal(rr_shooting_constraints(sh, z, g), RR_OK);
    double worst = 0;
    for (int r = 0; r < mc; r++) worst = fmax(worst, fmax(gl[r] - g[r], g[r] - gu[r]));
    assert_true(worst <= 1e-6 && fabs(worst - out.violation) <= 1e-12 + 1e-9 * worst);
    free(z);
    rr_shooting_destroy(sh);
  }
  rr_model_destroy(m);
}

/* A motion library's map (rr_PlanProblem.map_motions) from hostile data:
 * motions NULL with a count, refused; only non-finite motions, the map
 * simulated instead, the note saying why; a whole turn per cycle (no fixed
 * point of the cycle's motion), predicted as a translation, not 0 / 0. */
static void test_library_motions_hostile(void **state) {
  (void)state;
  const double T = 8.0;
  rr_Model *m;
  rr_PlanProblem p = forward_case(&m, T);
  rr_PlanOptions o = options(T);
  rr_PlanResult r;
  char err[512];
  p.nmap_motions = 2;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "map_motions"));
  rr_plan_result_free(&r);

  const rr_GaitParams fwd = {0.6, 10.0, -1.2, 0.05};
  rr_MapMotion bad[2] = {{fwd, {INFINITY, 0, 0}, 2}, {fwd, {NAN, 0.1, 0}, 2}};
  bad[1].gait.offset = -0.05;
  p.map_motions = bad;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  assert_string_equal(r.map, "grid");
  if (!strstr(r.map_note, "finite motion")) fail_msg("map note: %s", r.map_note);
  rr_plan_result_free(&r);

  rr_MapMotion turn[1] = {{fwd, {0.2, 0.0, 2.0 * RR_PI_TEST}, 2}};
  p.map_motions = turn;
  p.nmap_motions = 1;
  assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
  if (strcmp(r.map, "library") != 0) fail_msg("map %s: %s", r.map, r.map_note);
  assert_true(isfinite(r.err_position));
  rr_plan_result_free(&r);
  rr_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_map_reaches_where_problem_gait_does_not), cmocka_unit_test(test_reach_first_history),
      cmocka_unit_test(test_beyond_reach),
      cmocka_unit_test(test_segments_auto),
      cmocka_unit_test(test_single_and_multiple_shooting_agree),
      cmocka_unit_test(test_heading_modulo_two_pi),
      cmocka_unit_test(test_path_of_targets),
      cmocka_unit_test(test_reach_runs_no_quadratures),
      cmocka_unit_test(test_ipopt_stall_rule),
      cmocka_unit_test(test_condensed_linearization),
      cmocka_unit_test(test_condensed_newton_closes_nodes),
      cmocka_unit_test(test_library_motions_hostile),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
