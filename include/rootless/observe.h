/* rootless/observe.h: everything worth recording about a state, for
 * trajectory files, plots and checks. */
#ifndef ROOTLESS_OBSERVE_H
#define ROOTLESS_OBSERVE_H

#include "rootless/dynamics.h"
#include "rootless/gait.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rr_Observation {
  double t;               /* time (s) */
  double pose[3];         /* head x_h, y_h (m), phi_1 (rad) */
  double pose_rate[3];    /* their rates */
  double pose_acc[3];     /* their accelerations */
  int rpr_defined;        /* 0 when the head tip is within the singular distance of the
                             base point: the RPR coordinates are undefined there */
  double rpr[3];          /* theta_1 (rad), d_2 (m), theta_3 (rad) about the base point */
  double rpr_rate[3];
  double rpr_acc[3];
  double com[2];          /* centre of mass (m) */
  double com_vel[2];      /* its velocity (m/s) */
  double kinetic_energy;  /* (J) */
  double *q, *qd, *tau;   /* (N-1) joint angles, rates, torques (N m); caller's storage */
} rr_Observation;

/* Observe the integrator state y (rr_model_nstates) at time t under gait g.
 * theta_1 is unwrapped to the branch nearest *theta1_hint when the hint is not
 * NULL. Where the head tip sits on the base point the RPR coordinates are
 * undefined: for an RPR model that is the singularity (RR_ERR_SINGULAR, as
 * in the dynamics); for a PPR model rpr_defined is 0 and the rest is valid. */
rr_Status rr_observe(const rr_Model *m, rr_Data *d, const rr_Gait *g, double t, const double *y,
                     const double *theta1_hint, rr_Observation *out);

#ifdef __cplusplus
}
#endif
#endif
