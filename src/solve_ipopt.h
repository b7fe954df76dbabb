/* solve_ipopt.h: the shooting NLP solved by Ipopt (internal). */
#ifndef ROOTLESS_SOLVE_IPOPT_H
#define ROOTLESS_SOLVE_IPOPT_H

#include "plan_history.h"
#include "shooting.h"

typedef struct rr_IpoptOutcome {
  int code;               /* Ipopt's ApplicationReturnStatus, for the record */
  int infeasible;         /* it stopped at a point of local infeasibility */
  char status[64];        /* its name */
  int iterations;
  double objective;       /* Ipopt's final objective */
  int interrupted;        /* stopped by the interrupt flag */
  int stalled;            /* stopped by the stall rule (status "Stalled") */
  rr_Status eval_status;  /* the last failed evaluation, RR_OK if none */
  char eval_error[512];
} rr_IpoptOutcome;

/* The stall rule: a solve stops at an iteration (from `stall` on, and not
 * before RR_IPOPT_STALL_WINDOW) where the least violation so far is not
 * below RR_IPOPT_STALL_RATIO of the least RR_IPOPT_STALL_WINDOW iterations
 * before: it has not halved its violation in that many iterations. */
#define RR_IPOPT_STALL_WINDOW 10
#define RR_IPOPT_STALL_RATIO 0.5

/* Solve from the guess z (nvar), leaving Ipopt's last iterate in z; viol is
 * Ipopt's constr_viol_tol (plan.ipopt may override it); stall: the stall
 * rule from that iteration on (0: never; out->stalled, status "Stalled").
 * Every iteration is offered to hist (may be NULL).
 * Returns RR_ERR_INPUT for a rejected option, RR_OK otherwise (the outcome
 * says how it went). */
rr_Status rr_solve_ipopt(rr_Shooting *sh, const rr_PlanOptions *opt, double viol, double *z,
                         int stall, rr_PlanCallback cb, void *user, int start, int starts,
                         const volatile sig_atomic_t *interrupt, rr__History *hist,
                         rr_IpoptOutcome *out,
                         char *err, size_t errlen);

/* Check solver options as plan.ipopt gives them, without solving and with
 * nothing printed: options that name files or print (output_file,
 * option_file_name, print_level, print_options_documentation, ...) or that
 * load a shared library (linear_solver other than mumps, HSL's mc19
 * scalings) are refused; the rest are set on a throwaway Ipopt problem whose
 * output is silenced first, so an unknown name or a bad value is told
 * without Ipopt's documentation. An integer-looking value of a real option
 * (obj_scaling_factor: 2) is made a number in opts, so that no solve prints
 * Ipopt's refusal of it as an integer. 0 when all are fine; else 1 with the index
 * of the first bad one in *bad and the reason in msg ("not accepted by
 * Ipopt: unknown option, or a value out of its range"). */
int rr__ipopt_options_check(rr_SolverOptions *opts, int *bad, char *msg, size_t len);

#endif
