/* plan_impl.h: what the planner's files share (internal). */
#ifndef ROOTLESS_PLAN_IMPL_H
#define ROOTLESS_PLAN_IMPL_H

#include "rootless/plan.h"

/* threads to use: plan.threads, or one per core */
int rr__plan_threads(const rr_PlanOptions *o);
/* start k's gait: the problem's for k = 0, then spread over the bounds */
void rr__plan_guess(const rr_PlanProblem *prob, const rr_PlanOptions *o, int k,
                    rr_GaitParams *out);
/* the planner's integrator: the problem's simulation.* (method, linear
 * solver, max_step, max_steps) at tolerances rtol, atol */
rr_SimOptions rr__plan_sim_options(const rr_PlanProblem *prob, double rtol, double atol);
/* Simulate r's gait over r->horizon at the verification tolerance; fill
 * r->head, com, reached, errors, the objective and the peak joint torque
 * (sampled along the way), and count the work: rr_replay with
 * rr_plan_replay_options. */
rr_Status rr__plan_verify(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                          rr_PlanResult *r, const volatile sig_atomic_t *interrupt, char *err,
                          size_t errlen);
/* rr__plan_verify, a failed run put in words: "the verification run of the
 * GAIT failed: ERROR" (ERROR to 400 characters), then " (NOTE)" (ERROR to
 * 280 then) unless note is NULL. With why NULL those words are r's verdict
 * (r->status RR_PLAN_FAILED, r->message); else they go to why (whylen
 * bytes) and r's status and message are left alone. 1 when the run
 * succeeded; else 0 with *st RR_ERR_INTERRUPTED (nothing said) or RR_OK. */
int rr__plan_verified(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanResult *r,
                      const volatile sig_atomic_t *interrupt, const char *gait, const char *note,
                      char *why, size_t whylen, rr_Status *st);
/* does r's verified peak torque exceed plan.torque_limit (beyond the slack)? */
int rr__plan_torque_exceeded(const rr_PlanOptions *opt, const rr_PlanResult *r);
/* position and heading errors of a reached pose (free components ignored) */
void rr__plan_errors(const rr_Target *t, const double reached[3], double *pos, double *head);
int rr__plan_within(const rr_PlanProblem *prob, const rr_PlanResult *r);
/* is a a better result than b? */
int rr__plan_better(const rr_PlanResult *a, const rr_PlanResult *b);

/* wall-clock time (s) */
double rr__plan_wall(void);
/* r's arrays for nnodes nodes; 0 when out of memory */
int rr__plan_result_alloc(rr_PlanResult *r, int nnodes);
/* move src into dst (dst's arrays freed first, src cleared) */
void rr__plan_take(rr_PlanResult *dst, rr_PlanResult *src);
/* A result that holds no arrays, made blank: zeroed, but RR_PLAN_FAILED
 * (zero is RR_PLAN_REACHED) and no Jacobian check, until a verification
 * says otherwise. */
void rr__plan_result_blank(rr_PlanResult *r);

/* The planner on Ipopt (plan_ipopt.c), rr_plan's contract after its checks. */
rr_Status rr__plan_ipopt(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                         void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                         char *err, size_t errlen);

/* One start k of a plan into r, reporting to cb (the status of the call returned). */
typedef rr_Status (*rr__PlanStartFn)(void *ctx, int k, rr_PlanCallback cb, void *user,
                                     rr_PlanResult *r);
/* Run starts 0..starts-1 in up to `workers` processes at once (plan_starts.c):
 * results[k] and status[k] for each; cb is called in this process. Every
 * slot is written: a start that did not run holds RR_PLAN_FAILED, its reason
 * and an error status (RR_ERR_INTERRUPTED when an interrupt came first,
 * RR_ERR_MEMORY when the pool could not be made, which is also returned). */
rr_Status rr__plan_starts_parallel(int starts, int workers, rr__PlanStartFn fn, void *ctx,
                                   rr_PlanCallback cb, void *user,
                                   const volatile sig_atomic_t *interrupt, rr_PlanResult *results,
                                   rr_Status *status);

#endif
