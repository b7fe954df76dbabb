/* kinematics.c: link positions, velocities and accelerations of the chain on
 * its nominal mechanism, the transpose map from link wrenches to generalized
 * forces, and the analytic influence coefficients G_k, H_k (paper Eq. 1-3).
 *
 * Geometry (MODEL.md section 1): p_0 is the head tip, link k runs back from
 * p_k along -e(phi_k) to p_{k+1} = p_k - l_k e_k, with its centre of mass at
 * c_k = p_k - (l_k/2) e_k. Angle a_s turns links k >= s about p_s, so the
 * column of a_s in G^r_k is (perp(c_k - p_s), 1) for s <= k. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "data_impl.h"
#include "rr_math.h"

static inline double cross2(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}

/* --- coordinates ------------------------------------------------------------- */

void rr_head_pose(const rr_Model *m, const double *theta, double pose[3]) {
  if (m->nominal == RR_NOMINAL_PPR) {
    pose[0] = theta[0];
    pose[1] = theta[1];
    pose[2] = theta[2];
    return;
  }
  pose[0] = m->base[0] + theta[1] * cos(theta[0]);
  pose[1] = m->base[1] + theta[1] * sin(theta[0]);
  pose[2] = theta[0] + theta[2];
}

void rr_head_rates(const rr_Model *m, const double *theta, const double *thetadot,
                   double rates[3]) {
  if (m->nominal == RR_NOMINAL_PPR) {
    rates[0] = thetadot[0];
    rates[1] = thetadot[1];
    rates[2] = thetadot[2];
    return;
  }
  double c = cos(theta[0]), s = sin(theta[0]), dist = theta[1];
  rates[0] = thetadot[1] * c - dist * s * thetadot[0];
  rates[1] = thetadot[1] * s + dist * c * thetadot[0];
  rates[2] = thetadot[0] + thetadot[2];
}

void rr_rpr_from_pose(const rr_Model *m, const double pose[3], double rpr[3]) {
  double dx = pose[0] - m->base[0], dy = pose[1] - m->base[1];
  rpr[0] = atan2(dy, dx);
  rpr[1] = hypot(dx, dy);
  rpr[2] = pose[2] - rpr[0];
}

/* d_2 below the singular distance. Only 0 <= d_2 < d_min is the singularity
 * (the head tip at the base point); d_2 is a distance, so a negative or NaN
 * one means the integration left the model's valid region instead. */
static rr_Status singular(const rr_Model *m, char *err, size_t errlen, double dist) {
  if (!err) return RR_ERR_SINGULAR;
  if (dist >= 0)
    snprintf(err, errlen,
             "RPR nominal mechanism singular: the head tip is %.3g m from the base point "
             "(%g, %g), below the singular distance %.3g m; theta_1 is undefined there. "
             "Move nominal.base away from the robot's path or use nominal.type PPR",
             dist, m->base[0], m->base[1], m->dmin);
  else
    snprintf(err, errlen,
             "RPR nominal state left its valid region: d_2 = %.3g m is no distance from "
             "the base point (those are >= 0): the integration diverged or stepped across "
             "the base point. "
             "Tighten simulation.rtol / simulation.atol, or use nominal.type PPR",
             dist);
  return RR_ERR_SINGULAR;
}

rr_Status rr_nominal_from_pose(const rr_Model *m, const double pose[3], const double *hint,
                               double theta_v[3]) {
  if (m->nominal == RR_NOMINAL_PPR) {
    memcpy(theta_v, pose, 3 * sizeof(double));
    return RR_OK;
  }
  double rpr[3];
  rr_rpr_from_pose(m, pose, rpr);
  if (!(rpr[1] >= m->dmin)) return singular(m, NULL, 0, rpr[1]);
  if (hint) {
    /* the branch of theta_1 nearest the hint keeps a trajectory continuous */
    double k = round((*hint - rpr[0]) / (2.0 * RR_PI));
    rpr[0] += 2.0 * RR_PI * k;
    rpr[2] -= 2.0 * RR_PI * k;
  }
  memcpy(theta_v, rpr, sizeof rpr);
  return RR_OK;
}

