/* rootless/dynamics.h: kinematics, influence coefficients and dynamics of the
 * chain on its nominal mechanism (MODEL.md sections 1-6, paper Eq. 1-5).
 *
 * Generalized coordinates theta = (theta_v (3), theta_a (N-1)), n = N + 2:
 *   RPR: theta_v = (theta_1, d_2, theta_3) about the model's base point;
 *   PPR: theta_v = (x_h, y_h, phi_1).
 * theta_a = (q_1 ... q_{N-1}) are the actual joints. Links are numbered
 * k = 0 .. N-1 here (the head is link 0). Matrices are row-major.
 *
 * Every function takes an rr_Data workspace made for the model; it owns all
 * scratch memory, so none of these allocate. A workspace is not thread-safe;
 * make one per thread. Functions that can meet the RPR singularity (d_2 below
 * the model's singular distance) return RR_ERR_SINGULAR and leave a message
 * in rr_data_error. */
#ifndef ROOTLESS_DYNAMICS_H
#define ROOTLESS_DYNAMICS_H

#include "rootless/model.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rr_Data rr_Data;

/* Workspace for one model, every buffer sized once. NULL when out of memory. */
rr_Data *rr_data_create(const rr_Model *m);
void rr_data_destroy(rr_Data *d);
/* The last error message with context; "" when none. Owned by d. */
const char *rr_data_error(const rr_Data *d);

/* --- coordinates ----------------------------------------------------------- */

/* Head pose (x_h, y_h, phi_1) of theta (n). */
void rr_head_pose(const rr_Model *m, const double *theta, double pose[3]);
/* Head pose rates (x_h_dot, y_h_dot, phi_1_dot). */
void rr_head_rates(const rr_Model *m, const double *theta, const double *thetadot,
                   double rates[3]);
/* theta_v for a head pose (RR_ERR_SINGULAR for RPR with the head tip at the
 * base point). theta_1 is chosen in (-pi, pi], or nearest to hint_theta1
 * (modulo 2 pi) when hint is not NULL. */
rr_Status rr_nominal_from_pose(const rr_Model *m, const double pose[3], const double *hint,
                               double theta_v[3]);
/* theta_v_dot for head pose rates at theta (RR_ERR_SINGULAR as above). */
rr_Status rr_nominal_rates_from_pose_rates(const rr_Model *m, const double *theta,
                                           const double rates[3], double thetadot_v[3]);
/* The RPR coordinates (theta_1, d_2, theta_3) of a head pose about the
 * model's base point, whatever the model's own nominal mechanism. */
void rr_rpr_from_pose(const rr_Model *m, const double pose[3], double rpr[3]);

/* Link geometry at theta: centres of mass com (N x 2), absolute angles
 * angle (N), joint points joint ((N+1) x 2, joint[0] is the head tip). Any
 * output may be NULL. */
rr_Status rr_link_frames(const rr_Model *m, rr_Data *d, const double *theta, double *com,
                         double *angle, double *joint);
/* Centre of mass of the whole robot (2). */
rr_Status rr_center_of_mass(const rr_Model *m, rr_Data *d, const double *theta, double com[2]);

/* --- influence coefficients (paper Eq. 1-3) -------------------------------- */

/* First- and second-order influence coefficients of link k's centre-of-mass
 * twist V_k = (c_k_dot, phi_k_dot) = G_k theta_dot: G (3 x n) and
 * H (3 x n x n), H[(r n + j) n + i] = d G[r][j] / d theta_i. Analytic.
 * Either output may be NULL. O(n^2) per link: for analysis and tests. */
rr_Status rr_influence(const rr_Model *m, rr_Data *d, const double *theta, int k, double *G,
                       double *H);

/* --- the terms of Eq. 1: M theta_ddot + c = tau_f + tau_e ------------------ */

