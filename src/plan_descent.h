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

/* From z (n; feasible: every row within tol), steps along the constraints
 * that lower sh's objective, each taken back onto the constraints by
 * Gauss-Newton (plan_newton.c) and kept when the objective falls; at most
 * maxit steps. z is updated to the last kept step (feasible, its objective
 * out->f <= out->f0). RR_OK however it stopped (out says); RR_ERR_INTERRUPTED
 * or RR_ERR_MEMORY otherwise. Single shooting over the gait (a fixed
 * horizon) is what it was measured on. */
rr_Status rr__plan_descend(rr_Shooting *sh, double tol, int maxit, double *z, rr__DescentOutcome *out);

/* Steps the polish of a reached gait may take. */
#define RR_PLAN_DESCENT_STEPS 100

/* The polish of a reached gait z (n; updated) by rr__plan_descend to tol,
 * verified into r (gait, status, message, history; the work is counted by
 * the caller from sh and by the verification into r): 1 when r is then
 * reached; 0 with r not reached and its message saying why (its gait the
 * descent's), or with *st RR_ERR_INTERRUPTED / RR_ERR_MEMORY to stop. */
int rr__plan_descend_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_Shooting *sh,
                           double *z, double tol, const volatile sig_atomic_t *interrupt,
                           rr_PlanResult *r, rr_Status *st);
#endif
