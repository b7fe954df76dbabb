/* sim_cvodes.c: the model on SUNDIALS CVODES.
 *
 * The right-hand side is the forward dynamics (dynamics.c); the Newton
 * Jacobian and the forward-sensitivity right-hand side are built from the
 * analytic tangent of inverse dynamics (tangent.c):
 *   d theta_ddot = M^-1 (d tau_e - dID(d theta, d theta_dot, 0)),
 * so CVODES never differences the right-hand side. Nothing here allocates
 * after rr_sim_create except when a reset enlarges the sensitivity set. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "data_impl.h"
#include "rootless/sim.h"
#include "sim_impl.h"

/* default smoothing power of the positive-power integrand (W) */
#define RR_ENERGY_SMOOTHING 1e-2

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

/* --- messages -------------------------------------------------------------- */

static void err_handler(int code, const char *module, const char *function, char *msg,
                        void *user) {
  rr_Sim *s = user;
  (void)code;
  snprintf(s->cv_err, sizeof s->cv_err, "%s/%s: %s", module, function, msg);
}

static rr_Status fail(rr_Sim *s, rr_Status st, const char *what, int flag) {
  if (flag != 0) {
    char *name = CVodeGetReturnFlagName(flag);
    snprintf(s->err, sizeof s->err, "%s failed with %s", what, name ? name : "?");
    free(name);
  } else {
    snprintf(s->err, sizeof s->err, "%s", what);
  }
  return st;
}

/* RHS callbacks report errors through the sim: singularities and
 * interruptions stop the integration (< 0), non-finite values ask CVODES to
 * retry with a smaller step (> 0). */
static int rhs_fail(rr_Sim *s, rr_Status st) {
  s->rhs_status = st;
  snprintf(s->rhs_err, sizeof s->rhs_err, "%s", rr_data_error(s->d));
  return st == RR_ERR_NONFINITE ? 1 : -1;
}

static int interrupted(rr_Sim *s) {
  if (s->interrupt && *s->interrupt) {
    s->rhs_status = RR_ERR_INTERRUPTED;
    snprintf(s->rhs_err, sizeof s->rhs_err, "interrupted");
    return 1;
  }
  return 0;
}

/* --- the base pass shared by the Jacobian and the sensitivities ------------------ */

/* Kinematics, wrenches at the state's accelerations, and the factor of M
 * (compliant) or M_vv (prescribed). Leaves the full theta, theta_dot in
 * d->v1, d->v2 for the prescribed drive. */
static rr_Status base_pass(rr_Sim *s, double t, const double *y, const double *ydot) {
  const rr_Model *m = s->model;
  const int n = s->n, nj = s->nj;
  rr_Data *d = s->d;
  rr_Status st;
  if (m->drive == RR_DRIVE_COMPLIANT) {
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, NULL);
    if ((st = rr__id_base(m, d, y, y + n, ydot + n)) != RR_OK) return st;
    return rr__factor_mass_matrix(m, d);
  }
  rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, s->refdd);
  double *th = d->v1, *thd = d->v2, *thdd = d->v3;
  memcpy(th, y, 3 * sizeof(double));
  memcpy(thd, y + 3, 3 * sizeof(double));
  memcpy(thdd, ydot + 3, 3 * sizeof(double));
  memcpy(th + 3, s->ref, (size_t)nj * sizeof(double));
  memcpy(thd + 3, s->refd, (size_t)nj * sizeof(double));
  memcpy(thdd + 3, s->refdd, (size_t)nj * sizeof(double));
  if ((st = rr__id_base(m, d, th, thd, thdd)) != RR_OK) return st;
  rr__mass_matrix_vrows(m, d, s->Mv);
  double Mvv[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Mvv[3 * i + j] = s->Mv[i * n + j];
  if (rru_cholesky(3, Mvv, s->Lvv) != 0) {
    snprintf(d->err, sizeof d->err, "M_vv is not positive definite");
    return RR_ERR_SINGULAR;
  }
  return RR_OK;
}

/* d theta_ddot (compliant, n) or d theta_v_ddot (prescribed, 3) along the
 * direction in s->dth, s->dthd (and s->dthdd, prescribed) with reference
 * perturbations dr, drd (nj, may be NULL); result in s->w. */
