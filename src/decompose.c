/* decompose.c: Eq. 6-11, the nominal/actual split of the dynamics and the
 * position-orientation constraint, evaluated at one state. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "data_impl.h"
#include "rootless/decompose.h"

rr_Decomposition *rr_decomposition_create(const rr_Model *m) {
  rr_Decomposition *dec = calloc(1, sizeof *dec);
  if (!dec) return NULL;
  const size_t nj = (size_t)m->nj, n = (size_t)m->n;
  /* Mva, Mav, Maa, ca, tau_af, tau_a, Mcr, then work: M (n^2), Laa (nj^2), X (3 nj), 4 n */
  size_t total = 3 * nj + 3 * nj + nj * nj + 3 * nj + 3 * nj + n * n + nj * nj + 3 * nj + 4 * n;
  double *b = calloc(total, sizeof(double));
  if (!b) {
    free(dec);
    return NULL;
  }
  dec->nj = m->nj;
  dec->Mva = b;
  dec->Mav = dec->Mva + 3 * nj;
  dec->Maa = dec->Mav + 3 * nj;
  dec->ca = dec->Maa + nj * nj;
  dec->tau_af = dec->ca + nj;
  dec->tau_a = dec->tau_af + nj;
  dec->Mcr = dec->tau_a + nj;
  dec->work = dec->Mcr + 3 * nj;
  return dec;
}

void rr_decomposition_destroy(rr_Decomposition *dec) {
  if (!dec) return;
  free(dec->Mva);
  free(dec);
}

