/* plan_descent.h: the objective minimized along the constraints from a
 * feasible gait (plan_descent.c; internal). */
#ifndef ROOTLESS_PLAN_DESCENT_H
#define ROOTLESS_PLAN_DESCENT_H
#include <signal.h>

#include "shooting.h"

typedef struct rr__DescentOutcome {
  int converged;  /* the predicted decrease fell under the tolerance (a stationary point) */
  int iterations; /* steps kept */
  double f0, f;   /* the objective at the start and at the end (plan.rtol) */
  char why[256];  /* why it stopped */
} rr__DescentOutcome;

/* Progress: each kept step k (1, 2, ...) reported to cb (when not NULL) as
 * iteration k of start `start` of `starts`; nonzero from cb stops the descent */
typedef struct rr__DescentReport {
  rr_PlanCallback cb;
  void *user;
  int start, starts;
} rr__DescentReport;

/* From z (n; feasible: every row within tol), steps along the constraints,
 * each taken back onto them (chord or Gauss-Newton steps, plan_newton.c) and
 * kept when it lowers the Lagrangian f + lambda^T r; at most maxit steps.
 * z is updated to the kept iterate of the lowest objective (feasible; out->f
 * <= out->f0, at sh's tolerances). rep: progress, or NULL. RR_OK however it
 * stopped (out says); RR_ERR_INTERRUPTED or RR_ERR_MEMORY otherwise (z as
 * it was). Single shooting over the gait (a fixed horizon) is what it was
 * measured on. */
rr_Status rr__plan_descend(rr_Shooting *sh, double tol, int maxit, const rr__DescentReport *rep, double *z,
                           rr__DescentOutcome *out);

/* Steps the polish of a reached gait may take. */
#define RR_PLAN_DESCENT_STEPS 100

/* The polish of a reached gait z (n; updated) by rr__plan_descend to tol,
 * verified into r (gait, status, message, history; the work is counted by
 * the caller from sh and by the verification into r): 1 when r is then
 * reached; 0 with r not reached and its message saying why (its gait the
 * descent's), or with *st RR_ERR_INTERRUPTED / RR_ERR_MEMORY to stop. */
int rr__plan_descend_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_Shooting *sh,
                           double *z, double tol, const rr__DescentReport *rep,
                           const volatile sig_atomic_t *interrupt, rr_PlanResult *r, rr_Status *st);
#endif