static void accel_tangent(rr_Sim *s, const double *dr, const double *drd) {
  const rr_Model *m = s->model;
  const int n = s->n, nj = s->nj;
  s->ntangent++;
  if (m->drive == RR_DRIVE_COMPLIANT) {
    rr__id_tangent(m, s->d, s->dth, s->dthd, NULL, s->dtau);
    for (int i = 0; i < n; i++) s->w[i] = -s->dtau[i];
    for (int j = 0; j < nj; j++)
      s->w[3 + j] += m->K[j] * ((dr ? dr[j] : 0.0) - s->dth[3 + j]) +
                     m->D[j] * ((drd ? drd[j] : 0.0) - s->dthd[3 + j]);
    rru_cholesky_solve(n, s->d->L, s->w);
    return;
  }
  rr__id_tangent(m, s->d, s->dth, s->dthd, s->dthdd, s->dtau);
  for (int i = 0; i < 3; i++) s->w[i] = -s->dtau[i];
  rru_cholesky_solve(3, s->Lvv, s->w);
}

/* --- CVODES callbacks ---------------------------------------------------------- */

static int rhs(realtype t, N_Vector yv, N_Vector ydotv, void *user) {
  rr_Sim *s = user;
  const rr_Model *m = s->model;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydotv);
  const int nh = s->nh, nj = s->nj;
  rr_Status st;
  if (interrupted(s)) return -1;
  memcpy(yd, y + nh, (size_t)nh * sizeof(double));
  if (m->drive == RR_DRIVE_COMPLIANT) {
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, NULL);
    st = rr_forward_dynamics(m, s->d, y, y + nh, s->ref, s->refd, yd + nh);
  } else {
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, s->refdd);
    st = rr_forward_dynamics_prescribed(m, s->d, y, y + 3, s->ref, s->refd, s->refdd, yd + 3,
                                        NULL);
  }
  return st == RR_OK ? 0 : rhs_fail(s, st);
}

static int jac(realtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
               N_Vector t2, N_Vector t3) {
  (void)t1;
  (void)t2;
  (void)t3;
  rr_Sim *s = user;
  const int nh = s->nh;
  rr_Status st = base_pass(s, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(fy));
  if (st != RR_OK) return rhs_fail(s, st);
  /* J = [0 I; d a / d x, d a / d v], column by column */
  SUNMatZero(J);
  realtype **col = SM_COLS_D(J);
  for (int i = 0; i < nh; i++) col[nh + i][i] = 1.0;
  memset(s->dthdd, 0, (size_t)s->n * sizeof(double));
  for (int half = 0; half < 2; half++)
    for (int j = 0; j < nh; j++) {
      memset(s->dth, 0, (size_t)s->n * sizeof(double));
      memset(s->dthd, 0, (size_t)s->n * sizeof(double));
      (half == 0 ? s->dth : s->dthd)[j] = 1.0;
      accel_tangent(s, NULL, NULL);
      double *c = col[half * nh + j];
      for (int i = 0; i < nh; i++) c[nh + i] = s->w[i];
    }
  return 0;
}

/* reference perturbation of direction i: dr = dref dp_i, over the columns
 * [first, first + count) that can be nonzero */
static void ref_direction(const rr_Sim *s, const double *dref, int i, int first, int count,
                          double *out) {
  const double *dpi = s->dp + (size_t)i * s->np;
  for (int j = 0; j < s->nj; j++) {
    const double *row = dref + (size_t)j * s->np;
    double v = 0;
    for (int p = first; p < first + count; p++) v += row[p] * dpi[p];
    out[j] = v;
  }
}

/* the tangent direction of sensitivity i: state part from yS, reference part
 * from the gait (prescribed: the joints are the reference) */
static void load_direction(rr_Sim *s, const double *si, int i, int first, int count,
                           double *dr, double *drd, double *drdd) {
  const int n = s->n, nh = s->nh, nj = s->nj;
  if (s->np > 0) {
    ref_direction(s, s->dref, i, first, count, dr);
    ref_direction(s, s->drefd, i, first, count, drd);
    if (drdd) ref_direction(s, s->drefdd, i, first, count, drdd);
  } else {
    memset(dr, 0, (size_t)nj * sizeof(double));
    memset(drd, 0, (size_t)nj * sizeof(double));
    if (drdd) memset(drdd, 0, (size_t)nj * sizeof(double));
  }
  if (s->model->drive == RR_DRIVE_COMPLIANT) {
    memcpy(s->dth, si, (size_t)n * sizeof(double));
    memcpy(s->dthd, si + n, (size_t)n * sizeof(double));
    return;
  }
  memcpy(s->dth, si, 3 * sizeof(double));
  memcpy(s->dthd, si + nh, 3 * sizeof(double));
  memset(s->dthdd, 0, 3 * sizeof(double));
  memcpy(s->dth + 3, dr, (size_t)nj * sizeof(double));
  memcpy(s->dthd + 3, drd, (size_t)nj * sizeof(double));
  if (drdd) memcpy(s->dthdd + 3, drdd, (size_t)nj * sizeof(double));
  else memset(s->dthdd + 3, 0, (size_t)nj * sizeof(double));
}

