/* schedule_impl.h: the layout of a planned schedule in time, shared by the
 * shooting transcription and both planners (internal). */
#ifndef ROOTLESS_SCHEDULE_IMPL_H
#define ROOTLESS_SCHEDULE_IMPL_H

#include <math.h>

#include "rootless/plan.h"

/* nodes of the planned gait: 1 (constant), plan.nodes (at least 2) in one
 * segment, else plan.segments + 1 */
static inline int rr__schedule_nodes(const rr_PlanOptions *o) {
  if (o->mode != RR_PLAN_SCHEDULE) return 1;
  return o->segments == 1 ? (o->nodes >= 2 ? o->nodes : 2) : o->segments + 1;
}

/* node k of K over [0, T]: evenly spaced, the last at T exactly (0 for K = 1) */
static inline double rr__schedule_time(int k, int K, double T) {
  return K == 1 ? 0.0 : k + 1 == K ? T : k * T / (K - 1);
}

/* the node of an nnodes-node guess nearest in time to node i of K */
static inline int rr__schedule_nearest(int i, int K, int nnodes) {
  return nnodes == 1 || K == 1 ? 0 : (int)lround((double)i * (nnodes - 1) / (K - 1));
}

#endif
