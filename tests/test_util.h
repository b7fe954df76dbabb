/* test_util.h: small helpers shared by the test programs. */
#ifndef ROOTLESS_TEST_UTIL_H
#define ROOTLESS_TEST_UTIL_H

#include "rootless/model.h"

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

#endif