rr_Status rr_nominal_rates_from_pose_rates(const rr_Model *m, const double *theta,
                                           const double rates[3], double thetadot_v[3]) {
  if (m->nominal == RR_NOMINAL_PPR) {
    memcpy(thetadot_v, rates, 3 * sizeof(double));
    return RR_OK;
  }
  double c = cos(theta[0]), s = sin(theta[0]), dist = theta[1];
  if (!(dist >= m->dmin)) return singular(m, NULL, 0, dist);
  /* invert x_dot = d_dot c - d s t1_dot, y_dot = d_dot s + d c t1_dot */
  thetadot_v[1] = c * rates[0] + s * rates[1];
  thetadot_v[0] = (-s * rates[0] + c * rates[1]) / dist;
  thetadot_v[2] = rates[2] - thetadot_v[0];
  return RR_OK;
}

/* --- the passes -------------------------------------------------------------- */

rr_Status rr__kin_positions(const rr_Model *m, rr_Data *d, const double *theta) {
  const int N = m->N;
  if (m->nominal == RR_NOMINAL_PPR) {
    d->head[0] = theta[0];
    d->head[1] = theta[1];
    d->head[2] = theta[2];
    static const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    memcpy(d->Tv, I3, sizeof I3);
  } else {
    double dist = theta[1];
    if (!(dist >= m->dmin)) return singular(m, d->err, sizeof d->err, dist);
    double c = cos(theta[0]), s = sin(theta[0]);
    d->cs1 = c;
    d->sn1 = s;
    d->rpr[0] = theta[0];
    d->rpr[1] = dist;
    d->rpr[2] = theta[2];
    d->head[0] = m->base[0] + dist * c;
    d->head[1] = m->base[1] + dist * s;
    d->head[2] = theta[0] + theta[2];
    /* T_v = d(x_h, y_h, phi_1) / d(theta_1, d_2, theta_3) */
    double *T = d->Tv;
    T[0] = -dist * s; T[1] = c; T[2] = 0;
    T[3] = dist * c;  T[4] = s; T[5] = 0;
    T[6] = 1;         T[7] = 0; T[8] = 1;
  }
  /* absolute angles, tangents, joint points and centres of mass */
  double *p = d->p;
  p[0] = d->head[0];
  p[1] = d->head[1];
  double ang = d->head[2];
  for (int k = 0; k < N; k++) {
    if (k > 0) ang += theta[2 + k];
    double ex = cos(ang), ey = sin(ang), l = m->l[k];
    d->phi[k] = ang;
    d->e[2 * k] = ex;
    d->e[2 * k + 1] = ey;
    d->c[2 * k] = p[2 * k] - 0.5 * l * ex;
    d->c[2 * k + 1] = p[2 * k + 1] - 0.5 * l * ey;
    p[2 * k + 2] = p[2 * k] - l * ex;
    p[2 * k + 3] = p[2 * k + 1] - l * ey;
  }
  return RR_OK;
}

void rr__kin_velocities(const rr_Model *m, rr_Data *d, const double *thetadot) {
  const int N = m->N;
  d->vd[0] = thetadot[0];
  d->vd[1] = thetadot[1];
  d->vd[2] = thetadot[2];
  if (m->nominal == RR_NOMINAL_PPR) {
    d->headd[0] = thetadot[0];
    d->headd[1] = thetadot[1];
    d->headd[2] = thetadot[2];
    d->hbias[0] = d->hbias[1] = 0;
  } else {
    const double *T = d->Tv;
    double c = d->cs1, s = d->sn1, t1d = thetadot[0], dd = thetadot[1];
    double dist = d->rpr[1];
    d->headd[0] = T[0] * t1d + T[1] * dd;
    d->headd[1] = T[3] * t1d + T[4] * dd;
    d->headd[2] = t1d + thetadot[2];
    /* T_v_dot theta_v_dot: Coriolis and centripetal terms of the polar joint */
    d->hbias[0] = -2.0 * s * t1d * dd - dist * c * t1d * t1d;
    d->hbias[1] = 2.0 * c * t1d * dd - dist * s * t1d * t1d;
  }
  /* link rates and centre-of-mass velocities, head to tail */
  double pdx = d->headd[0], pdy = d->headd[1], om = d->headd[2];
  for (int k = 0; k < N; k++) {
    if (k > 0) om += thetadot[2 + k];
    double nx = -d->e[2 * k + 1], ny = d->e[2 * k], l = m->l[k];
    d->Om[k] = om;
    d->cd[2 * k] = pdx - 0.5 * l * nx * om;
    d->cd[2 * k + 1] = pdy - 0.5 * l * ny * om;
    pdx -= l * nx * om;
    pdy -= l * ny * om;
  }
}

