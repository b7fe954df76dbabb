/* test_util.h: small helpers shared by the test programs (cmocka's). */
#ifndef ROOTLESS_TEST_UTIL_H
#define ROOTLESS_TEST_UTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "rootless/dynamics.h"
#include "rootless/model.h"
#include "rootless/plan.h"
#include "rootless/sim.h"

/* A deterministic uniform draw in [lo, hi) (xorshift), so failures repeat. */
static inline double tu_uniform(unsigned *seed, double lo, double hi) {
  unsigned x = *seed ? *seed : 2463534242u;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  *seed = x;
  return lo + (hi - lo) * ((double)x / 4294967296.0);
}

/* The planner tests' small, quick robot: 5 uniform-rod links (0.1 m, 0.1 kg,
 * 8.3e-5 kg m^2) on a PPR nominal mechanism and viscous ground (ct 0.1,
 * cn 1), with the given drive; K and D (4 joints each) or NULL for the
 * defaults. NULL with the reason in err when the model is refused. */
static inline rr_Model *tu_rod_robot(rr_DriveType drive, const double *K, const double *D,
                                     char *err, int errlen) {
  static const double l[5] = {0.1, 0.1, 0.1, 0.1, 0.1}, m[5] = {0.1, 0.1, 0.1, 0.1, 0.1};
  static const double J[5] = {8.3e-5, 8.3e-5, 8.3e-5, 8.3e-5, 8.3e-5};
  rr_ModelDef def = rr_default_model_def();
  def.nlinks = 5;
  def.length = l;
  def.mass = m;
  def.inertia = J;
  if (K) def.stiffness = K;
  if (D) def.damping = D;
  def.nominal = RR_NOMINAL_PPR;
  def.drive = drive;
  def.friction.ct = 0.1;
  def.friction.cn = 1.0;
  return rr_model_create(&def, err, errlen);
}

/* tu_rod_robot with the defaults, or soft, damped joints (K 50 N m/rad, D
 * 0.05 N m s/rad) when soft; the test fails when the model is refused */
static inline rr_Model *tu_rod(rr_DriveType drive, int soft) {
  static const double K[4] = {50, 50, 50, 50}, D[4] = {0.05, 0.05, 0.05, 0.05};
  char err[256];
  rr_Model *m = tu_rod_robot(drive, soft ? K : NULL, soft ? D : NULL, err, sizeof err);
  if (!m) fail_msg("%s", err);
  return m;
}

/* a tight simulation (rtol 1e-10, atol 1e-12) of gait g from p's initial
 * pose and rates, started at t = 0 in y (the rod: 14 states at most) */
static inline rr_Sim *tu_start_sim(const rr_PlanProblem *p, const rr_Gait *g, double *y) {
  rr_SimOptions so = rr_default_sim_options();
  so.rtol = 1e-10;
  so.atol = 1e-12;
  char err[256];
  rr_Sim *sim = rr_sim_create(p->model, &so, err, sizeof err);
  assert_non_null(sim);
  assert_int_equal(rr_initial_state(p->model, g, 0, p->head, p->nominal_rates, y, err, sizeof err), RR_OK);
  assert_int_equal(rr_sim_reset(sim, 0, y, g), RR_OK);
  return sim;
}

/* the end head pose of constant gait gp (at p's phase0) over T, simulated tightly */
static inline void tu_end_pose(const rr_PlanProblem *p, const rr_GaitParams *gp, double T,
                               double pose[3]) {
  rr_Gait g = rr_gait_constant(gp, p->phase0);
  double y[14];
  rr_Sim *sim = tu_start_sim(p, &g, y);
  assert_int_equal(rr_sim_advance(sim, T, y), RR_OK);
  rr_head_pose(p->model, y, pose);
  rr_sim_destroy(sim);
}

#endif
