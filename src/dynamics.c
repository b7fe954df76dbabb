/* dynamics.c: the workspace, and Eq. 1 solved both ways.
 *
 *   M theta_ddot + c = tau_f + tau_e                           (Eq. 1)
 *
 * Inverse dynamics is one head-to-tail pass (link accelerations) and one
 * tail-to-head pass (rr__chain_transpose) over the links' inertial-minus-
 * ground wrenches W_k = N_k V_k_dot - F_k, O(N). Forward dynamics factors M
 * (inertia.c) and solves M theta_ddot = tau_e - (c - tau_f), where c - tau_f
 * is inverse dynamics at theta_ddot = 0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "data_impl.h"

rr_Data *rr_data_create(const rr_Model *m) {
  if (!m) return NULL;
  rr_Data *d = calloc(1, sizeof *d);
  if (!d) return NULL;
  const size_t N = (size_t)m->N, n = (size_t)m->n;
  /* one block for every array; sizes in doubles */
  const size_t sizes[] = {
      N,         /* phi */
      2 * N,     /* e */
      2 * N + 2, /* p */
      2 * N,     /* c */
      N,         /* Om */
      2 * N,     /* cd */
      N,         /* al */
      2 * N,     /* cdd */
      3 * N,     /* F */
      3 * N,     /* W */
      N,         /* Q */
      2 * N,     /* R */
      N,         /* Ms */
      N,         /* Js */
      n * n,     /* M */
      n * n,     /* L */
      N, N, N,   /* dphi, dOm, dal */
      3 * N,     /* dW */
      3 * N,     /* dF */
      2 * N,     /* dcd */
      n, n, n, n,/* v1..v4 */
      3 * n,     /* G */
      3 * n * n, /* H */
      3 * n,     /* Gk */
      3 * n * n, /* Hk */
      3 * n,     /* ref */
  };
  double **slots[] = {&d->phi, &d->e,  &d->p,  &d->c,   &d->Om,  &d->cd, &d->al, &d->cdd,
                      &d->F,   &d->W,  &d->Q,  &d->R,   &d->Ms,  &d->Js, &d->M,  &d->L,
                      &d->dphi, &d->dOm, &d->dal, &d->dW, &d->dF, &d->dcd, &d->v1, &d->v2,
                      &d->v3,  &d->v4, &d->G,  &d->H,   &d->Gk,  &d->Hk, &d->ref};
  const size_t nslots = sizeof slots / sizeof slots[0];
  size_t total = 0;
  for (size_t i = 0; i < nslots; i++) total += sizes[i];
  double *block = calloc(total, sizeof(double));
  if (!block) {
    free(d);
    return NULL;
  }
  double *at = block;
  for (size_t i = 0; i < nslots; i++) {
    *slots[i] = at;
    at += sizes[i];
  }
  d->model = m;
  d->N = m->N;
  d->n = m->n;
  d->err[0] = '\0';
  return d;
}

void rr_data_destroy(rr_Data *d) {
  if (!d) return;
  free(d->phi); /* the first slot owns the block */
  free(d);
}

const char *rr_data_error(const rr_Data *d) { return d ? d->err : ""; }

rr_Status rr__nonfinite(rr_Data *d, const char *what, const double *x, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i])) {
      snprintf(d->err, sizeof d->err, "%s[%d] is not finite (%g)", what, i, x[i]);
      return RR_ERR_NONFINITE;
    }
  return RR_OK;
}

/* W_k = (m_k c_k_ddot - f_k, J_k alpha_k - t_z,k); friction: include F. */
static void wrenches(const rr_Model *m, rr_Data *d, int friction) {
  for (int k = 0; k < m->N; k++) {
    double *w = d->W + 3 * k;
    w[0] = m->m[k] * d->cdd[2 * k];
    w[1] = m->m[k] * d->cdd[2 * k + 1];
    w[2] = m->J[k] * d->al[k];
    if (friction) {
      w[0] -= d->F[3 * k];
      w[1] -= d->F[3 * k + 1];
      w[2] -= d->F[3 * k + 2];
    }
  }
}

/* Positions, velocities, accelerations, ground and link wrenches: everything
 * inverse dynamics and its tangent need. thetaddot may be NULL (zero). */
