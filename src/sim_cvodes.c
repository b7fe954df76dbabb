/* sim_cvodes.c: the model on SUNDIALS CVODES: the integrator's life cycle
 * and options, resets, integration, quadratures and what a run reports.
 *
 * The right-hand side is the forward dynamics (dynamics.c); the Newton
 * Jacobian and the sensitivity right-hand sides, all from the analytic
 * tangent of inverse dynamics, are sim_tangent.c's; struct rr_Sim is
 * sim_impl.h's. Nothing here allocates after rr_sim_create except when a
 * reset enlarges the sensitivity set (rr_sim_set_sensitivities). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim_impl.h"

/* default smoothing power of the positive-power integrand (W) */
#define RR_ENERGY_SMOOTHING 1e-2

/* --- messages -------------------------------------------------------------- */

static void err_handler(int code, const char *module, const char *function, char *msg,
                        void *user) {
  rr_Sim *s = user;
  (void)code;
  snprintf(s->cv_err, sizeof s->cv_err, "%s/%s: %s", module, function, msg);
}

rr_Status rr__sim_fail(rr_Sim *s, rr_Status st, const char *what, int flag) {
  if (flag != 0) {
    char *name = CVodeGetReturnFlagName(flag);
    snprintf(s->err, sizeof s->err, "%s failed with %s", what, name ? name : "?");
    free(name);
  } else {
    snprintf(s->err, sizeof s->err, "%s", what);
  }
  return st;
}

int rr__sim_rhs_fail(rr_Sim *s, rr_Status st) {
  s->rhs_status = st;
  snprintf(s->rhs_err, sizeof s->rhs_err, "%s", rr_data_error(s->d));
  return st == RR_ERR_NONFINITE ? 1 : -1;
}

int rr__sim_interrupted(rr_Sim *s) {
  if (s->interrupt && *s->interrupt) {
    s->rhs_status = RR_ERR_INTERRUPTED;
    snprintf(s->rhs_err, sizeof s->rhs_err, "interrupted");
    return 1;
  }
  return 0;
}

/* --- the right-hand side ------------------------------------------------------- */

static int rhs(realtype t, N_Vector yv, N_Vector ydotv, void *user) {
  rr_Sim *s = user;
  const rr_Model *m = s->model;
  const double *y = N_VGetArrayPointer(yv);
  double *yd = N_VGetArrayPointer(ydotv);
  const int nh = s->nh, nj = s->nj;
  rr_Status st;
  if (rr__sim_interrupted(s)) return -1;
  memcpy(yd, y + nh, (size_t)nh * sizeof(double));
  if (m->drive == RR_DRIVE_COMPLIANT) {
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, NULL);
    st = rr_forward_dynamics(m, s->d, y, y + nh, s->ref, s->refd, yd + nh);
  } else {
    rr_gait_reference(&s->gait, t, nj, s->ref, s->refd, s->refdd);
    st = rr_forward_dynamics_prescribed(m, s->d, y, y + 3, s->ref, s->refd, s->refdd, yd + 3,
                                        NULL);
  }
  return st == RR_OK ? 0 : rr__sim_rhs_fail(s, st);
}

/* --- quadratures ---------------------------------------------------------------- */

rr_Status rr__sim_power_terms(rr_Sim *s, double t, const double *y, double *tau, double *qd,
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
  rr_Status st = rr__sim_power_terms(s, t, N_VGetArrayPointer(yv), tau, qd, &pf);
  if (st != RR_OK) return rr__sim_rhs_fail(s, st);
  double effort = 0, energy = 0, work = 0;
  for (int j = 0; j < s->nj; j++) {
    double pw = tau[j] * qd[j];
    effort += tau[j] * tau[j];
    energy += rr__smooth_pos(pw, s->energy_eps);
    work += pw;
  }
  double *q = N_VGetArrayPointer(qdot);
  q[RR_QUAD_EFFORT] = effort;
  q[RR_QUAD_ENERGY] = energy;
  q[RR_QUAD_DRIVE_WORK] = work;
  q[RR_QUAD_FRICTION_WORK] = pf;
  return 0;
}

/* --- life cycle ----------------------------------------------------------------- */

