/* observe.c: head pose, RPR coordinates, centre of mass, joint torques and
 * energy of a state, with rates and accelerations from the forward dynamics. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "data_impl.h"
#include "rootless/observe.h"
#include "rr_math.h"

/* theta_1, d_2, theta_3 and their first two derivatives from the head
 * tip's position p, velocity v, acceleration a relative to the base point */
static rr_Status rpr_motion(const rr_Model *m, rr_Data *d, rr_Observation *o,
                            const double *hint) {
  double dx = o->pose[0] - m->base[0], dy = o->pose[1] - m->base[1];
  double vx = o->pose_rate[0], vy = o->pose_rate[1];
  double ax = o->pose_acc[0], ay = o->pose_acc[1];
  double r2 = dx * dx + dy * dy, r = sqrt(r2);
  o->rpr_defined = r >= m->dmin;
  if (!o->rpr_defined) {
    memset(o->rpr, 0, sizeof o->rpr);
    memset(o->rpr_rate, 0, sizeof o->rpr_rate);
    memset(o->rpr_acc, 0, sizeof o->rpr_acc);
    if (m->nominal == RR_NOMINAL_PPR) return RR_OK;
    snprintf(d->err, sizeof d->err,
             "the head tip is %.3g m from the base point (%g, %g): the RPR nominal mechanism "
             "is singular there; move nominal.base",
             r, m->base[0], m->base[1]);
    return RR_ERR_SINGULAR;
  }
  double dot = dx * vx + dy * vy, crs = dx * vy - dy * vx;
  double t1 = atan2(dy, dx);
  if (hint) t1 += 2.0 * RR_PI * round((*hint - t1) / (2.0 * RR_PI));
  o->rpr[0] = t1;
  o->rpr[1] = r;
  o->rpr[2] = o->pose[2] - t1;
  o->rpr_rate[0] = crs / r2;
  o->rpr_rate[1] = dot / r;
  o->rpr_rate[2] = o->pose_rate[2] - o->rpr_rate[0];
  o->rpr_acc[0] = (dx * ay - dy * ax) / r2 - 2.0 * crs * dot / (r2 * r2);
  o->rpr_acc[1] = (vx * vx + vy * vy + dx * ax + dy * ay) / r - dot * dot / (r2 * r);
  o->rpr_acc[2] = o->pose_acc[2] - o->rpr_acc[0];
  return RR_OK;
}

rr_Status rr_observe(const rr_Model *m, rr_Data *d, const rr_Gait *g, double t, const double *y,
                     const double *theta1_hint, rr_Observation *o) {
  const int n = m->n, nj = m->nj;
  /* v1..v3 hold theta, theta_dot, theta_ddot; ref the reference */
  double *th = d->v1, *thd = d->v2, *thdd = d->v3;
  double *ref = d->ref, *refd = ref + nj, *refdd = refd + nj;
  rr_Status st;
  rr_gait_reference(g, t, nj, ref, refd, refdd);
  o->t = t;
  if (m->drive == RR_DRIVE_COMPLIANT) {
    memcpy(th, y, (size_t)n * sizeof(double));
    memcpy(thd, y + n, (size_t)n * sizeof(double));
    if ((st = rr_forward_dynamics(m, d, th, thd, ref, refd, thdd)) != RR_OK) return st;
    rr_drive_torques(m, th + 3, thd + 3, ref, refd, o->tau);
  } else {
    memcpy(th, y, 3 * sizeof(double));
    memcpy(thd, y + 3, 3 * sizeof(double));
    memcpy(th + 3, ref, (size_t)nj * sizeof(double));
    memcpy(thd + 3, refd, (size_t)nj * sizeof(double));
    memcpy(thdd + 3, refdd, (size_t)nj * sizeof(double));
    if ((st = rr_forward_dynamics_prescribed(m, d, y, y + 3, ref, refd, refdd, thdd, o->tau)) !=
        RR_OK)
      return st;
    /* the prescribed pass used v1..v4 as scratch: restore the full state */
    memcpy(th, y, 3 * sizeof(double));
    memcpy(thd, y + 3, 3 * sizeof(double));
    memcpy(th + 3, ref, (size_t)nj * sizeof(double));
    memcpy(thd + 3, refd, (size_t)nj * sizeof(double));
    memcpy(thdd + 3, refdd, (size_t)nj * sizeof(double));
  }
  memcpy(o->q, th + 3, (size_t)nj * sizeof(double));
  memcpy(o->qd, thd + 3, (size_t)nj * sizeof(double));

  /* head motion from one more kinematic pass with the accelerations */
  if ((st = rr__kin_positions(m, d, th)) != RR_OK) return st;
  rr__kin_velocities(m, d, thd);
  rr__kin_accelerations(m, d, thd, thdd);
  memcpy(o->pose, d->head, sizeof o->pose);
  memcpy(o->pose_rate, d->headd, sizeof o->pose_rate);
  o->pose_acc[0] = d->headdd[0];
  o->pose_acc[1] = d->headdd[1];
  o->pose_acc[2] = d->al[0];

  double sx = 0, sy = 0, svx = 0, svy = 0, ke = 0;
  for (int k = 0; k < m->N; k++) {
    double vx = d->cd[2 * k], vy = d->cd[2 * k + 1];
    sx += m->m[k] * d->c[2 * k];
    sy += m->m[k] * d->c[2 * k + 1];
    svx += m->m[k] * vx;
    svy += m->m[k] * vy;
    ke += 0.5 * m->m[k] * (vx * vx + vy * vy) + 0.5 * m->J[k] * d->Om[k] * d->Om[k];
  }
  o->com[0] = sx / m->mtot;
  o->com[1] = sy / m->mtot;
  o->com_vel[0] = svx / m->mtot;
  o->com_vel[1] = svy / m->mtot;
  o->kinetic_energy = ke;
  return rpr_motion(m, d, o, theta1_hint);
}
