/* rootless/replay.h: one verified run of a gait.
 *
 * rr_replay simulates a gait (constant or a schedule) from the initial state
 * over [0, T] and reports what the planner's verification decides on: the
 * end pose, the centre of mass at both ends, the quadratures, and the peak
 * joint torque sampled along the way. The planner verifies every returned
 * gait with it (rr_plan_replay_options gives its settings), the targets
 * library prices plans with it, and `rootless plan --trajectory` writes its
 * samples: all three are the same run.
 *
 * The run is one CVODES run in normal mode: its steps do not depend on the
 * sample and torque times, except through the first of them, from which
 * CVODES estimates its first step. So a replay with samples no finer than
 * its torque times (the trajectory CSV's 0.01 s against the verification's
 * RR_PLAN_TORQUE_STEP) repeats a run without samples bit for bit; with finer
 * samples, or without torque times, it agrees to the integration tolerance. */
#ifndef ROOTLESS_REPLAY_H
#define ROOTLESS_REPLAY_H

#include <signal.h>
#include <stddef.h>

#include "rootless/gait.h"
#include "rootless/model.h"
#include "rootless/observe.h"
#include "rootless/sim.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rr_ReplayOptions {
  rr_SimOptions sim;       /* the integrator: rtol, atol, method, linear_solver, max_step;
                              max_steps bounds the whole run (duration and output_step
                              are not used) */
  double energy_smoothing; /* RR_QUAD_ENERGY's width (W), rr_sim_set_energy_smoothing */
  long torque_samples;     /* peak torque at at least this many evenly spaced times */
  double torque_step;      /* and at most this far apart (s); 0 and 0: no peak torque */
  double sample_step;      /* with a sample function: samples at 0, dt, 2 dt, ..., T (s) */
} rr_ReplayOptions;

/* One sample: the observation at o->t and the integrator state y. Return
 * nonzero to stop the replay (rr_replay then returns RR_ERR_INTERRUPTED). */
typedef int (*rr_ReplaySampleFn)(const rr_Observation *o, const double *y, void *user);

typedef struct rr_ReplayResult {
  double head[3];           /* head pose at T (m, m, rad) */
  double com_start[2];      /* centre of mass at 0 (m) */
  double com[2];            /* and at T */
  double quad[RR_NQUAD];    /* quadratures over [0, T] */
  double peak_torque;       /* the largest |tau_j| at the torque times (N m) */
  double peak_torque_time;  /* when (s) */
  int peak_torque_joint;    /* which joint (1-based); 0: no torque sampled */
  rr_SimStats stats;        /* of the whole run */
} rr_ReplayResult;

/* Simulate gait g over [0, T] from the initial state at head pose head0
 * with nominal rates `rates` (rr_initial_state). fn (may be NULL) receives
 * the samples; interrupt (may be NULL) stops the run when nonzero. Returns
 * RR_OK with *out filled, or the failure with a message in err (err may be
 * NULL). The model and gait must outlive the call; nothing is kept. */
rr_Status rr_replay(const rr_Model *m, const rr_Gait *g, double T, const double head0[3],
                    rr_NominalRates rates, const rr_ReplayOptions *o, rr_ReplaySampleFn fn,
                    void *user, const volatile sig_atomic_t *interrupt, rr_ReplayResult *out,
                    char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