rr_Sim *rr_sim_create(const rr_Model *model, const rr_SimOptions *opt, char *err, size_t errlen) {
  if (!model || !opt) {
    if (err && errlen) snprintf(err, errlen, "rr_sim_create: no model or options");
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
  if (err && errlen) snprintf(err, errlen, "rr_sim_create: out of memory");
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

void rr_sim_set_quadratures(rr_Sim *s, int on) { s->quad_off = !on; }

rr_Status rr_sim_set_energy_smoothing(rr_Sim *s, double eps) {
  if (!(eps > 0) || !isfinite(eps)) {
    snprintf(s->err, sizeof s->err, "energy smoothing must be a finite power > 0 W");
    return RR_ERR_INPUT;
  }
  s->energy_eps = eps;
  return RR_OK;
}

/* the quadratures from zero at the reset */
static rr_Status init_quadratures(rr_Sim *s) {
  int f;
  N_VConst(0.0, s->q);
  if (!s->quad_init) {
    if ((f = CVodeQuadInit(s->cv, quad_rhs, s->q)) != CV_SUCCESS)
      return rr__sim_fail(s, RR_ERR_INPUT, "CVodeQuadInit", f);
    s->quad_init = 1;
  } else if ((f = CVodeQuadReInit(s->cv, s->q)) != CV_SUCCESS) {
    return rr__sim_fail(s, RR_ERR_INPUT, "CVodeQuadReInit", f);
  }
  CVodeSetQuadErrCon(s->cv, s->quad_errcon ? SUNTRUE : SUNFALSE);
  if (s->quad_errcon) CVodeQuadSStolerances(s->cv, s->opt.rtol, s->opt.atol);
  return RR_OK;
}

static rr_Status init_cvodes(rr_Sim *s, double t0) {
  int f;
  if (!s->cv_init) {
    if ((f = CVodeInit(s->cv, rhs, t0, s->y)) != CV_SUCCESS) return rr__sim_fail(s, RR_ERR_INPUT, "CVodeInit", f);
    CVodeSetUserData(s->cv, s);
    if ((f = CVodeSetLinearSolver(s->cv, s->LS, s->J)) != CV_SUCCESS)
      return rr__sim_fail(s, RR_ERR_INPUT, "CVodeSetLinearSolver", f);
    CVodeSetJacFn(s->cv, rr__sim_jac);
    s->cv_init = 1;
  } else if ((f = CVodeReInit(s->cv, t0, s->y)) != CV_SUCCESS) {
    return rr__sim_fail(s, RR_ERR_INPUT, "CVodeReInit", f);
  }
  if ((f = CVodeSStolerances(s->cv, s->opt.rtol, s->opt.atol)) != CV_SUCCESS)
    return rr__sim_fail(s, RR_ERR_INPUT, "CVodeSStolerances", f);
  CVodeSetMaxNumSteps(s->cv, s->opt.max_steps);
  CVodeSetMaxStep(s->cv, s->opt.max_step);

  if (s->quad_off) {
    /* CVODES keeps integrating quadratures once initialized: free them (and
     * theirs); a later reset with them on initializes them afresh */
    if (s->qsens_init) CVodeQuadSensFree(s->cv);
    if (s->quad_init) CVodeQuadFree(s->cv);
    s->quad_init = s->qsens_init = 0;
  } else {
    rr_Status st = init_quadratures(s);
    if (st != RR_OK) return st;
  }
  if (s->ns == 0) {
    if (s->sens_init) CVodeSensToggleOff(s->cv);
    return RR_OK;
  }
  for (int i = 0; i < s->ns; i++) {
    memcpy(N_VGetArrayPointer(s->yS[i]), s->S0 + (size_t)i * s->nx, (size_t)s->nx * sizeof(double));
    N_VConst(0.0, s->qS[i]);
  }
  if (!s->sens_init) {
    if ((f = CVodeSensInit(s->cv, s->ns, CV_SIMULTANEOUS, rr__sim_sens_rhs, s->yS)) != CV_SUCCESS)
      return rr__sim_fail(s, RR_ERR_INPUT, "CVodeSensInit", f);
    s->sens_init = 1;
  } else if ((f = CVodeSensReInit(s->cv, CV_SIMULTANEOUS, s->yS)) != CV_SUCCESS) {
    return rr__sim_fail(s, RR_ERR_INPUT, "CVodeSensReInit", f);
  }
  CVodeSensEEtolerances(s->cv);
  CVodeSetSensErrCon(s->cv, s->errcon ? SUNTRUE : SUNFALSE);
  if (s->quad_off) return RR_OK;
  if (!s->qsens_init) {
    if ((f = CVodeQuadSensInit(s->cv, rr__sim_quad_sens_rhs, s->qS)) != CV_SUCCESS)
      return rr__sim_fail(s, RR_ERR_INPUT, "CVodeQuadSensInit", f);
    s->qsens_init = 1;
  } else if ((f = CVodeQuadSensReInit(s->cv, s->qS)) != CV_SUCCESS) {
    return rr__sim_fail(s, RR_ERR_INPUT, "CVodeQuadSensReInit", f);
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
  if (!isfinite(t0)) return rr__sim_fail(s, RR_ERR_INPUT, "rr_sim_reset: t0 is not finite", 0);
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

rr_Status rr_sim_quadratures(rr_Sim *s, double *q, double *dq) {
  realtype tret;
  if (s->quad_off && !s->quad_init)
    return rr__sim_fail(s, RR_ERR_INPUT,
                        "rr_sim_quadratures: the quadratures are off (rr_sim_set_quadratures)", 0);
  int f = CVodeGetQuad(s->cv, &tret, s->q);
  if (f != CV_SUCCESS) return rr__sim_fail(s, RR_ERR_INTEGRATOR, "CVodeGetQuad", f);
  memcpy(q, N_VGetArrayPointer(s->q), RR_NQUAD * sizeof(double));
  if (dq && s->ns > 0) {
    f = CVodeGetQuadSens(s->cv, &tret, s->qS);
    if (f != CV_SUCCESS) return rr__sim_fail(s, RR_ERR_INTEGRATOR, "CVodeGetQuadSens", f);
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