static void gait_derivatives(rr_Sim *s, double t, int *first, int *count) {
  *first = 0;
  *count = 0;
  if (s->np > 0)
    rr_gait_reference_dp(&s->gait, t, s->nj, s->dref, s->drefd, s->drefdd, first, count);
}

static int sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector ydotv, N_Vector *yS,
                    N_Vector *ySdot, void *user, N_Vector tmp1, N_Vector tmp2) {
  (void)tmp1;
  (void)tmp2;
  rr_Sim *s = user;
  const int nh = s->nh;
  if (interrupted(s)) return -1;
  rr_Status st = base_pass(s, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydotv));
  if (st != RR_OK) return rhs_fail(s, st);
  int first, count;
  gait_derivatives(s, t, &first, &count);
  for (int i = 0; i < Ns; i++) {
    const double *si = N_VGetArrayPointer(yS[i]);
    double *out = N_VGetArrayPointer(ySdot[i]);
    load_direction(s, si, i, first, count, s->dr, s->drd, s->drdd);
    accel_tangent(s, s->dr, s->drd);
    memcpy(out, si + nh, (size_t)nh * sizeof(double));
    memcpy(out + nh, s->w, (size_t)nh * sizeof(double));
  }
  return 0;
}

/* max(x, 0) smoothed over a width e: (x + sqrt(x^2 + e^2)) / 2 */
static double smooth_pos(double x, double e) { return 0.5 * (x + sqrt(x * x + e * e)); }
static double smooth_pos_dx(double x, double e) { return 0.5 * (1.0 + x / sqrt(x * x + e * e)); }

/* joint torques, joint rates and ground power at a state, into tau, qd */
static rr_Status power_terms(rr_Sim *s, double t, const double *y, double *tau, double *qd,
                             double *pf) {
  const rr_Model *m = s->model;
  const int n = s->n, nj = s->nj;
  rr_Data *d = s->d;
  rr_Status st;
  if (m->drive == RR_DRIVE_COMPLIANT) {
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, NULL);
    if ((st = rr__kin_positions(m, d, y)) != RR_OK) return st;
    rr__kin_velocities(m, d, y + n);
    rr__friction(m, d);
    rr_drive_torques(m, y + 3, y + n + 3, s->ref, s->refd, tau);
    memcpy(qd, y + n + 3, (size_t)nj * sizeof(double));
  } else {
    double thdd[3];
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, s->refdd);
    st = rr_forward_dynamics_prescribed(m, d, y, y + 3, s->ref, s->refd, s->refdd, thdd, tau);
    if (st != RR_OK) return st;
    memcpy(qd, s->refd, (size_t)nj * sizeof(double));
  }
  double p = 0;
  for (int k = 0; k < m->N; k++)
    p += d->F[3 * k] * d->cd[2 * k] + d->F[3 * k + 1] * d->cd[2 * k + 1] +
         d->F[3 * k + 2] * d->Om[k];
  *pf = p;
  return RR_OK;
}

static int quad_rhs(realtype t, N_Vector yv, N_Vector qdot, void *user) {
  rr_Sim *s = user;
  double *tau = s->tau, *qd = s->qd, pf;
  rr_Status st = power_terms(s, t, N_VGetArrayPointer(yv), tau, qd, &pf);
  if (st != RR_OK) return rhs_fail(s, st);
  double effort = 0, energy = 0, work = 0;
  for (int j = 0; j < s->nj; j++) {
    double pw = tau[j] * qd[j];
    effort += tau[j] * tau[j];
    energy += smooth_pos(pw, s->energy_eps);
    work += pw;
  }
  double *q = N_VGetArrayPointer(qdot);
  q[RR_QUAD_EFFORT] = effort;
  q[RR_QUAD_ENERGY] = energy;
  q[RR_QUAD_DRIVE_WORK] = work;
  q[RR_QUAD_FRICTION_WORK] = pf;
  return 0;
}

