/* tangent.c: the directional derivative of inverse dynamics, analytic, O(N).
 *
 * Differentiates every step of rr_inverse_dynamics (head map, link rates and
 * accelerations, ground wrench, tail-to-head transpose) along a direction
 * (dtheta, dtheta_dot, dtheta_ddot). The integrator's Jacobian and the
 * forward sensitivities are built from it:
 *   d theta_ddot = M^-1 (d tau_e - dID(dtheta, dtheta_dot, 0)).
 * Its finite-difference twin is in tests/test_dynamics.c. */
#include <math.h>

#include "data_impl.h"

#define AT(v, i) ((v) ? (v)[i] : 0.0)

static inline double cross2(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}

/* Tangent of the head tip's position (dh: x, y, phi), velocity (dhd: x, y,
 * phi) and acceleration (dhdd: x, y, alpha) for the RPR map
 *   x = b_x + d cos t, y = b_y + d sin t, phi_1 = t + t_3. */
static void rpr_head_tangent(const rr_Data *d, const double *dth, const double *dthd,
                             const double *dthdd, double dh[3], double dhd[3], double dhdd[3]) {
  double c = d->cs1, s = d->sn1;
  double D = d->rpr[1], Dd = d->vd[1], Ddd = d->vdd[1];
  double td = d->vd[0], tdd = d->vdd[0];
  double dt = AT(dth, 0), dD = AT(dth, 1);
  double dtd = AT(dthd, 0), dDd = AT(dthd, 1);
  double dtdd = AT(dthdd, 0), dDdd = AT(dthdd, 1);
  dh[0] = dD * c - D * s * dt;
  dh[1] = dD * s + D * c * dt;
  dh[2] = dt + AT(dth, 2);
  /* x_dot = D_dot c - D s t_dot, y_dot = D_dot s + D c t_dot */
  dhd[0] = dDd * c - Dd * s * dt - dD * s * td - D * c * dt * td - D * s * dtd;
  dhd[1] = dDd * s + Dd * c * dt + dD * c * td - D * s * dt * td + D * c * dtd;
  dhd[2] = dtd + AT(dthd, 2);
  /* x_ddot = D_ddot c - 2 D_dot s t_dot - D c t_dot^2 - D s t_ddot, and y alike */
  dhdd[0] = dDdd * c - Ddd * s * dt - 2.0 * (dDd * s * td + Dd * c * dt * td + Dd * s * dtd) -
            (dD * c * td * td - D * s * dt * td * td + 2.0 * D * c * td * dtd) -
            (dD * s * tdd + D * c * dt * tdd + D * s * dtdd);
  dhdd[1] = dDdd * s + Ddd * c * dt + 2.0 * (dDd * c * td - Dd * s * dt * td + Dd * c * dtd) -
            (dD * s * td * td + D * c * dt * td * td + 2.0 * D * s * td * dtd) +
            (dD * c * tdd - D * s * dt * tdd + D * c * dtdd);
  dhdd[2] = dtdd + AT(dthdd, 2);
}

void rr__id_tangent(const rr_Model *m, rr_Data *d, const double *dth, const double *dthd,
                    const double *dthdd, double *dtau) {
  const int N = m->N;
  double dh[3], dhd[3], dhdd[3];
  if (m->nominal == RR_NOMINAL_PPR) {
    for (int i = 0; i < 3; i++) {
      dh[i] = AT(dth, i);
      dhd[i] = AT(dthd, i);
      dhdd[i] = AT(dthdd, i);
    }
  } else {
    rpr_head_tangent(d, dth, dthd, dthdd, dh, dhd, dhdd);
  }

  /* head to tail: link angle, rate and acceleration tangents, then the
   * tangents of centre-of-mass velocity and acceleration, ground wrench and W */
  double dphi = dh[2], dom = dhd[2], dal = dhdd[2];
  double dpdx = dhd[0], dpdy = dhd[1], dpddx = dhdd[0], dpddy = dhdd[1];
  for (int k = 0; k < N; k++) {
    if (k > 0) {
      dphi += AT(dth, 2 + k);
      dom += AT(dthd, 2 + k);
      dal += AT(dthdd, 2 + k);
    }
    double ex = d->e[2 * k], ey = d->e[2 * k + 1], nx = -ey, ny = ex;
    double l = m->l[k], om = d->Om[k], al = d->al[k];
    /* d(perp(e) Omega) */
    double dvx = -ex * om * dphi + nx * dom, dvy = -ey * om * dphi + ny * dom;
    double dcd[2] = {dpdx - 0.5 * l * dvx, dpdy - 0.5 * l * dvy};
    dpdx -= l * dvx;
    dpdy -= l * dvy;
    /* d(perp(e) alpha - e Omega^2) */
    double dux = -ex * al * dphi - nx * om * om * dphi + nx * dal - 2.0 * ex * om * dom;
    double duy = -ey * al * dphi - ny * om * om * dphi + ny * dal - 2.0 * ey * om * dom;
    double dcddx = dpddx - 0.5 * l * dux, dcddy = dpddy - 0.5 * l * duy;
    dpddx -= l * dux;
    dpddy -= l * duy;
    double dF[3];
    rr__friction_tangent(m, d, k, dcd, dphi, dom, dF);
    double *dw = d->dW + 3 * k;
    dw[0] = m->m[k] * dcddx - dF[0];
    dw[1] = m->m[k] * dcddy - dF[1];
    dw[2] = m->J[k] * dal - dF[2];
    d->dphi[k] = dphi;
    d->dcd[2 * k] = dcd[0];
    d->dcd[2 * k + 1] = dcd[1];
    d->dOm[k] = dom;
    d->dF[3 * k] = dF[0];
    d->dF[3 * k + 1] = dF[1];
    d->dF[3 * k + 2] = dF[2];
  }

  /* tail to head: tangent of rr__chain_transpose */
  double fx = 0, fy = 0, dfx = 0, dfy = 0, dT = 0;
  for (int k = N - 1; k >= 0; k--) {
    const double *w = d->W + 3 * k, *dw = d->dW + 3 * k;
    double l = m->l[k], ex = d->e[2 * k], ey = d->e[2 * k + 1], ph = d->dphi[k];
    double Xx = fx + 0.5 * w[0], Xy = fy + 0.5 * w[1];
    double dXx = dfx + 0.5 * dw[0], dXy = dfy + 0.5 * dw[1];
    dT += -l * (cross2(-ey * ph, ex * ph, Xx, Xy) + cross2(ex, ey, dXx, dXy)) + dw[2];
    fx += w[0];
    fy += w[1];
    dfx += dw[0];
    dfy += dw[1];
    dtau[2 + k] = dT;
  }
  dtau[0] = dfx;
  dtau[1] = dfy;
  if (m->nominal == RR_NOMINAL_PPR) return;

  /* RPR: tau_theta_v = T_v^T tau_r_v, differentiated through T_v too */
  double c = d->cs1, s = d->sn1, D = d->rpr[1], dt = AT(dth, 0), dD = AT(dth, 1);
  double tx = fx, ty = fy, dtx = dtau[0], dty = dtau[1], dtp = dtau[2];
  dtau[0] = (-dD * s - D * c * dt) * tx + (dD * c - D * s * dt) * ty +
            (-D * s * dtx + D * c * dty + dtp);
  dtau[1] = -s * dt * tx + c * dt * ty + c * dtx + s * dty;
  dtau[2] = dtp;
}