rr_Status rr__id_base(const rr_Model *m, rr_Data *d, const double *theta,
                      const double *thetadot, const double *thetaddot) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__kin_velocities(m, d, thetadot);
  rr__kin_accelerations(m, d, thetadot, thetaddot);
  rr__friction(m, d);
  wrenches(m, d, 1);
  return RR_OK;
}

/* tau from the wrenches of the last base pass. */
void rr__id_tau(const rr_Model *m, rr_Data *d, double *tau) {
  rr__chain_transpose(m, d, d->W, tau);
  if (m->nominal == RR_NOMINAL_RPR) rr__nominal_transpose(d, tau);
}

rr_Status rr_inverse_dynamics(const rr_Model *m, rr_Data *d, const double *theta,
                              const double *thetadot, const double *thetaddot, double *tau) {
  rr_Status st = rr__id_base(m, d, theta, thetadot, thetaddot);
  if (st != RR_OK) return st;
  rr__id_tau(m, d, tau);
  return RR_OK;
}

rr_Status rr_inverse_dynamics_tangent(const rr_Model *m, rr_Data *d, const double *theta,
                                      const double *thetadot, const double *thetaddot,
                                      const double *dtheta, const double *dthetadot,
                                      const double *dthetaddot, double *dtau) {
  rr_Status st = rr__id_base(m, d, theta, thetadot, thetaddot);
  if (st != RR_OK) return st;
  rr__id_tangent(m, d, dtheta, dthetadot, dthetaddot, dtau);
  return RR_OK;
}

rr_Status rr__factor_mass_matrix(const rr_Model *m, rr_Data *d) {
  rr__mass_matrix(m, d, d->M);
  if (rru_cholesky(m->n, d->M, d->L) != 0) {
    snprintf(d->err, sizeof d->err,
             "inertia matrix M is not positive definite (head at %.6g, %.6g)", d->head[0],
             d->head[1]);
    return RR_ERR_SINGULAR;
  }
  return RR_OK;
}

rr_Status rr_forward_dynamics(const rr_Model *m, rr_Data *d, const double *theta,
                              const double *thetadot, const double *ref, const double *refd,
                              double *thetaddot) {
  const int n = m->n;
  rr_Status st = rr__id_base(m, d, theta, thetadot, NULL);
  if (st != RR_OK) return st;
  if ((st = rr__factor_mass_matrix(m, d)) != RR_OK) return st;
  /* M theta_ddot = tau_e - (c - tau_f) */
  rr__id_tau(m, d, thetaddot);
  for (int i = 0; i < 3; i++) thetaddot[i] = -thetaddot[i];
  for (int j = 0; j < m->nj; j++) {
    double tau = m->K[j] * (ref[j] - theta[3 + j]) + m->D[j] * (refd[j] - thetadot[3 + j]);
    thetaddot[3 + j] = tau - thetaddot[3 + j];
  }
  rru_cholesky_solve(n, d->L, thetaddot);
  return rr__nonfinite(d, "theta_ddot", thetaddot, n);
}

