/* sim_tangent.c: the integrator's derivatives, none by differences: the
 * Newton Jacobian, the forward-sensitivity right-hand side and the
 * quadratures' sensitivities (CVODES callbacks that sim_cvodes.c installs),
 * and the sensitivity set itself, from the analytic tangent of inverse
 * dynamics (tangent.c):
 *   d theta_ddot = M^-1 (d tau_e - dID(d theta, d theta_dot, 0)).
 * The callbacks allocate nothing; rr_sim_set_sensitivities allocates only
 * when the set grows. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim_impl.h"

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

int rr__sim_jac(realtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                N_Vector t2, N_Vector t3) {
  (void)t1;
  (void)t2;
  (void)t3;
  rr_Sim *s = user;
  const int nh = s->nh;
  rr_Status st = base_pass(s, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(fy));
  if (st != RR_OK) return rr__sim_rhs_fail(s, st);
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

int rr__sim_sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector ydotv, N_Vector *yS,
                     N_Vector *ySdot, void *user, N_Vector tmp1, N_Vector tmp2) {
  (void)tmp1;
  (void)tmp2;
  rr_Sim *s = user;
  const int nh = s->nh;
  if (rr__sim_interrupted(s)) return -1;
  rr_Status st = base_pass(s, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydotv));
  if (st != RR_OK) return rr__sim_rhs_fail(s, st);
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

int rr__sim_quad_sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector *yS, N_Vector qdot,
                          N_Vector *qSdot, void *user, N_Vector tmp, N_Vector tmpQ) {
  (void)qdot;
  (void)tmp;
  (void)tmpQ;
  rr_Sim *s = user;
  const rr_Model *m = s->model;
  const int n = s->n, nj = s->nj;
  const double *y = N_VGetArrayPointer(yv);
  double *tau = s->tau, *qd = s->qd, pf, ydot[6];
  rr_Status st = rr__sim_power_terms(s, t, y, tau, qd, &pf);
  if (st != RR_OK) return rr__sim_rhs_fail(s, st);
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
  if (st != RR_OK) return rr__sim_rhs_fail(s, st);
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
      den += rr__smooth_pos_dx(pw, s->energy_eps) * dpw;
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

/* --- the sensitivity set -------------------------------------------------------- */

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
    if (need_dp > 0) memcpy(s->dp, dp, need_dp * sizeof(double)); /* none without directions */
    s->drefd = s->dref + (size_t)s->nj * (size_t)np;
    s->drefdd = s->drefd + (size_t)s->nj * (size_t)np;
  }
  return RR_OK;
}

rr_Status rr_sim_get_sensitivities(rr_Sim *s, double *S) {
  if (s->ns == 0) return RR_OK;
  realtype tret;
  int f = CVodeGetSens(s->cv, &tret, s->yS);
  if (f != CV_SUCCESS) return rr__sim_fail(s, RR_ERR_INTEGRATOR, "CVodeGetSens", f);
  for (int i = 0; i < s->ns; i++)
    memcpy(S + (size_t)i * s->nx, N_VGetArrayPointer(s->yS[i]), (size_t)s->nx * sizeof(double));
  return RR_OK;
}
