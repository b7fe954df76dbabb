/* test_replay.c: the one verified run of a gait (rootless/replay.h): its
 * samples do not change the run, the planner's verification is exactly a
 * replay with rr_plan_replay_options, the problem's integrator settings are
 * followed (not silently replaced), and the initial state and the state's
 * coordinates agree with their definitions. */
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
#include "rootless/replay.h"
#include "test_util.h"

static rr_Model *robot(rr_DriveType drive) { return tu_rod(drive, 1); }

static const rr_GaitParams GAIT = {0.5, 6.0, -1.0, 0.05};
static const double HEAD[3] = {0.0, 0.0, 0.0};

static rr_ReplayOptions options(void) {
  rr_ReplayOptions o;
  memset(&o, 0, sizeof o);
  o.sim = rr_default_sim_options();
  o.sim.rtol = 1e-10;
  o.sim.atol = 1e-12;
  o.energy_smoothing = 1e-2;
  o.torque_samples = 300;
  o.torque_step = 0.005;
  return o;
}

typedef struct Samples {
  int n;
  double first, last, prev;
  int increasing;
  int stop_at; /* stop at this sample (0: never) */
} Samples;

static int count(const rr_Observation *o, const double *y, void *user) {
  (void)y;
  Samples *s = user;
  if (s->n == 0) s->first = o->t;
  else if (!(o->t > s->prev)) s->increasing = 0;
  s->prev = s->last = o->t;
  s->n++;
  return s->stop_at && s->n >= s->stop_at;
}

/* samples at 0, dt, ..., T, and the end values bit for bit those of a run
 * without samples (one CVODES run in normal mode, whatever the output times) */
static void test_samples_leave_the_run_alone(void **state) {
  (void)state;
  for (int drive = 0; drive < 2; drive++) {
    rr_Model *m = robot(drive ? RR_DRIVE_PRESCRIBED : RR_DRIVE_COMPLIANT);
    rr_Gait g = rr_gait_constant(&GAIT, 0.3);
    rr_ReplayOptions o = options();
    rr_ReplayResult a, b;
    char err[256];
    assert_int_equal(rr_replay(m, &g, 1.5, HEAD, RR_RATES_ZERO, &o, NULL, NULL, NULL, &a, err,
                               sizeof err), RR_OK);
    Samples s = {0, 0, 0, 0, 1, 0};
    o.sample_step = 0.01;
    assert_int_equal(rr_replay(m, &g, 1.5, HEAD, RR_RATES_ZERO, &o, count, &s, NULL, &b, err,
                               sizeof err), RR_OK);
    assert_int_equal(s.n, 151);
    assert_true(s.increasing);
    assert_true(s.first == 0.0 && s.last == 1.5);
    for (int i = 0; i < 3; i++) assert_true(a.head[i] == b.head[i]);
    for (int i = 0; i < 2; i++) assert_true(a.com[i] == b.com[i] && a.com_start[i] == b.com_start[i]);
    for (int i = 0; i < RR_NQUAD; i++) assert_true(a.quad[i] == b.quad[i]);
    assert_int_equal(a.stats.steps, b.stats.steps);
    assert_true(a.peak_torque > 0 && a.peak_torque_joint >= 1);
    assert_true(fabs(a.peak_torque - b.peak_torque) <= 1e-9 * a.peak_torque);
    /* a sample function that asks to stop stops the run */
    Samples st = {0, 0, 0, 0, 1, 10};
    assert_int_equal(rr_replay(m, &g, 1.5, HEAD, RR_RATES_ZERO, &o, count, &st, NULL, &b, err,
                               sizeof err), RR_ERR_INTERRUPTED);
    assert_int_equal(st.n, 10);
    rr_model_destroy(m);
  }
}

/* a schedule replays too, and without torque times the end is the same
 * to the tolerance */
static void test_schedule_without_torques(void **state) {
  (void)state;
  rr_Model *m = robot(RR_DRIVE_COMPLIANT);
  rr_GaitParams p[3] = {GAIT, {0.4, 5.0, -0.8, 0.0}, {0.3, 7.0, -1.2, -0.05}};
  double times[3] = {0.0, 0.75, 1.5};
  rr_Gait g = {3, times, p, 0.3, NULL, 0};
  rr_ReplayOptions o = options();
  rr_ReplayResult a, b;
  assert_int_equal(rr_replay(m, &g, 1.5, HEAD, RR_RATES_MOMENTUM_FREE, &o, NULL, NULL, NULL, &a,
                             NULL, 0), RR_OK);
  o.torque_samples = 0;
  o.torque_step = 0.0;
  assert_int_equal(rr_replay(m, &g, 1.5, HEAD, RR_RATES_MOMENTUM_FREE, &o, NULL, NULL, NULL, &b,
                             NULL, 0), RR_OK);
  /* the first output time sets CVODES' first step: equal to the tolerance */
  for (int i = 0; i < 3; i++) assert_true(fabs(a.head[i] - b.head[i]) < 1e-7);
  assert_true(a.peak_torque_joint > 0);
  assert_int_equal(b.peak_torque_joint, 0);
  rr_model_destroy(m);
}