static int quad_sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector *yS, N_Vector qdot,
                         N_Vector *qSdot, void *user, N_Vector tmp, N_Vector tmpQ) {
  (void)qdot;
  (void)tmp;
  (void)tmpQ;
  rr_Sim *s = user;
  const rr_Model *m = s->model;
  const int n = s->n, nj = s->nj;
  const double *y = N_VGetArrayPointer(yv);
  double *tau = s->tau, *qd = s->qd, pf, ydot[6];
  rr_Status st = power_terms(s, t, y, tau, qd, &pf);
  if (st != RR_OK) return rhs_fail(s, st);
  /* the base pass needs the accelerations: the prescribed drive's come from
   * its forward dynamics, the compliant drive's do not enter the quantities */
  if (m->drive == RR_DRIVE_PRESCRIBED) {
    memcpy(ydot, y + 3, 3 * sizeof(double));
    st = rr_forward_dynamics_prescribed(m, s->d, y, y + 3, s->ref, s->refd, s->refdd, ydot + 3,
                                        NULL);
    if (st == RR_OK) st = base_pass(s, t, y, ydot);
  } else {
    st = rr__id_base(m, s->d, y, y + n, NULL);
  }
  if (st != RR_OK) return rhs_fail(s, st);
  int first, count;
  gait_derivatives(s, t, &first, &count);
  double *dr = s->dr, *drd = s->drd, *drdd = s->drdd, *dtau_a = s->dtau_a;
  rr_Data *d = s->d;
  for (int i = 0; i < Ns; i++) {
    const double *si = N_VGetArrayPointer(yS[i]);
    double *out = N_VGetArrayPointer(qSdot[i]);
    load_direction(s, si, i, first, count, dr, drd, drdd);
    const double *dqd;
    if (m->drive == RR_DRIVE_COMPLIANT) {
      s->ntangent++;
      rr__id_tangent(m, d, s->dth, s->dthd, NULL, s->dtau);
      for (int j = 0; j < nj; j++)
        dtau_a[j] = m->K[j] * (dr[j] - s->dth[3 + j]) + m->D[j] * (drd[j] - s->dthd[3 + j]);
      dqd = s->dthd + 3;
    } else {
      accel_tangent(s, NULL, NULL); /* s->w = d theta_v_ddot; s->dtau at d theta_v_ddot = 0 */
      for (int j = 0; j < nj; j++) {
        double v = s->dtau[3 + j];
        for (int r = 0; r < 3; r++) v += s->Mv[r * n + 3 + j] * s->w[r];
        dtau_a[j] = v;
      }
      dqd = drd;
    }
    double de = 0, den = 0, dw = 0, dpf = 0;
    for (int j = 0; j < nj; j++) {
      double pw = tau[j] * qd[j], dpw = dtau_a[j] * qd[j] + tau[j] * dqd[j];
      de += 2.0 * tau[j] * dtau_a[j];
      den += smooth_pos_dx(pw, s->energy_eps) * dpw;
      dw += dpw;
    }
    for (int k = 0; k < m->N; k++)
      dpf += d->dF[3 * k] * d->cd[2 * k] + d->dF[3 * k + 1] * d->cd[2 * k + 1] +
             d->dF[3 * k + 2] * d->Om[k] + d->F[3 * k] * d->dcd[2 * k] +
             d->F[3 * k + 1] * d->dcd[2 * k + 1] + d->F[3 * k + 2] * d->dOm[k];
    out[RR_QUAD_EFFORT] = de;
    out[RR_QUAD_ENERGY] = den;
    out[RR_QUAD_DRIVE_WORK] = dw;
    out[RR_QUAD_FRICTION_WORK] = dpf;
  }
  return 0;
}

/* --- life cycle ----------------------------------------------------------------- */

