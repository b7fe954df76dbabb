/* friction.c: the ground's wrench on every link (MODEL.md section 4) and its
 * directional derivative.
 *
 * With t = e(phi_k), n = perp(t), v_t = c_dot.t, v_n = c_dot.n:
 *   viscous: f = -(c_t v_t t + c_n v_n n) = -c_n c_dot - (c_t - c_n) v_t t,
 *            t_z = -c_r phi_dot
 *   coulomb: f = -m g (mu_t tanh(v_t/eps) t + mu_n tanh(v_n/eps) n), t_z = 0
 *   none:    f = 0, t_z = 0 */
#include <math.h>
#include <string.h>

#include "data_impl.h"

void rr__friction(const rr_Model *m, rr_Data *d) {
  const rr_FrictionDef *fr = &m->friction;
  const int N = m->N;
  double *F = d->F;
  switch (fr->model) {
    case RR_FRICTION_NONE:
      memset(F, 0, (size_t)(3 * N) * sizeof(double));
      return;
    case RR_FRICTION_VISCOUS:
      for (int k = 0; k < N; k++) {
        double ex = d->e[2 * k], ey = d->e[2 * k + 1];
        double vx = d->cd[2 * k], vy = d->cd[2 * k + 1];
        double vt = ex * vx + ey * vy, dc = fr->ct - fr->cn;
        F[3 * k] = -fr->cn * vx - dc * vt * ex;
        F[3 * k + 1] = -fr->cn * vy - dc * vt * ey;
        F[3 * k + 2] = -m->cr[k] * d->Om[k];
      }
      return;
    case RR_FRICTION_COULOMB:
      for (int k = 0; k < N; k++) {
        double ex = d->e[2 * k], ey = d->e[2 * k + 1], nx = -ey, ny = ex;
        double vx = d->cd[2 * k], vy = d->cd[2 * k + 1];
        double load = m->m[k] * fr->g;
        double ft = fr->mu_t * tanh((ex * vx + ey * vy) / fr->eps);
        double fn = fr->mu_n * tanh((nx * vx + ny * vy) / fr->eps);
        F[3 * k] = -load * (ft * ex + fn * nx);
        F[3 * k + 1] = -load * (ft * ey + fn * ny);
        F[3 * k + 2] = 0;
      }
      return;
  }
}

void rr__friction_tangent(const rr_Model *m, const rr_Data *d, int k, const double dcd[2],
                          double dphi, double dOm, double dF[3]) {
  const rr_FrictionDef *fr = &m->friction;
  double ex = d->e[2 * k], ey = d->e[2 * k + 1], nx = -ey, ny = ex;
  double vx = d->cd[2 * k], vy = d->cd[2 * k + 1];
  double vt = ex * vx + ey * vy, vn = nx * vx + ny * vy;
  /* d t = n dphi, d n = -t dphi */
  double dvt = vn * dphi + ex * dcd[0] + ey * dcd[1];
  double dvn = -vt * dphi + nx * dcd[0] + ny * dcd[1];
  switch (fr->model) {
    case RR_FRICTION_NONE:
      dF[0] = dF[1] = dF[2] = 0;
      return;
    case RR_FRICTION_VISCOUS: {
      double dc = fr->ct - fr->cn;
      dF[0] = -fr->cn * dcd[0] - dc * (dvt * ex + vt * nx * dphi);
      dF[1] = -fr->cn * dcd[1] - dc * (dvt * ey + vt * ny * dphi);
      dF[2] = -m->cr[k] * dOm;
      return;
    }
    case RR_FRICTION_COULOMB: {
      double load = m->m[k] * fr->g, eps = fr->eps;
      double tht = tanh(vt / eps), thn = tanh(vn / eps);
      double ft = fr->mu_t * tht, fn = fr->mu_n * thn;
      double dft = fr->mu_t * (1.0 - tht * tht) * dvt / eps;
      double dfn = fr->mu_n * (1.0 - thn * thn) * dvn / eps;
      /* f = -load (ft t + fn n) */
      dF[0] = -load * (dft * ex + ft * nx * dphi + dfn * nx - fn * ex * dphi);
      dF[1] = -load * (dft * ey + ft * ny * dphi + dfn * ny - fn * ey * dphi);
      dF[2] = 0;
      return;
    }
  }
}

rr_Status rr_link_friction(const rr_Model *m, rr_Data *d, const double *theta,
                           const double *thetadot, double *F) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__kin_velocities(m, d, thetadot);
  rr__friction(m, d);
  memcpy(F, d->F, (size_t)(3 * m->N) * sizeof(double));
  return RR_OK;
}

rr_Status rr_friction_forces(const rr_Model *m, rr_Data *d, const double *theta,
                             const double *thetadot, double *tau_f) {
  rr_Status st = rr__kin_positions(m, d, theta);
  if (st != RR_OK) return st;
  rr__kin_velocities(m, d, thetadot);
  rr__friction(m, d);
  rr__chain_transpose(m, d, d->F, tau_f);
  if (m->nominal == RR_NOMINAL_RPR) rr__nominal_transpose(d, tau_f);
  return RR_OK;
}