void rr__kin_accelerations(const rr_Model *m, rr_Data *d, const double *thetadot,
                           const double *thetaddot) {
  (void)thetadot;
  const int N = m->N;
  double ax = d->hbias[0], ay = d->hbias[1], al = 0;
  d->vdd[0] = thetaddot ? thetaddot[0] : 0.0;
  d->vdd[1] = thetaddot ? thetaddot[1] : 0.0;
  d->vdd[2] = thetaddot ? thetaddot[2] : 0.0;
  if (thetaddot) {
    const double *T = d->Tv;
    ax += T[0] * thetaddot[0] + T[1] * thetaddot[1] + T[2] * thetaddot[2];
    ay += T[3] * thetaddot[0] + T[4] * thetaddot[1] + T[5] * thetaddot[2];
    al = T[6] * thetaddot[0] + T[7] * thetaddot[1] + T[8] * thetaddot[2];
  }
  d->headdd[0] = ax;
  d->headdd[1] = ay;
  for (int k = 0; k < N; k++) {
    if (k > 0 && thetaddot) al += thetaddot[2 + k];
    double ex = d->e[2 * k], ey = d->e[2 * k + 1], l = m->l[k], om2 = d->Om[k] * d->Om[k];
    /* u = perp(e) alpha - e Omega^2: the acceleration of p_k relative to p_{k+1} per length */
    double ux = -ey * al - ex * om2, uy = ex * al - ey * om2;
    d->al[k] = al;
    d->cdd[2 * k] = ax - 0.5 * l * ux;
    d->cdd[2 * k + 1] = ay - 0.5 * l * uy;
    ax -= l * ux;
    ay -= l * uy;
  }
}

void rr__chain_transpose(const rr_Model *m, const rr_Data *d, const double *W, double *tau) {
  /* tau_r = sum_k G^r_k^T W_k by a tail-to-head sweep of the force and moment
   * (about p_k) of every link behind joint k */
  double fx = 0, fy = 0, T = 0;
  for (int k = m->N - 1; k >= 0; k--) {
    const double *w = W + 3 * k;
    double l = m->l[k], ex = d->e[2 * k], ey = d->e[2 * k + 1];
    T += -l * cross2(ex, ey, fx + 0.5 * w[0], fy + 0.5 * w[1]) + w[2];
    fx += w[0];
    fy += w[1];
    tau[2 + k] = T;
  }
  tau[0] = fx;
  tau[1] = fy;
}

void rr__nominal_transpose(const rr_Data *d, double *tau) {
  /* tau_theta_v = T_v^T tau_r_v; the actual joints are unchanged */
  const double *T = d->Tv;
  double x = tau[0], y = tau[1], a = tau[2];
  tau[0] = T[0] * x + T[3] * y + T[6] * a;
  tau[1] = T[1] * x + T[4] * y + T[7] * a;
  tau[2] = T[2] * x + T[5] * y + T[8] * a;
}

rr_Status rr_link_frames(const rr_Model *m, rr_Data *d, const double *theta, double *com,
                         double *angle, double *joint) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  if (com) memcpy(com, d->c, (size_t)(2 * m->N) * sizeof(double));
  if (angle) memcpy(angle, d->phi, (size_t)m->N * sizeof(double));
  if (joint) memcpy(joint, d->p, (size_t)(2 * m->N + 2) * sizeof(double));
  return RR_OK;
}

rr_Status rr_center_of_mass(const rr_Model *m, rr_Data *d, const double *theta, double com[2]) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  double sx = 0, sy = 0;
  for (int k = 0; k < m->N; k++) {
    sx += m->m[k] * d->c[2 * k];
    sy += m->m[k] * d->c[2 * k + 1];
  }
  com[0] = sx / m->mtot;
  com[1] = sy / m->mtot;
  return RR_OK;
}

/* --- influence coefficients -------------------------------------------------------- */