rr_Sim *rr_sim_create(const rr_Model *model, const rr_SimOptions *opt, char *err, int errlen) {
  if (!model || !opt) {
    if (err) snprintf(err, (size_t)errlen, "rr_sim_create: no model or options");
    return NULL;
  }
  if (rr_sim_options_check(opt, err, errlen) != RR_OK) return NULL;
  rr_Sim *s = calloc(1, sizeof *s);
  if (!s) goto oom;
  s->model = model;
  s->opt = *opt;
  s->nx = rr_model_nstates(model);
  s->nh = s->nx / 2;
  s->n = model->n;
  s->nj = model->nj;
  s->quad_errcon = 0;
  s->energy_eps = RR_ENERGY_SMOOTHING;
  if (SUNContext_Create(NULL, &s->ctx) != 0) goto oom;
  s->cv = CVodeCreate(opt->method == RR_METHOD_ADAMS ? CV_ADAMS : CV_BDF, s->ctx);
  s->y = N_VNew_Serial(s->nx, s->ctx);
  s->q = N_VNew_Serial(RR_NQUAD, s->ctx);
  s->yt = N_VNew_Serial(s->nx, s->ctx);
  s->ydt = N_VNew_Serial(s->nx, s->ctx);
  s->J = SUNDenseMatrix(s->nx, s->nx, s->ctx);
  /* Debian's SUNDIALS is built unoptimized: give CVODES our compiled
   * vector and matrix kernels (sundials_fast.c); its clones inherit them */
  rr__nvector_fast_ops(s->y);
  rr__nvector_fast_ops(s->q);
  rr__dense_fast_ops(s->J);
  s->LS = opt->linear_solver == RR_LINSOL_DENSE ? SUNLinSol_Dense(s->y, s->J, s->ctx)
                                                : rr__linsol_structured(s->nh, s->ctx);
  s->d = rr_data_create(model);
  const size_t n = (size_t)s->n, nj = (size_t)s->nj;
  s->ref = calloc(9 * nj + 3 * n + 5 * n, sizeof(double));
  if (!s->cv || !s->y || !s->q || !s->yt || !s->ydt || !s->J || !s->LS || !s->d || !s->ref) goto oom;
  s->refd = s->ref + nj;
  s->refdd = s->refd + nj;
  s->Mv = s->refdd + nj;
  s->dth = s->Mv + 3 * n;
  s->dthd = s->dth + n;
  s->dthdd = s->dthd + n;
  s->dtau = s->dthdd + n;
  s->w = s->dtau + n;
  s->dr = s->w + n;
  s->drd = s->dr + nj;
  s->drdd = s->drd + nj;
  s->tau = s->drdd + nj;
  s->qd = s->tau + nj;
  s->dtau_a = s->qd + nj;
  CVodeSetErrHandlerFn(s->cv, err_handler, s);
  return s;
oom:
  if (err) snprintf(err, (size_t)errlen, "rr_sim_create: out of memory");
  rr_sim_destroy(s);
  return NULL;
}

void rr_sim_destroy(rr_Sim *s) {
  if (!s) return;
  if (s->cv) CVodeFree(&s->cv);
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->J) SUNMatDestroy(s->J);
  if (s->y) N_VDestroy(s->y);
  if (s->q) N_VDestroy(s->q);
  if (s->yt) N_VDestroy(s->yt);
  if (s->ydt) N_VDestroy(s->ydt);
  if (s->yS) N_VDestroyVectorArray(s->yS, s->ns_cap);
  if (s->qS) N_VDestroyVectorArray(s->qS, s->ns_cap);
  rr_data_destroy(s->d);
  free(s->ref);
  free(s->S0);
  free(s->dp);
  free(s->dref);
  if (s->ctx) SUNContext_Free(&s->ctx);
  free(s);
}

rr_Status rr_sim_set_tolerances(rr_Sim *s, double rtol, double atol) {
  rr_SimOptions o = s->opt;
  o.rtol = rtol;
  o.atol = atol;
  if (rr_sim_options_check(&o, s->err, sizeof s->err) != RR_OK) return RR_ERR_INPUT;
  s->opt = o;
  return RR_OK;
}

void rr_sim_set_interrupt(rr_Sim *s, const volatile sig_atomic_t *flag) { s->interrupt = flag; }

void rr_sim_set_quadrature_errcon(rr_Sim *s, int errcon) { s->quad_errcon = errcon; }

rr_Status rr_sim_set_energy_smoothing(rr_Sim *s, double eps) {
  if (!(eps > 0) || !isfinite(eps)) {
    snprintf(s->err, sizeof s->err, "energy smoothing must be a finite power > 0 W");
    return RR_ERR_INPUT;
  }
  s->energy_eps = eps;
  return RR_OK;
}