static rr_PlanProblem problem(const rr_Model *m, const rr_SimOptions *sim) {
  rr_PlanProblem p;
  memset(&p, 0, sizeof p);
  p.model = m;
  p.gait = GAIT;
  p.phase0 = 0.3;
  p.target = rr_default_target();
  p.target.pose[0] = 0.2;
  p.target.pose[1] = 0.05;
  p.sim = sim;
  return p;
}

/* the plan's verified values are those of rr_replay with
 * rr_plan_replay_options, for Ipopt and for the NLopt baseline */
static void test_plan_verification_is_a_replay(void **state) {
  (void)state;
  rr_Model *m = robot(RR_DRIVE_COMPLIANT);
  rr_PlanProblem p = problem(m, NULL);
  for (int s = 0; s < 2; s++) {
    rr_PlanOptions o = rr_default_plan_options();
    o.horizon = 1.5;
    o.segments = 1;
    if (s) {
      snprintf(o.solver, sizeof o.solver, "nlopt:bobyqa");
      o.nlopt.maxeval = 60;
    }
    rr_PlanResult r;
    char err[512];
    assert_int_equal(rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err), RR_OK);
    assert_true(r.status != RR_PLAN_FAILED);
    rr_Gait g = rr_plan_result_gait(&r);
    rr_ReplayOptions ro = rr_plan_replay_options(&p, &o);
    rr_ReplayResult v;
    assert_int_equal(rr_replay(m, &g, r.horizon, p.head, p.nominal_rates, &ro, NULL, NULL, NULL,
                               &v, err, sizeof err), RR_OK);
    for (int i = 0; i < 3; i++) assert_true(v.head[i] == r.head[i]);
    assert_true(v.quad[RR_QUAD_EFFORT] == r.objective);
    assert_true(v.peak_torque == r.peak_torque);
    rr_plan_result_free(&r);
  }
  rr_model_destroy(m);
}

/* simulation.max_steps (and the rest of the problem's integrator) bounds the
 * planner's runs: a bound too small for any run fails the plan, whichever
 * solver; it used to be replaced by the planner's own */
static void test_plan_follows_the_integrator_settings(void **state) {
  (void)state;
  rr_Model *m = robot(RR_DRIVE_COMPLIANT);
  rr_SimOptions so = rr_default_sim_options();
  so.max_steps = 5;
  rr_PlanProblem p = problem(m, &so);
  for (int s = 0; s < 2; s++) {
    rr_PlanOptions o = rr_default_plan_options();
    o.horizon = 1.5;
    o.segments = 1;
    if (s) {
      snprintf(o.solver, sizeof o.solver, "nlopt:bobyqa");
      o.nlopt.maxeval = 5;
    }
    rr_PlanResult r;
    char err[512];
    rr_Status st = rr_plan(&p, &o, NULL, NULL, NULL, &r, err, sizeof err);
    assert_true(st != RR_OK || r.status == RR_PLAN_FAILED);
    rr_plan_result_free(&r);
  }
  /* and the replay names the bound */
  rr_Gait g = rr_gait_constant(&GAIT, 0.3);
  rr_ReplayOptions ro = options();
  ro.sim.max_steps = 5;
  rr_ReplayResult v;
  char err[256];
  assert_int_equal(rr_replay(m, &g, 1.5, HEAD, RR_RATES_ZERO, &ro, NULL, NULL, NULL, &v, err,
                             sizeof err), RR_ERR_INTEGRATOR);
  assert_non_null(strstr(err, "max_steps"));
  rr_model_destroy(m);
}

/* rr_initial_state_data (no allocation) is rr_initial_state; the
 * coordinates of a prescribed state are the reference */
static void test_states(void **state) {
  (void)state;
  for (int drive = 0; drive < 2; drive++) {
    rr_Model *m = robot(drive ? RR_DRIVE_PRESCRIBED : RR_DRIVE_COMPLIANT);
    rr_Data *d = rr_data_create(m);
    rr_Gait g = rr_gait_constant(&GAIT, 0.3);
    double y1[14], y2[14], th[7], ref[4];
    const int nx = rr_model_nstates(m);
    assert_int_equal(rr_initial_state(m, &g, 0.2, HEAD, RR_RATES_MOMENTUM_FREE, y1, NULL, 0), RR_OK);
    assert_int_equal(rr_initial_state_data(m, d, &g, 0.2, HEAD, RR_RATES_MOMENTUM_FREE, y2, NULL, 0),
                     RR_OK);
    for (int i = 0; i < nx; i++) assert_true(y1[i] == y2[i]);
    rr_state_coordinates(m, &g, 0.2, y1, th);
    rr_gait_reference(&g, 0.2, 4, ref, NULL, NULL);
    for (int j = 0; j < 4; j++) assert_true(th[3 + j] == (drive ? ref[j] : y1[3 + j]));
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_samples_leave_the_run_alone),
      cmocka_unit_test(test_schedule_without_torques),
      cmocka_unit_test(test_plan_verification_is_a_replay),
      cmocka_unit_test(test_plan_follows_the_integrator_settings),
      cmocka_unit_test(test_states),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
