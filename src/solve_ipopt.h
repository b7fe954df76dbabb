/* solve_ipopt.h: the shooting NLP solved by Ipopt (internal). */
#ifndef ROOTLESS_SOLVE_IPOPT_H
#define ROOTLESS_SOLVE_IPOPT_H

#include "shooting.h"

typedef struct rr_IpoptOutcome {
  int code;               /* Ipopt's ApplicationReturnStatus, for the record */
  int infeasible;         /* it stopped at a point of local infeasibility */
  char status[64];        /* its name */
  int iterations;
  double objective;       /* Ipopt's final objective */
  int interrupted;        /* stopped by the interrupt flag */
  rr_Status eval_status;  /* the last failed evaluation, RR_OK if none */
  char eval_error[512];
} rr_IpoptOutcome;

/* Solve from the guess z (nvar), leaving Ipopt's last iterate in z; viol is
 * Ipopt's constr_viol_tol (plan.ipopt may override it).
 * Returns RR_ERR_INPUT for a rejected option, RR_OK otherwise (the outcome
 * says how it went). */
rr_Status rr_solve_ipopt(rr_Shooting *sh, const rr_PlanOptions *opt, double viol, double *z,
                         rr_PlanCallback cb, void *user, int start, int starts,
                         const volatile sig_atomic_t *interrupt, rr_IpoptOutcome *out,
                         char *err, size_t errlen);

#endif