rr_Status rr_sim_set_sensitivities(rr_Sim *s, int ns, const double *S0, const double *dp,
                                   int np, int errcon) {
  if (ns < 0 || np < 0 || (ns > 0 && !S0)) {
    snprintf(s->err, sizeof s->err, "rr_sim_set_sensitivities: bad arguments");
    return RR_ERR_INPUT;
  }
  if (ns > 0 && ns > s->ns_cap) {
    if (s->yS) N_VDestroyVectorArray(s->yS, s->ns_cap);
    if (s->qS) N_VDestroyVectorArray(s->qS, s->ns_cap);
    /* CVODES keeps its own vectors sized at CVodeSensInit: start it afresh */
    if (s->qsens_init) CVodeQuadSensFree(s->cv);
    if (s->sens_init) CVodeSensFree(s->cv);
    s->sens_init = s->qsens_init = 0;
    s->ns = 0;
    s->yS = N_VCloneVectorArray(ns, s->y);
    s->qS = N_VCloneVectorArray(ns, s->q);
    free(s->S0);
    s->S0 = malloc((size_t)ns * (size_t)s->nx * sizeof(double));
    s->ns_cap = (s->yS && s->qS && s->S0) ? ns : 0;
    if (!s->ns_cap) return RR_ERR_MEMORY;
  }
  size_t need_dp = (size_t)ns * (size_t)np, need_dref = 3 * (size_t)s->nj * (size_t)np;
  if (need_dp > s->dp_cap) {
    free(s->dp);
    s->dp = malloc(need_dp * sizeof(double));
    s->dp_cap = s->dp ? need_dp : 0;
    if (!s->dp) return RR_ERR_MEMORY;
  }
  if (need_dref > s->dref_cap) {
    free(s->dref);
    s->dref = malloc(need_dref * sizeof(double));
    s->dref_cap = s->dref ? need_dref : 0;
    if (!s->dref) return RR_ERR_MEMORY;
  }
  if (ns != s->ns && s->sens_init) {
    /* CVodeSensReInit keeps the direction count: change it by starting over */
    if (s->qsens_init) CVodeQuadSensFree(s->cv);
    CVodeSensFree(s->cv);
    s->sens_init = s->qsens_init = 0;
  }
  s->ns = ns;
  s->np = (dp && np > 0) ? np : 0;
  s->errcon = errcon;
  if (ns > 0) memcpy(s->S0, S0, (size_t)ns * (size_t)s->nx * sizeof(double));
  if (s->np > 0) {
    memcpy(s->dp, dp, (size_t)ns * (size_t)np * sizeof(double));
    s->drefd = s->dref + (size_t)s->nj * (size_t)np;
    s->drefdd = s->drefd + (size_t)s->nj * (size_t)np;
  }
  return RR_OK;
}

