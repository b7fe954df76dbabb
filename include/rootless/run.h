/* rootless/run.h: one simulation from an initial state, sampled at the
 * output step, delivered to a callback or written into a caller's array.
 *
 * The samples are at t_k = k dt for k = 0 .. n-1 with the last one exactly
 * at the duration T, n = rr_run_nsamples(T, dt) (the initial state is the
 * first sample). Each is an rr_Observation (rootless/observe.h) and the
 * integrator state y; as a row it has the columns of rootless/trajectory.h,
 * the trajectory CSV's.
 *
 * Stopping: the callback returns nonzero, or the interrupt flag (may be
 * NULL; set by a signal handler) becomes nonzero. The flag is watched in the
 * right-hand side and before every sample, so a run of many short output
 * steps stops as promptly as one of few long ones. Either way the run ends
 * with RR_ERR_INTERRUPTED. */
#ifndef ROOTLESS_RUN_H
#define ROOTLESS_RUN_H

#include <signal.h>

#include "rootless/gait.h"
#include "rootless/model.h"
#include "rootless/observe.h"
#include "rootless/plan.h"
#include "rootless/problem.h"
#include "rootless/sim.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Called at every output time with the observation (its q, qd, tau arrays
 * valid during the call only) and the state y (rr_model_nstates). Return 0
 * to go on, nonzero to stop the run. */
typedef int (*rr_SampleFn)(const rr_Observation *o, const double *y, void *user);

typedef struct rr_RunResult {
  rr_Status status;       /* RR_OK when every sample was delivered */
  char message[1024];     /* why not ("at t = 2.5 s: ...", "interrupted at t = ..."); "" */
  long samples;           /* samples delivered */
  double t_end;           /* time of the last sample delivered (s) */
  double quad[RR_NQUAD];  /* the quadratures (rootless/sim.h) from 0 to the time reached */
  rr_SimStats stats;      /* integrator counts of the run */
  double wall_time;       /* s */
} rr_RunResult;

/* Number of samples of a run of duration T sampled every dt (both > 0):
 * ceil(T / dt - 1e-9) + 1; 0 when T or dt is not > 0, -1 when too many to count. */
long rr_run_nsamples(double duration, double output_step);

/* The loop on an integrator the caller made and configured (tolerances,
 * energy smoothing, sensitivities): reset it at t = 0 to y0 under gait g and
 * sample it over [0, duration]. m is sim's model. interrupt (may be NULL)
 * is also given to the integrator (rr_sim_set_interrupt). Returns res->status. */
rr_Status rr_run_sim(rr_Sim *sim, const rr_Model *m, const rr_Gait *g, const double *y0,
                     double duration, double output_step, rr_SampleFn fn, void *user,
                     const volatile sig_atomic_t *interrupt, rr_RunResult *res);

/* A model and gait built in code: an integrator with options opt (duration,
 * output step, tolerances, method), started from the head pose (x, y, phi)
 * with the joints on the reference (rr_initial_state). */
rr_Status rr_run(const rr_Model *m, const rr_Gait *g, const rr_SimOptions *opt,
                 const double head[3], rr_NominalRates rates, rr_SampleFn fn, void *user,
                 const volatile sig_atomic_t *interrupt, rr_RunResult *res);

/* A loaded problem: its robot, initial pose and simulation settings, under
 * its constant gait, or (plan not NULL) under a plan result's gait over the
 * plan's horizon at the plan's verification tolerances (plan.verify_rtol,
 * plan.verify_atol), as `rootless plan --trajectory` replays it. */
rr_Status rr_problem_run(const rr_Problem *p, const rr_PlanResult *plan, rr_SampleFn fn,
                         void *user, const volatile sig_atomic_t *interrupt, rr_RunResult *res);

/* Samples rr_problem_run delivers for p (and plan, may be NULL). */
long rr_problem_nsamples(const rr_Problem *p, const rr_PlanResult *plan);

/* rr_problem_run into the caller's array rows (maxrows x rr_trajectory_ncols(
 * p->links - 1), row-major): one row per sample, RR_ERR_INPUT before any
 * work when maxrows < rr_problem_nsamples. fn (may be NULL) is called after
 * each row is written, and may stop the run. A row that is not finite ends
 * the run with RR_ERR_NONFINITE and the column named in the message. */
rr_Status rr_problem_simulate(const rr_Problem *p, const rr_PlanResult *plan, double *rows,
                              long maxrows, rr_SampleFn fn, void *user,
                              const volatile sig_atomic_t *interrupt, rr_RunResult *res);

#ifdef __cplusplus
}
#endif
#endif
