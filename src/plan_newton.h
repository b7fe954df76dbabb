/* plan_newton.h: Gauss-Newton correction of a warm start (plan_newton.c; internal). */
#ifndef ROOTLESS_PLAN_NEWTON_H
#define ROOTLESS_PLAN_NEWTON_H

#include "shooting.h"

typedef struct rr__NewtonOutcome {
  int converged;    /* every constraint within tol at z */
  int iterations;   /* steps taken */
  double violation; /* the worst constraint violation at the last accepted iterate */
  int stages;       /* rr__plan_homotopy: the targets of its path reached */
  double lambda;    /* ... and how far along the path (1: the target) */
  char why[256];    /* why it did not converge */
} rr__NewtonOutcome;

/* The worst violation of the m rows at g (bounds gl, gu), and which rows a
 * correction step takes (the equalities and the inequalities past a bound:
 * rows[0..*nr-1], resid their signed distance to the bound; rows may be
 * NULL); *ss, when ss is not NULL, the sum of the squared distances, what
 * Levenberg-Marquardt lowers. HUGE_VAL (and *nr 0, *ss HUGE_VAL) when a row
 * is not finite. */
double rr__plan_violation(int m, const double *g, const double *gl, const double *gu, int *rows,
                          double *resid, int *nr, double *ss);
/* Minimum-norm Gauss-Newton steps on the equalities (and the violated
 * inequalities) of sh from z (n; updated in place: the converged point, or
 * the iterate of the lowest violation), at most maxit steps, until the worst violation is at
 * most tol. RR_OK whether or not it converged (out says); RR_ERR_INTERRUPTED
 * or RR_ERR_MEMORY otherwise. */
rr_Status rr__plan_newton(rr_Shooting *sh, double tol, int maxit, double *z, rr__NewtonOutcome *out);

/* Levenberg-Marquardt on the same rows from z (n; updated: the converged
 * point, or the last kept iterate, the lowest sum of squared violations):
 * the minimum-norm step damped, within a trust region on each variable's
 * share of its bounds' width, a trial kept when it lowers the sum of
 * squares as the linearization predicts (plan_newton.c); at most maxit kept
 * steps, one sensitivity run each, and one plain run per trial outside
 * Newton's regime (inside it the trial is the sensitivity run). Not for a
 * condensed transcription (out says so). RR_OK whether or not it converged
 * (out says); RR_ERR_INTERRUPTED or RR_ERR_MEMORY otherwise. */
rr_Status rr__plan_lm(rr_Shooting *sh, double tol, int maxit, double *z, rr__NewtonOutcome *out);

/* Continuation in the target (plan_homotopy.c): from z (n; updated: the
 * converged point, else the last stage reached), the target walked from
 * where z's gait ends to sh's target in stages (the first the whole way,
 * halved while they fail; the pose metric, heading weighted by rho (m/rad)), each corrected by
 * rr__plan_newton; the last to tol, at most budget steps in all; it gives up
 * when no stage of at least first_fraction of the way converges first (0:
 * the path's own floor). sh's
 * target is restored before it returns. RR_OK whether or not it converged
 * (out says); RR_ERR_INTERRUPTED or RR_ERR_MEMORY otherwise. */
rr_Status rr__plan_homotopy(rr_Shooting *sh, double rho, double tol, int budget,
                            double first_fraction, double *z, rr__NewtonOutcome *out);

/* what rr__plan_newton_start leaves in z0 when it does not land: the start,
 * the best iterate, or (a path) its last stage when it got RR_PLAN_HALFWAY
 * of the way; a path kept that way gives up when its first stages fail
 * below RR_PLAN_HALFWAY */
enum { RR_PLAN_KEEP_START = 0, RR_PLAN_KEEP_BEST = 1, RR_PLAN_KEEP_HALFWAY = 2 };
#define RR_PLAN_HALFWAY 0.5

/* how rr__plan_newton_start corrects: rr__plan_newton, rr__plan_homotopy's
 * path of targets, or rr__plan_lm */
enum { RR_PLAN_CORRECT_NEWTON = 0, RR_PLAN_CORRECT_PATH = 1, RR_PLAN_CORRECT_LM = 2 };

/* Levenberg-Marquardt steps from the problem's own guess in the reach race. */
#define RR_PLAN_LM_STEPS 30

/* Gauss-Newton steps the path from a map guess may take in all. */
#define RR_PLAN_PATH_STEPS 15

/* Steps a warm start may take before the full solve takes over. */
#define RR_PLAN_NEWTON_STEPS 6
/* Steps from the problem's guess in a plan with objective none. */
#define RR_PLAN_REACH_STEPS 10

/* The start z0 (n), corrected to tol by method (RR_PLAN_CORRECT_*; at most
 * maxit steps; rho weights the heading of a path of targets), and verified:
 * 1 when r then holds a reached plan (status, gait,
 * message; the work is counted by the caller from sh and by the
 * verification into r); 0 with why, for the full solve to take over from
 * z0, which with keep RR_PLAN_KEEP_BEST is replaced by the best iterate (with
 * RR_PLAN_KEEP_HALFWAY: by the path's last stage when it got at least
 * RR_PLAN_HALFWAY of the way, else z0 stays). *st: RR_OK, or
 * RR_ERR_INTERRUPTED / RR_ERR_MEMORY to stop. */
int rr__plan_newton_start(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_Shooting *sh,
                         double *z0, int keep, int maxit, double tol, int method, double rho,
                         const volatile sig_atomic_t *interrupt, rr_PlanResult *r, rr_Status *st,
                         char *why, size_t whylen);

#endif
