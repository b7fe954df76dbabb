/* drive.c: joint drive torques (MODEL.md section 3, paper Eq. 5).
 *
 * Only the actual joints are driven (K_v = 0): tau_a,j = K_j (theta_s,j - q_j)
 * + D_j (theta_s,j_dot - q_j_dot). The prescribed drive has no torque law: its
 * torques are whatever keeps q on the reference (rr_forward_dynamics_prescribed). */
#include "model_impl.h"
#include "rootless/dynamics.h"

void rr_drive_torques(const rr_Model *m, const double *q, const double *qd, const double *ref,
                      const double *refd, double *tau_a) {
  for (int j = 0; j < m->nj; j++)
    tau_a[j] = m->K[j] * (ref[j] - q[j]) + m->D[j] * (refd[j] - qd[j]);
}
