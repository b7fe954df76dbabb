/* sim_impl.h: internals shared by the CVODES integrator files: the
 * integrator (struct rr_Sim) that sim_cvodes.c and sim_tangent.c share,
 * and the kernels behind it (linsol_structured.c, sundials_fast.c). */
#ifndef ROOTLESS_SIM_IMPL_H
#define ROOTLESS_SIM_IMPL_H

#include <math.h>
#include <signal.h>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "data_impl.h"
#include "rootless/sim.h"

struct rr_Sim {
  const rr_Model *model;
  rr_SimOptions opt;
  int nx, nh, n, nj; /* states, half of them, coordinates, joints */
  SUNContext ctx;
  void *cv;
  N_Vector y, q;
  N_Vector yt, ydt;           /* scratch for rr_sim_rhs */
  SUNMatrix J;
  SUNLinearSolver LS;
  rr_Data *d;
  rr_Gait gait;
  double *ref, *refd, *refdd; /* (nj) */
  double *Mv;                 /* (3 x n) nominal rows of M, prescribed drive */
  double Lvv[9];              /* Cholesky factor of M_vv, prescribed drive */
  double *dth, *dthd, *dthdd, *dtau, *w; /* (n) tangent scratch */
  double *dr, *drd, *drdd;    /* (nj) reference perturbation of one direction */
  double *tau, *qd, *dtau_a;  /* (nj) joint torques, rates, torque tangent */

  /* sensitivities: ns directions, np gait parameters */
  int ns, np, errcon, quad_errcon;
  int quad_off;               /* no quadratures (nor theirs) from the next reset */
  double energy_eps;          /* smoothing of max(P, 0) (W) */
  int ns_cap;
  size_t dp_cap, dref_cap;    /* doubles allocated in dp, dref */
  double *S0, *dp;            /* (ns x nx), (ns x np) */
  double *dref, *drefd, *drefdd; /* (nj x np) */
  N_Vector *yS, *qS;
  int cv_init, quad_init, sens_init, qsens_init;

  const volatile sig_atomic_t *interrupt;
  long ntangent;              /* analytic tangent directions evaluated */
  rr_Status rhs_status;
  char rhs_err[256];
  char cv_err[256];
  char err[768];
};

/* s->err reads WHAT ("WHAT failed with CV_FLAG" for a CVODES flag != 0); st returned */
rr_Status rr__sim_fail(rr_Sim *s, rr_Status st, const char *what, int flag);
/* A right-hand side callback's error, kept on the sim: singularities and
 * interruptions stop the integration (< 0 returned), non-finite values ask
 * CVODES to retry with a smaller step (> 0). */
int rr__sim_rhs_fail(rr_Sim *s, rr_Status st);
/* has the interrupt flag been raised? (then the callback's error, 1) */
int rr__sim_interrupted(rr_Sim *s);
/* joint torques and joint rates (nj each) at a state, into tau, qd, and the
 * ground power into *pf (sim_cvodes.c; the quadratures' integrands) */
rr_Status rr__sim_power_terms(rr_Sim *s, double t, const double *y, double *tau, double *qd,
                              double *pf);
/* max(x, 0) smoothed over a width e: (x + sqrt(x^2 + e^2)) / 2, and its slope */
static inline double rr__smooth_pos(double x, double e) { return 0.5 * (x + sqrt(x * x + e * e)); }
static inline double rr__smooth_pos_dx(double x, double e) {
  return 0.5 * (1.0 + x / sqrt(x * x + e * e));
}

/* The CVODES callbacks of sim_tangent.c (user data: the rr_Sim): the Newton
 * Jacobian, the forward-sensitivity right-hand side, and the quadratures'
 * sensitivities. */
int rr__sim_jac(realtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                N_Vector t2, N_Vector t3);
int rr__sim_sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector ydotv, N_Vector *yS,
                     N_Vector *ySdot, void *user, N_Vector tmp1, N_Vector tmp2);
int rr__sim_quad_sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector *yS, N_Vector qdot,
                          N_Vector *qSdot, void *user, N_Vector tmp, N_Vector tmpQ);

/* The structured Newton solver for second-order systems (linsol_structured.c):
 * a SUNLinearSolver for 2n-square CVODES Newton matrices. */
SUNLinearSolver rr__linsol_structured(sunindextype n, SUNContext ctx);

/* Replace the arithmetic of a serial vector or a dense matrix by kernels
 * compiled with the library (sundials_fast.c); the results are bit-for-bit
 * SUNDIALS' own. Clones made afterwards inherit them. Other kinds: no-op. */
void rr__nvector_fast_ops(N_Vector v);
void rr__dense_fast_ops(SUNMatrix A);

#endif
