/* inertia.c: the inertia matrix M = sum_k G_k^T N_k G_k (paper Eq. 2).
 *
 * With the columns of G^r_k known in closed form, the angle block is
 *   M_st = sum_{k >= t} m_k (c_k - p_s).(c_k - p_t) + J_k      (s <= t)
 *        = Q_t + (p_t - p_s).R_t + Js_t,
 * where Q_t, R_t, Js_t are sums over the links behind joint t, built tail to
 * head relative to each joint so no large coordinates cancel. That is the
 * composite-rigid-body form of Eq. 2: O(N) sums, then O(1) per entry. */
#include <string.h>

#include "data_impl.h"

/* Q_t, R_t, Ms_t, Js_t for t = N-1 .. 0 (needs rr__kin_positions). */
static void composite_sums(const rr_Model *m, rr_Data *d) {
  double Q = 0, Rx = 0, Ry = 0, Ms = 0, Js = 0;
  for (int t = m->N - 1; t >= 0; t--) {
    double l = m->l[t], ex = d->e[2 * t], ey = d->e[2 * t + 1], mk = m->m[t];
    /* shift the sums from p_{t+1} to p_t = p_{t+1} + l e_t, then add link t */
    Q += -2.0 * l * (ex * Rx + ey * Ry) + Ms * l * l + 0.25 * mk * l * l;
    Rx += -(Ms + 0.5 * mk) * l * ex;
    Ry += -(Ms + 0.5 * mk) * l * ey;
    Ms += mk;
    Js += m->J[t];
    d->Q[t] = Q;
    d->R[2 * t] = Rx;
    d->R[2 * t + 1] = Ry;
    d->Ms[t] = Ms;
    d->Js[t] = Js;
  }
}

/* M^r -> M = T^T M^r T: only the rows and columns of theta_v change. Each
 * block is computed once and mirrored, so M stays exactly symmetric. */
static void congruence_rpr(const rr_Data *d, int n, double *M) {
  const double *T = d->Tv;
  /* M_va <- T_v^T M^r_va, M_av its transpose */
  for (int q = 3; q < n; q++) {
    double a = M[0 * n + q], b = M[1 * n + q], c = M[2 * n + q];
    for (int i = 0; i < 3; i++) {
      double v = T[i] * a + T[3 + i] * b + T[6 + i] * c;
      M[i * n + q] = M[q * n + i] = v;
    }
  }
  /* M_vv <- T_v^T M^r_vv T_v */
  double A[9], B[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) A[3 * i + j] = M[i * n + j];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) B[3 * i + j] = A[3 * i] * T[j] + A[3 * i + 1] * T[3 + j] + A[3 * i + 2] * T[6 + j];
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) {
      double v = T[i] * B[j] + T[3 + i] * B[3 + j] + T[6 + i] * B[6 + j];
      M[i * n + j] = M[j * n + i] = v;
    }
}

void rr__mass_matrix(const rr_Model *m, rr_Data *d, double *M) {
  const int N = m->N, n = m->n;
  composite_sums(m, d);
  /* translation rows: G^r x and y columns are (1,0,0), (0,1,0) */
  M[0 * n + 0] = m->mtot;
  M[0 * n + 1] = 0;
  M[1 * n + 0] = 0;
  M[1 * n + 1] = m->mtot;
  for (int s = 0; s < N; s++) {
    double mx = -d->R[2 * s + 1], my = d->R[2 * s];
    M[0 * n + 2 + s] = M[(2 + s) * n + 0] = mx;
    M[1 * n + 2 + s] = M[(2 + s) * n + 1] = my;
  }
  /* angle block, column t from the diagonal up: D = p_t - p_s */
  for (int t = 0; t < N; t++) {
    double Dx = 0, Dy = 0, base = d->Q[t] + d->Js[t];
    double Rx = d->R[2 * t], Ry = d->R[2 * t + 1];
    for (int s = t; s >= 0; s--) {
      double v = base + Dx * Rx + Dy * Ry;
      M[(2 + s) * n + 2 + t] = M[(2 + t) * n + 2 + s] = v;
      if (s > 0) {
        Dx -= m->l[s - 1] * d->e[2 * (s - 1)];
        Dy -= m->l[s - 1] * d->e[2 * (s - 1) + 1];
      }
    }
  }
  if (m->nominal == RR_NOMINAL_RPR) congruence_rpr(d, n, M);
}

rr_Status rr_mass_matrix(const rr_Model *m, rr_Data *d, const double *theta, double *M) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__mass_matrix(m, d, M);
  return RR_OK;
}

void rr__mass_matrix_vrows(const rr_Model *m, rr_Data *d, double *Mv) {
  const int N = m->N, n = m->n;
  composite_sums(m, d);
  memset(Mv, 0, (size_t)(3 * n) * sizeof(double));
  Mv[0 * n + 0] = m->mtot;
  Mv[1 * n + 1] = m->mtot;
  /* row of a_0 = phi_1: M_0t = Q_t + (p_t - p_0).R_t + Js_t */
  double Dx = 0, Dy = 0;
  for (int t = 0; t < N; t++) {
    Mv[0 * n + 2 + t] = -d->R[2 * t + 1];
    Mv[1 * n + 2 + t] = d->R[2 * t];
    Mv[2 * n + 2 + t] = d->Q[t] + d->Js[t] + Dx * d->R[2 * t] + Dy * d->R[2 * t + 1];
    Dx -= m->l[t] * d->e[2 * t];
    Dy -= m->l[t] * d->e[2 * t + 1];
  }
  Mv[2 * n + 0] = Mv[0 * n + 2];
  Mv[2 * n + 1] = Mv[1 * n + 2];
  if (m->nominal == RR_NOMINAL_PPR) return;
  /* T_v^T on the rows, T_v on the first three columns */
  const double *T = d->Tv;
  for (int q = 0; q < n; q++) {
    double a = Mv[q], b = Mv[n + q], c = Mv[2 * n + q];
    Mv[q] = T[0] * a + T[3] * b + T[6] * c;
    Mv[n + q] = T[1] * a + T[4] * b + T[7] * c;
    Mv[2 * n + q] = T[2] * a + T[5] * b + T[8] * c;
  }
  for (int r = 0; r < 3; r++) {
    double *row = Mv + r * n;
    double a = row[0], b = row[1], c = row[2];
    row[0] = a * T[0] + b * T[3] + c * T[6];
    row[1] = a * T[1] + b * T[4] + c * T[7];
    row[2] = a * T[2] + b * T[5] + c * T[8];
  }
}

rr_Status rr_mass_matrix_reference(const rr_Model *m, rr_Data *d, const double *theta,
                                   double *M) {
  const int n = m->n;
  memset(M, 0, (size_t)(n * n) * sizeof(double));
  double *G = d->Gk;
  for (int k = 0; k < m->N; k++) {
    rr_Status st = rr_influence(m, d, theta, k, G, NULL);
    if (st != RR_OK) return st;
    const double Nk[3] = {m->m[k], m->m[k], m->J[k]};
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) {
        double s = 0;
        for (int r = 0; r < 3; r++) s += G[r * n + i] * Nk[r] * G[r * n + j];
        M[i * n + j] += s;
      }
  }
  return RR_OK;
}
