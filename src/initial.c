/* initial.c: initial states (joints on the reference, nominal rates zero or
 * momentum-free), and the coordinates a state stands for. */
#include <stdio.h>
#include <string.h>

#include "data_impl.h"
#include "rootless/sim.h"

void rr_state_coordinates(const rr_Model *m, const rr_Gait *g, double t, const double *y,
                          double *theta) {
  memcpy(theta, y, 3 * sizeof(double));
  if (m->drive == RR_DRIVE_COMPLIANT) memcpy(theta + 3, y + 3, (size_t)m->nj * sizeof(double));
  else rr_gait_reference(g, t, m->nj, theta + 3, NULL, NULL);
}

rr_Status rr_initial_state(const rr_Model *m, const rr_Gait *g, double t0, const double head[3],
                           rr_NominalRates rates, double *y, char *err, size_t errlen) {
  rr_Data *d = rr_data_create(m);
  if (!d) {
    if (err && errlen) snprintf(err, errlen, "out of memory");
    return RR_ERR_MEMORY;
  }
  rr_Status st = rr_initial_state_data(m, d, g, t0, head, rates, y, err, errlen);
  rr_data_destroy(d);
  return st;
}

rr_Status rr_initial_state_data(const rr_Model *m, rr_Data *d, const rr_Gait *g, double t0,
                                const double head[3], rr_NominalRates rates, double *y, char *err,
                                size_t errlen) {
  const int n = m->n, nj = m->nj;
  double thv[3], thdv[3] = {0, 0, 0};
  rr_Status st = rr_nominal_from_pose(m, head, NULL, thv);
  if (st != RR_OK) {
    if (err && errlen)
      snprintf(err, errlen,
               "initial.head: the head tip (%g, %g) is on the RPR base point (%g, %g), where "
               "the nominal mechanism is singular; move nominal.base or use nominal.type PPR",
               head[0], head[1], m->base[0], m->base[1]);
    return st;
  }
  double *th = d->v1, *thd = d->v2;
  memcpy(th, thv, sizeof thv);
  memset(thd, 0, 3 * sizeof(double));
  rr_gait_reference(g, t0, nj, th + 3, thd + 3, NULL);
  if (rates == RR_RATES_MOMENTUM_FREE) {
    /* M_vv theta_v_dot = -M_va theta_a_dot: zero linear momentum and zero
     * angular momentum about the head tip, hence about any point */
    double *Mv = d->G, Mvv[9], b[3];
    if ((st = rr__kin_positions(m, d, th)) != RR_OK) return st;
    rr__mass_matrix_vrows(m, d, Mv);
    for (int i = 0; i < 3; i++) {
      double s = 0;
      for (int j = 0; j < nj; j++) s -= Mv[i * n + 3 + j] * thd[3 + j];
      b[i] = s;
      for (int j = 0; j < 3; j++) Mvv[3 * i + j] = Mv[i * n + j];
    }
    if (rru_solve3(Mvv, b, thdv) != 0) {
      if (err && errlen) snprintf(err, errlen, "initial: M_vv is singular at the initial pose");
      return RR_ERR_SINGULAR;
    }
  }
  if (m->drive == RR_DRIVE_COMPLIANT) {
    memcpy(y, th, (size_t)n * sizeof(double));
    memcpy(y + n, thdv, 3 * sizeof(double));
    memcpy(y + n + 3, thd + 3, (size_t)nj * sizeof(double));
  } else {
    memcpy(y, thv, sizeof thv);
    memcpy(y + 3, thdv, sizeof thdv);
  }
  return RR_OK;
}