/* G^r_k (3 x n) and H^r_k (3 x n x n) in chain coordinates r. */
static void influence_r(const rr_Model *m, const rr_Data *d, int k, double *G, double *H) {
  const int n = m->n;
  memset(G, 0, (size_t)(3 * n) * sizeof(double));
  G[0 * n + 0] = 1;
  G[1 * n + 1] = 1;
  for (int s = 0; s <= k; s++) {
    double vx = d->c[2 * k] - d->p[2 * s], vy = d->c[2 * k + 1] - d->p[2 * s + 1];
    G[0 * n + 2 + s] = -vy;
    G[1 * n + 2 + s] = vx;
    G[2 * n + 2 + s] = 1;
  }
  if (!H) return;
  memset(H, 0, (size_t)(3 * n * n) * sizeof(double));
  /* d/da_t perp(c_k - p_s) = -(c_k - p_max(s,t)) for s, t <= k */
  for (int s = 0; s <= k; s++)
    for (int t = 0; t <= k; t++) {
      int u = s > t ? s : t;
      double vx = d->c[2 * k] - d->p[2 * u], vy = d->c[2 * k + 1] - d->p[2 * u + 1];
      H[(0 * n + 2 + s) * n + 2 + t] = -vx;
      H[(1 * n + 2 + s) * n + 2 + t] = -vy;
    }
}

rr_Status rr_influence(const rr_Model *m, rr_Data *d, const double *theta, int k, double *G,
                       double *H) {
  if (k < 0 || k >= m->N) {
    snprintf(d->err, sizeof d->err, "rr_influence: link %d out of range [0, %d)", k, m->N);
    return RR_ERR_INPUT;
  }
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  const int n = m->n;
  double *Gr = d->G, *Hr = d->H;
  influence_r(m, d, k, Gr, H ? Hr : NULL);
  if (m->nominal == RR_NOMINAL_PPR) {
    if (G) memcpy(G, Gr, (size_t)(3 * n) * sizeof(double));
    if (H) memcpy(H, Hr, (size_t)(3 * n * n) * sizeof(double));
    return RR_OK;
  }
  /* RPR: G = G^r T with T = blkdiag(T_v, I) */
  const double *T = d->Tv;
  for (int r = 0; G && r < 3; r++) {
    const double *gr = Gr + r * n;
    double *go = G + r * n;
    for (int j = 0; j < 3; j++) go[j] = gr[0] * T[j] + gr[1] * T[3 + j] + gr[2] * T[6 + j];
    for (int j = 3; j < n; j++) go[j] = gr[j];
  }
  if (!H) return RR_OK;
  /* H[r][j][i] = sum_{l,q} T[l][j] H^r[r][l][q] T[q][i] + sum_l G^r[r][l] dT[l][j]/dtheta_i.
   * T differs from I only in its leading 3 x 3 block, so transform rows then columns. */
  double c = d->cs1, s = d->sn1, dist = theta[1];
  /* dT_v / d theta_1 and dT_v / d d_2 (dT_v / d theta_3 = 0) */
  const double dT0[9] = {-dist * c, -s, 0, -dist * s, c, 0, 0, 0, 0};
  const double dT1[9] = {-s, 0, 0, c, 0, 0, 0, 0, 0};
  for (int r = 0; r < 3; r++) {
    double *Hrr = Hr + (size_t)r * n * n;
    double *Ho = H + (size_t)r * n * n;
    /* rows j: (T^T H^r)[j][q] */
    for (int q = 0; q < n; q++) {
      double h0 = Hrr[0 * n + q], h1 = Hrr[1 * n + q], h2 = Hrr[2 * n + q];
      for (int j = 0; j < 3; j++) Ho[j * n + q] = T[j] * h0 + T[3 + j] * h1 + T[6 + j] * h2;
      for (int j = 3; j < n; j++) Ho[j * n + q] = Hrr[j * n + q];
    }
    /* columns i: (T^T H^r T)[j][i] */
    for (int j = 0; j < n; j++) {
      double *row = Ho + j * n;
      double h0 = row[0], h1 = row[1], h2 = row[2];
      for (int i = 0; i < 3; i++) row[i] = h0 * T[i] + h1 * T[3 + i] + h2 * T[6 + i];
    }
    /* the polar joint's own curvature: G^r[r][l] dT[l][j] / dtheta_i, j, i < 3 */
    const double *gr = Gr + r * n;
    for (int j = 0; j < 3; j++) {
      Ho[j * n + 0] += gr[0] * dT0[j] + gr[1] * dT0[3 + j] + gr[2] * dT0[6 + j];
      Ho[j * n + 1] += gr[0] * dT1[j] + gr[1] * dT1[3 + j] + gr[2] * dT1[6 + j];
    }
  }
  return RR_OK;
}