/* M (n x n) = sum_k G_k^T N_k G_k (Eq. 2), by composite-body sums, O(N^2). */
rr_Status rr_mass_matrix(const rr_Model *m, rr_Data *d, const double *theta, double *M);
/* The same M formed literally from rr_influence, O(N^3): a reference. */
rr_Status rr_mass_matrix_reference(const rr_Model *m, rr_Data *d, const double *theta,
                                   double *M);
/* c (n) = sum_k G_k^T N_k (theta_dot^T H_k theta_dot) (Eq. 3) in O(N) from
 * the links' velocity-product accelerations; no Christoffel tensor formed. */
rr_Status rr_coriolis(const rr_Model *m, rr_Data *d, const double *theta,
                      const double *thetadot, double *c);
/* The same c from rr_influence's H_k, O(N^4): a reference. */
rr_Status rr_coriolis_reference(const rr_Model *m, rr_Data *d, const double *theta,
                                const double *thetadot, double *c);
/* Ground wrench on every link F (N x 3: f_x, f_y, t_z at the centre of mass,
 * N, N m), MODEL.md section 4. */
rr_Status rr_link_friction(const rr_Model *m, rr_Data *d, const double *theta,
                           const double *thetadot, double *F);
/* Generalized ground forces tau_f (n) = sum_k G_k^T F_k (Eq. 4). */
rr_Status rr_friction_forces(const rr_Model *m, rr_Data *d, const double *theta,
                             const double *thetadot, double *tau_f);
/* Joint drive torques tau_a (N-1) of the compliant drive for joint angles q,
 * rates qd and the reference ref, refd (each N-1), MODEL.md section 3. */
void rr_drive_torques(const rr_Model *m, const double *q, const double *qd, const double *ref,
                      const double *refd, double *tau_a);

/* --- dynamics ---------------------------------------------------------------- */

/* Inverse dynamics without the drive: tau (n) = M theta_ddot + c - tau_f. O(N). */
rr_Status rr_inverse_dynamics(const rr_Model *m, rr_Data *d, const double *theta,
                              const double *thetadot, const double *thetaddot, double *tau);
/* Its directional derivative along (dtheta, dthetadot, dthetaddot), any of
 * which may be NULL for zero: dtau (n). Analytic, O(N). */
rr_Status rr_inverse_dynamics_tangent(const rr_Model *m, rr_Data *d, const double *theta,
                                      const double *thetadot, const double *thetaddot,
                                      const double *dtheta, const double *dthetadot,
                                      const double *dthetaddot, double *dtau);
/* Forward dynamics of the compliant drive: theta_ddot (n) from Eq. 1 with
 * tau_e = (0, tau_a(ref, refd)). */
rr_Status rr_forward_dynamics(const rr_Model *m, rr_Data *d, const double *theta,
                              const double *thetadot, const double *ref, const double *refd,
                              double *thetaddot);
/* Forward dynamics of the prescribed drive (MODEL.md section 6): theta_a =
 * ref, theta_a_dot = refd, theta_a_ddot = refdd; returns theta_v_ddot (3)
 * = M_vv^-1 (tau_vf - c_v - M_va refdd) and, if tau_a is not NULL, the joint
 * torques (N-1) that hold the joints on the reference. theta_v, thetadot_v (3). */
rr_Status rr_forward_dynamics_prescribed(const rr_Model *m, rr_Data *d, const double *theta_v,
                                         const double *thetadot_v, const double *ref,
                                         const double *refd, const double *refdd,
                                         double *thetaddot_v, double *tau_a);

/* --- invariants ---------------------------------------------------------------- */

/* Kinetic energy 1/2 theta_dot^T M theta_dot (J). */
rr_Status rr_kinetic_energy(const rr_Model *m, rr_Data *d, const double *theta,
                            const double *thetadot, double *ke);
/* Linear momentum (2, kg m/s) and angular momentum about the centre of mass
 * (kg m^2/s) in P (3); com (2) if not NULL. */
rr_Status rr_momentum(const rr_Model *m, rr_Data *d, const double *theta,
                      const double *thetadot, double P[3], double *com);

#ifdef __cplusplus
}
#endif
#endif
