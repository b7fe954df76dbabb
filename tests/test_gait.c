/* test_gait.c: the serpenoid reference: time derivatives and parameter
 * derivatives against central differences, continuity of schedules. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "rootless/gait.h"

#define NJ 7

static const rr_GaitParams nodes[4] = {
    {0.5, 3.0, 2.0, 0.00}, {0.3, 4.0, 1.5, 0.20}, {0.6, 2.5, 2.2, -0.10}, {0.4, 3.5, 1.8, 0.05}};
static const double times[4] = {0.0, 0.7, 1.5, 2.0};

static rr_Gait schedule(void) {
  rr_Gait g = {4, times, nodes, 0.4, NULL, 0};
  return g;
}

/* rates and accelerations are the time derivatives of the reference */
static void check_time_derivatives(const rr_Gait *g) {
  const double h = 1e-6;
  for (double t = -0.2; t < 2.4; t += 0.0731) {
    double th[NJ], thd[NJ], thdd[NJ], p[NJ], m[NJ], pd[NJ], md[NJ];
    rr_gait_reference(g, t, NJ, th, thd, thdd);
    rr_gait_reference(g, t + h, NJ, p, pd, NULL);
    rr_gait_reference(g, t - h, NJ, m, md, NULL);
    for (int j = 0; j < NJ; j++) {
      assert_true(fabs((p[j] - m[j]) / (2 * h) - thd[j]) < 1e-7);
      assert_true(fabs((pd[j] - md[j]) / (2 * h) - thdd[j]) < 1e-6);
    }
  }
}

static void test_constant_time_derivatives(void **state) {
  (void)state;
  rr_Gait g = rr_gait_constant(&nodes[0], 0.3);
  check_time_derivatives(&g);
  /* the closed form: A sin(omega t + j beta + psi0) + gamma */
  double th[NJ];
  rr_gait_reference(&g, 0.9, NJ, th, NULL, NULL);
  for (int j = 0; j < NJ; j++)
    assert_true(fabs(th[j] - (0.5 * sin(3.0 * 0.9 + j * 2.0 + 0.3))) < 1e-15);
}

static void test_schedule_time_derivatives(void **state) {
  (void)state;
  rr_Gait g = schedule();
  check_time_derivatives(&g);
}

/* the reference and its rate are continuous across the nodes */
static void test_schedule_continuity(void **state) {
  (void)state;
  rr_Gait g = schedule();
  for (int i = 0; i < 4; i++) {
    double a[NJ], ad[NJ], b[NJ], bd[NJ];
    rr_gait_reference(&g, times[i] - 1e-9, NJ, a, ad, NULL);
    rr_gait_reference(&g, times[i] + 1e-9, NJ, b, bd, NULL);
    for (int j = 0; j < NJ; j++) {
      assert_true(fabs(a[j] - b[j]) < 1e-7);
      assert_true(fabs(ad[j] - bd[j]) < 1e-6);
    }
  }
  /* at a node the parameters are the node's own */
  double th[NJ], phase[4];
  rr_gait_node_phases(&g, phase);
  rr_gait_reference(&g, times[2], NJ, th, NULL, NULL);
  for (int j = 0; j < NJ; j++)
    assert_true(fabs(th[j] - (nodes[2].amplitude * sin(phase[2] + j * nodes[2].phase_lag) +
                              nodes[2].offset)) < 1e-12);
}

static void check_param_derivatives(rr_Gait *g0, rr_GaitParams *params) {
  int np = rr_gait_nparams(g0);
  double dth[NJ * 16], dthd[NJ * 16], dthdd[NJ * 16];
  const double h = 1e-6;
  for (double t = 0.05; t < 2.3; t += 0.137) {
    int first, count;
    rr_gait_reference_dp(g0, t, NJ, dth, dthd, dthdd, &first, &count);
    for (int q = 0; q < np; q++) {
      /* the parameter itself: a node's (A, omega, beta, gamma), or phase0 */
      double *x = (g0->phase_param && q == np - 1) ? &g0->phase0 : (double *)&params[q / 4] + q % 4;
      double x0 = *x;
      double p[3][NJ], m[3][NJ];
      *x = x0 + h;
      rr_gait_reference(g0, t, NJ, p[0], p[1], p[2]);
      *x = x0 - h;
      rr_gait_reference(g0, t, NJ, m[0], m[1], m[2]);
      *x = x0;
      for (int j = 0; j < NJ; j++) {
        const double *an[3] = {dth, dthd, dthdd};
        for (int o = 0; o < 3; o++) {
          double fd = (p[o][j] - m[o][j]) / (2 * h);
          double a = an[o][j * np + q];
          if (fabs(fd - a) > 1e-6 * (1 + fabs(fd)))
            fail_msg("t %.3f param %d joint %d order %d: analytic %.10g, differences %.10g", t,
                     q, j, o, a, fd);
          if ((q < first || q >= first + count) && a != 0.0) fail_msg("outside the range");
        }
      }
    }
  }
}

static void test_constant_param_derivatives(void **state) {
  (void)state;
  rr_GaitParams p = nodes[1];
  rr_Gait g = rr_gait_constant(&p, 0.3);
  check_param_derivatives(&g, &p);
}

static void test_schedule_param_derivatives(void **state) {
  (void)state;
  rr_GaitParams p[4];
  memcpy(p, nodes, sizeof p);
  rr_Gait g = {4, times, p, 0.4, NULL, 0};
  check_param_derivatives(&g, p);
}

/* one shooting segment's gait: two nodes, the phase at the first a parameter */
static void test_segment_param_derivatives(void **state) {
  (void)state;
  rr_GaitParams p[2];
  memcpy(p, nodes + 1, sizeof p);
  const double seg[2] = {0.7, 1.5};
  rr_Gait g = {2, seg, p, 1.1, NULL, 1};
  assert_int_equal(rr_gait_nparams(&g), 9);
  check_param_derivatives(&g, p);
  rr_GaitParams c = nodes[0];
  rr_Gait k = rr_gait_constant(&c, 0.2);
  k.phase_param = 1;
  check_param_derivatives(&k, &c);
}

static void test_check(void **state) {
  (void)state;
  char err[128];
  double bad_times[4] = {0.0, 0.7, 0.7, 2.0};
  rr_Gait g = {4, bad_times, nodes, 0.4, NULL, 0};
  assert_int_equal(rr_gait_check(&g, err, sizeof err), RR_ERR_INPUT);
  rr_GaitParams p = nodes[0];
  p.frequency = NAN;
  rr_Gait c = rr_gait_constant(&p, 0);
  assert_int_equal(rr_gait_check(&c, err, sizeof err), RR_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_constant_time_derivatives),
      cmocka_unit_test(test_schedule_time_derivatives),
      cmocka_unit_test(test_schedule_continuity),
      cmocka_unit_test(test_constant_param_derivatives),
      cmocka_unit_test(test_schedule_param_derivatives),
      cmocka_unit_test(test_segment_param_derivatives),
      cmocka_unit_test(test_check),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