static rr_Status init_cvodes(rr_Sim *s, double t0) {
  int f;
  if (!s->cv_init) {
    if ((f = CVodeInit(s->cv, rhs, t0, s->y)) != CV_SUCCESS) return fail(s, RR_ERR_INPUT, "CVodeInit", f);
    CVodeSetUserData(s->cv, s);
    if ((f = CVodeSetLinearSolver(s->cv, s->LS, s->J)) != CV_SUCCESS)
      return fail(s, RR_ERR_INPUT, "CVodeSetLinearSolver", f);
    CVodeSetJacFn(s->cv, jac);
    s->cv_init = 1;
  } else if ((f = CVodeReInit(s->cv, t0, s->y)) != CV_SUCCESS) {
    return fail(s, RR_ERR_INPUT, "CVodeReInit", f);
  }
  if ((f = CVodeSStolerances(s->cv, s->opt.rtol, s->opt.atol)) != CV_SUCCESS)
    return fail(s, RR_ERR_INPUT, "CVodeSStolerances", f);
  CVodeSetMaxNumSteps(s->cv, s->opt.max_steps);
  CVodeSetMaxStep(s->cv, s->opt.max_step);

  N_VConst(0.0, s->q);
  if (!s->quad_init) {
    if ((f = CVodeQuadInit(s->cv, quad_rhs, s->q)) != CV_SUCCESS)
      return fail(s, RR_ERR_INPUT, "CVodeQuadInit", f);
    s->quad_init = 1;
  } else if ((f = CVodeQuadReInit(s->cv, s->q)) != CV_SUCCESS) {
    return fail(s, RR_ERR_INPUT, "CVodeQuadReInit", f);
  }
  CVodeSetQuadErrCon(s->cv, s->quad_errcon ? SUNTRUE : SUNFALSE);
  if (s->quad_errcon) CVodeQuadSStolerances(s->cv, s->opt.rtol, s->opt.atol);

  if (s->ns == 0) {
    if (s->sens_init) CVodeSensToggleOff(s->cv);
    return RR_OK;
  }
  for (int i = 0; i < s->ns; i++) {
    memcpy(N_VGetArrayPointer(s->yS[i]), s->S0 + (size_t)i * s->nx, (size_t)s->nx * sizeof(double));
    N_VConst(0.0, s->qS[i]);
  }
  if (!s->sens_init) {
    if ((f = CVodeSensInit(s->cv, s->ns, CV_SIMULTANEOUS, sens_rhs, s->yS)) != CV_SUCCESS)
      return fail(s, RR_ERR_INPUT, "CVodeSensInit", f);
    s->sens_init = 1;
  } else if ((f = CVodeSensReInit(s->cv, CV_SIMULTANEOUS, s->yS)) != CV_SUCCESS) {
    return fail(s, RR_ERR_INPUT, "CVodeSensReInit", f);
  }
  CVodeSensEEtolerances(s->cv);
  CVodeSetSensErrCon(s->cv, s->errcon ? SUNTRUE : SUNFALSE);
  if (!s->qsens_init) {
    if ((f = CVodeQuadSensInit(s->cv, quad_sens_rhs, s->qS)) != CV_SUCCESS)
      return fail(s, RR_ERR_INPUT, "CVodeQuadSensInit", f);
    s->qsens_init = 1;
  } else if ((f = CVodeQuadSensReInit(s->cv, s->qS)) != CV_SUCCESS) {
    return fail(s, RR_ERR_INPUT, "CVodeQuadSensReInit", f);
  }
  CVodeQuadSensEEtolerances(s->cv);
  CVodeSetQuadSensErrCon(s->cv, s->quad_errcon ? SUNTRUE : SUNFALSE);
  return RR_OK;
}

rr_Status rr_sim_reset(rr_Sim *s, double t0, const double *y0, const rr_Gait *g) {
  s->err[0] = s->rhs_err[0] = s->cv_err[0] = '\0';
  s->ntangent = 0; /* like CVODES' own counters, from this reset on */
  s->rhs_status = RR_OK;
  if (rr_gait_check(g, s->err, sizeof s->err) != RR_OK) return RR_ERR_INPUT;
  if (!isfinite(t0)) return fail(s, RR_ERR_INPUT, "rr_sim_reset: t0 is not finite", 0);
  for (int i = 0; i < s->nx; i++)
    if (!isfinite(y0[i])) {
      snprintf(s->err, sizeof s->err, "rr_sim_reset: initial state y0[%d] is not finite", i);
      return RR_ERR_INPUT;
    }
  if (s->np > 0 && rr_gait_nparams(g) != s->np) {
    snprintf(s->err, sizeof s->err,
             "rr_sim_reset: sensitivities were set for %d gait parameters, the gait has %d",
             s->np, rr_gait_nparams(g));
    return RR_ERR_INPUT;
  }
  s->gait = *g;
  memcpy(N_VGetArrayPointer(s->y), y0, (size_t)s->nx * sizeof(double));
  return init_cvodes(s, t0);
}

rr_Status rr_sim_advance(rr_Sim *s, double tout, double *y) {
  realtype tret = 0;
  s->cv_err[0] = s->rhs_err[0] = '\0';
  s->rhs_status = RR_OK;
  int f = CVode(s->cv, tout, s->y, &tret, CV_NORMAL);
  if (f < 0) {
    char *name = CVodeGetReturnFlagName(f);
    rr_Status st = s->rhs_status != RR_OK ? s->rhs_status : RR_ERR_INTEGRATOR;
    if (st == RR_ERR_NONFINITE) st = RR_ERR_INTEGRATOR;
    if (st == RR_ERR_INTERRUPTED) {
      /* asked to stop: not a CVODES failure, whatever flag it returns */
      snprintf(s->err, sizeof s->err, "interrupted at t = %.6g s", (double)tret);
      free(name);
      return st;
    }
    snprintf(s->err, sizeof s->err, "integration stopped at t = %.9g s (asked for %.9g s): %s%s%s%s%s",
             (double)tret, tout, name ? name : "CV_UNKNOWN", s->rhs_err[0] ? ": " : "",
             s->rhs_err, s->cv_err[0] ? " [" : "", s->cv_err[0] ? s->cv_err : "");
    if (s->cv_err[0]) strncat(s->err, "]", sizeof s->err - strlen(s->err) - 1);
    free(name);
    return st;
  }
  const double *yv = N_VGetArrayPointer(s->y);
  for (int i = 0; i < s->nx; i++)
    if (!isfinite(yv[i])) {
      snprintf(s->err, sizeof s->err, "integration produced a non-finite state at t = %.9g s", (double)tret);
      return RR_ERR_NONFINITE;
    }
  if (y) memcpy(y, yv, (size_t)s->nx * sizeof(double));
  return RR_OK;
}