rr_Status rr_forward_dynamics_prescribed(const rr_Model *m, rr_Data *d, const double *theta_v,
                                         const double *thetadot_v, const double *ref,
                                         const double *refd, const double *refdd,
                                         double *thetaddot_v, double *tau_a) {
  const int n = m->n;
  double *th = d->v1, *thd = d->v2, *thdd = d->v3, *tau = d->v4;
  memcpy(th, theta_v, 3 * sizeof(double));
  memcpy(thd, thetadot_v, 3 * sizeof(double));
  memset(thdd, 0, 3 * sizeof(double));
  memcpy(th + 3, ref, (size_t)m->nj * sizeof(double));
  memcpy(thd + 3, refd, (size_t)m->nj * sizeof(double));
  memcpy(thdd + 3, refdd, (size_t)m->nj * sizeof(double));
  /* Eq. 7: M_vv theta_v_ddot = tau_vf - c_v - M_va theta_s_ddot = -ID_v(theta_v_ddot = 0) */
  rr_Status st = rr__id_base(m, d, th, thd, thdd);
  if (st != RR_OK) return st;
  rr__id_tau(m, d, tau);
  double *Mv = d->G; /* 3 x n rows of M */
  rr__mass_matrix_vrows(m, d, Mv);
  double Mvv[9], Lvv[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Mvv[3 * i + j] = Mv[i * n + j];
  if (rru_cholesky(3, Mvv, Lvv) != 0) {
    snprintf(d->err, sizeof d->err, "M_vv is not positive definite (head at %.6g, %.6g)",
             d->head[0], d->head[1]);
    return RR_ERR_SINGULAR;
  }
  for (int i = 0; i < 3; i++) thetaddot_v[i] = -tau[i];
  rru_cholesky_solve(3, Lvv, thetaddot_v);
  if (tau_a) {
    /* the torques that hold q on the reference: ID_a is linear in theta_v_ddot */
    for (int j = 0; j < m->nj; j++) {
      double s = tau[3 + j];
      for (int i = 0; i < 3; i++) s += Mv[i * n + 3 + j] * thetaddot_v[i];
      tau_a[j] = s;
    }
  }
  return rr__nonfinite(d, "theta_v_ddot", thetaddot_v, 3);
}

/* --- Eq. 3 --------------------------------------------------------------------- */

rr_Status rr_coriolis(const rr_Model *m, rr_Data *d, const double *theta,
                      const double *thetadot, double *c) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__kin_velocities(m, d, thetadot);
  rr__kin_accelerations(m, d, thetadot, NULL);
  wrenches(m, d, 0);
  rr__id_tau(m, d, c);
  return RR_OK;
}

rr_Status rr_coriolis_reference(const rr_Model *m, rr_Data *d, const double *theta,
                                const double *thetadot, double *c) {
  const int n = m->n;
  memset(c, 0, (size_t)n * sizeof(double));
  double *G = d->Gk, *H = d->Hk;
  for (int k = 0; k < m->N; k++) {
    rr_Status st = rr_influence(m, d, theta, k, G, H);
    if (st != RR_OK) return st;
    /* a = theta_dot^T H_k theta_dot, then c += G_k^T N_k a */
    const double Nk[3] = {m->m[k], m->m[k], m->J[k]};
    double a[3];
    for (int r = 0; r < 3; r++) {
      double s = 0;
      for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) s += H[((size_t)r * n + j) * n + i] * thetadot[j] * thetadot[i];
      a[r] = Nk[r] * s;
    }
    for (int j = 0; j < n; j++) c[j] += G[j] * a[0] + G[n + j] * a[1] + G[2 * n + j] * a[2];
  }
  return RR_OK;
}

/* --- invariants ------------------------------------------------------------------ */

rr_Status rr_kinetic_energy(const rr_Model *m, rr_Data *d, const double *theta,
                            const double *thetadot, double *ke) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__kin_velocities(m, d, thetadot);
  double T = 0;
  for (int k = 0; k < m->N; k++) {
    double vx = d->cd[2 * k], vy = d->cd[2 * k + 1];
    T += 0.5 * m->m[k] * (vx * vx + vy * vy) + 0.5 * m->J[k] * d->Om[k] * d->Om[k];
  }
  *ke = T;
  return RR_OK;
}

rr_Status rr_momentum(const rr_Model *m, rr_Data *d, const double *theta,
                      const double *thetadot, double P[3], double *com) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__kin_velocities(m, d, thetadot);
  double px = 0, py = 0, cx = 0, cy = 0;
  for (int k = 0; k < m->N; k++) {
    px += m->m[k] * d->cd[2 * k];
    py += m->m[k] * d->cd[2 * k + 1];
    cx += m->m[k] * d->c[2 * k];
    cy += m->m[k] * d->c[2 * k + 1];
  }
  cx /= m->mtot;
  cy /= m->mtot;
  double L = 0;
  for (int k = 0; k < m->N; k++) {
    double rx = d->c[2 * k] - cx, ry = d->c[2 * k + 1] - cy;
    L += m->m[k] * (rx * d->cd[2 * k + 1] - ry * d->cd[2 * k]) + m->J[k] * d->Om[k];
  }
  P[0] = px;
  P[1] = py;
  P[2] = L;
  if (com) {
    com[0] = cx;
    com[1] = cy;
  }
  return RR_OK;
}