static void mat3_vec(const double A[9], const double x[3], double y[3]) {
  for (int i = 0; i < 3; i++) y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

rr_Status rr_decompose(const rr_Model *m, rr_Data *d, const double *theta,
                       const double *thetadot, const double *ref, const double *refd,
                       const double *refdd, rr_Decomposition *dec) {
  const int n = m->n, nj = m->nj;
  double *M = dec->work, *Laa = M + n * n, *X = Laa + nj * nj;
  double *th = X + 3 * nj, *thd = th + n, *thdd = thd + n, *v = thdd + n;
  rr_Status st;

  /* the full state and the forward dynamics' accelerations */
  memcpy(th, theta, 3 * sizeof(double));
  memcpy(thd, thetadot, 3 * sizeof(double));
  if (m->drive == RR_DRIVE_COMPLIANT) {
    memcpy(th + 3, theta + 3, (size_t)nj * sizeof(double));
    memcpy(thd + 3, thetadot + 3, (size_t)nj * sizeof(double));
    if ((st = rr_forward_dynamics(m, d, th, thd, ref, refd, thdd)) != RR_OK) return st;
    rr_drive_torques(m, th + 3, thd + 3, ref, refd, dec->tau_a);
  } else {
    memcpy(th + 3, ref, (size_t)nj * sizeof(double));
    memcpy(thd + 3, refd, (size_t)nj * sizeof(double));
    if ((st = rr_forward_dynamics_prescribed(m, d, theta, thetadot, ref, refd, refdd, thdd,
                                             dec->tau_a)) != RR_OK)
      return st;
    memcpy(thdd + 3, refdd, (size_t)nj * sizeof(double));
  }
  memcpy(dec->thetaddot_v, thdd, 3 * sizeof(double));

  /* Eq. 7 residual: the nominal rows of M theta_ddot + c - tau_f */
  if ((st = rr_inverse_dynamics(m, d, th, thd, thdd, v)) != RR_OK) return st;
  memcpy(dec->eq7_residual, v, 3 * sizeof(double));

  /* Eq. 2 blocks, Eq. 3 and Eq. 4 splits */
  if ((st = rr_mass_matrix(m, d, th, M)) != RR_OK) return st;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) dec->Mvv[3 * i + j] = M[i * n + j];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < nj; j++) {
      dec->Mva[i * nj + j] = M[i * n + 3 + j];
      dec->Mav[j * 3 + i] = M[(3 + j) * n + i];
    }
  for (int i = 0; i < nj; i++)
    for (int j = 0; j < nj; j++) dec->Maa[i * nj + j] = M[(3 + i) * n + 3 + j];
  if ((st = rr_coriolis(m, d, th, thd, v)) != RR_OK) return st;
  memcpy(dec->cv, v, 3 * sizeof(double));
  memcpy(dec->ca, v + 3, (size_t)nj * sizeof(double));
  if ((st = rr_friction_forces(m, d, th, thd, v)) != RR_OK) return st;
  memcpy(dec->tau_vf, v, 3 * sizeof(double));
  memcpy(dec->tau_af, v + 3, (size_t)nj * sizeof(double));

  /* X = M_aa^-1 M_av (nj x 3, column by column), S = M_vv - M_va X */
  if (rru_cholesky(nj, dec->Maa, Laa) != 0) {
    snprintf(d->err, sizeof d->err, "M_aa is not positive definite");
    return RR_ERR_SINGULAR;
  }
  for (int c = 0; c < 3; c++) {
    for (int j = 0; j < nj; j++) v[j] = dec->Mav[j * 3 + c];
    rru_cholesky_solve(nj, Laa, v);
    for (int j = 0; j < nj; j++) X[j * 3 + c] = v[j];
  }
  for (int i = 0; i < 3; i++)
    for (int c = 0; c < 3; c++) {
      double s = dec->Mvv[3 * i + c];
      for (int j = 0; j < nj; j++) s -= dec->Mva[i * nj + j] * X[j * 3 + c];
      dec->S[3 * i + c] = s;
    }
  double Si[9];
  if (rru_inv3(dec->S, Si) != 0) {
    snprintf(d->err, sizeof d->err, "Schur complement S is singular");
    return RR_ERR_SINGULAR;
  }

  /* general form: S^-1 [M_va M_aa^-1 (c_a - tau_af - tau_a) - c_v + tau_vf] */
  double r[3];
  for (int j = 0; j < nj; j++) v[j] = dec->ca[j] - dec->tau_af[j] - dec->tau_a[j];
  rru_cholesky_solve(nj, Laa, v);
  for (int i = 0; i < 3; i++) {
    double s = -dec->cv[i] + dec->tau_vf[i];
    for (int j = 0; j < nj; j++) s += dec->Mva[i * nj + j] * v[j];
    r[i] = s;
  }
  mat3_vec(Si, r, dec->eq11_general);

  /* theta_dot^T C_VA theta_dot = S^-1 (M_va M_aa^-1 c_a - c_v) */
  memcpy(v, dec->ca, (size_t)nj * sizeof(double));
  rru_cholesky_solve(nj, Laa, v);
  for (int i = 0; i < 3; i++) {
    double s = -dec->cv[i];
    for (int j = 0; j < nj; j++) s += dec->Mva[i * nj + j] * v[j];
    r[i] = s;
  }
  mat3_vec(Si, r, dec->cva);

  dec->spring_form = m->drive == RR_DRIVE_COMPLIANT;
  memset(dec->prescribed_v, 0, sizeof dec->prescribed_v);
  memset(dec->eq11_paper, 0, sizeof dec->eq11_paper);
  memset(dec->Mcr, 0, (size_t)(3 * nj) * sizeof(double));
  dec->paper_applies = 0;
  if (!dec->spring_form) {
    /* K -> infinity: M_cr is unbounded and theta_s - theta_a zero, so Eq.
     * 10-11 do not apply; the constraint is Eq. 7 with theta_a = theta_s:
     * theta_v_ddot = M_vv^-1 (tau_vf - c_v - M_va theta_s_ddot) */
    double Mi[9];
    if (rru_inv3(dec->Mvv, Mi) != 0) {
      snprintf(d->err, sizeof d->err, "M_vv is singular");
      return RR_ERR_SINGULAR;
    }
    for (int i = 0; i < 3; i++) {
      double s = dec->tau_vf[i] - dec->cv[i];
      for (int j = 0; j < nj; j++) s -= dec->Mva[i * nj + j] * refdd[j];
      r[i] = s;
    }
    mat3_vec(Mi, r, dec->prescribed_v);
    return RR_OK;
  }

  /* Eq. 10: M_cr = -S^-1 (M_va M_aa^-1) K_a, with M_va M_aa^-1 = X^T */
  const double *K = m->K;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < nj; j++) {
      double s = 0;
      for (int c = 0; c < 3; c++) s += Si[3 * i + c] * X[j * 3 + c];
      dec->Mcr[i * nj + j] = -s * K[j];
    }

  /* Eq. 11 as printed: M_cr (theta_s - theta_a) + C_VA term */
  for (int i = 0; i < 3; i++) {
    double s = dec->cva[i];
    for (int j = 0; j < nj; j++) s += dec->Mcr[i * nj + j] * (ref[j] - th[3 + j]);
    dec->eq11_paper[i] = s;
  }
  int undamped = 1;
  for (int j = 0; j < nj; j++)
    if (m->D[j] != 0) undamped = 0;
  dec->paper_applies = undamped && m->friction.model == RR_FRICTION_NONE;
  return RR_OK;
}