rr_Status rr_sim_get_sensitivities(rr_Sim *s, double *S) {
  if (s->ns == 0) return RR_OK;
  realtype tret;
  int f = CVodeGetSens(s->cv, &tret, s->yS);
  if (f != CV_SUCCESS) return fail(s, RR_ERR_INTEGRATOR, "CVodeGetSens", f);
  for (int i = 0; i < s->ns; i++)
    memcpy(S + (size_t)i * s->nx, N_VGetArrayPointer(s->yS[i]), (size_t)s->nx * sizeof(double));
  return RR_OK;
}

rr_Status rr_sim_quadratures(rr_Sim *s, double *q, double *dq) {
  realtype tret;
  int f = CVodeGetQuad(s->cv, &tret, s->q);
  if (f != CV_SUCCESS) return fail(s, RR_ERR_INTEGRATOR, "CVodeGetQuad", f);
  memcpy(q, N_VGetArrayPointer(s->q), RR_NQUAD * sizeof(double));
  if (dq && s->ns > 0) {
    f = CVodeGetQuadSens(s->cv, &tret, s->qS);
    if (f != CV_SUCCESS) return fail(s, RR_ERR_INTEGRATOR, "CVodeGetQuadSens", f);
    for (int i = 0; i < s->ns; i++)
      memcpy(dq + (size_t)i * RR_NQUAD, N_VGetArrayPointer(s->qS[i]), RR_NQUAD * sizeof(double));
  }
  return RR_OK;
}

rr_Status rr_sim_rhs(rr_Sim *s, const rr_Gait *g, double t, const double *y, double *ydot) {
  rr_Gait saved = s->gait;
  s->gait = *g;
  memcpy(N_VGetArrayPointer(s->yt), y, (size_t)s->nx * sizeof(double));
  int f = rhs(t, s->yt, s->ydt, s);
  memcpy(ydot, N_VGetArrayPointer(s->ydt), (size_t)s->nx * sizeof(double));
  s->gait = saved;
  if (f != 0) {
    snprintf(s->err, sizeof s->err, "right-hand side at t = %.9g s: %s", t, s->rhs_err);
    return s->rhs_status != RR_OK ? s->rhs_status : RR_ERR_NONFINITE;
  }
  return RR_OK;
}

double rr_sim_time(const rr_Sim *s) {
  realtype t = 0;
  CVodeGetCurrentTime(s->cv, &t);
  return t;
}

void rr_sim_stats(const rr_Sim *s, rr_SimStats *st) {
  memset(st, 0, sizeof *st);
  if (!s->cv_init) return;
  long v = 0;
  realtype h = 0;
  CVodeGetNumSteps(s->cv, &st->steps);
  CVodeGetNumRhsEvals(s->cv, &st->rhs_evals);
  if (CVodeGetNumLinRhsEvals(s->cv, &v) == CV_SUCCESS) st->rhs_evals += v;
  CVodeGetNumJacEvals(s->cv, &st->jac_evals);
  CVodeGetNumLinSolvSetups(s->cv, &st->lin_setups);
  CVodeGetNumNonlinSolvIters(s->cv, &st->nonlin_iters);
  CVodeGetNumErrTestFails(s->cv, &st->err_fails);
  if (s->sens_init && CVodeGetSensNumRhsEvals(s->cv, &v) == CV_SUCCESS) st->sens_rhs_evals = v;
  st->tangent_evals = s->ntangent;
  CVodeGetLastStep(s->cv, &h);
  st->last_step = h;
}

const char *rr_sim_error(const rr_Sim *s) { return s ? s->err : ""; }
