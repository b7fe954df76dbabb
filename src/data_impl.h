/* data_impl.h: the rr_Data workspace and the library's internal dynamics
 * passes. Not installed.
 *
 * The passes work in the "physical" chain coordinates r = (x_h, y_h, a_0 ..
 * a_{N-1}) with a_0 = phi_1 and a_s = q_s: angle a_s sits at joint point p_s
 * and turns links k >= s, so link k's absolute angle is phi_k = sum_{s<=k} a_s.
 * For PPR r = theta; for RPR only the first three entries differ and the
 * 3 x 3 Jacobian T_v = d(x_h, y_h, phi_1)/d theta_v maps between them
 * (G_k = G^r_k T, M = T^T M^r T, tau_theta = T^T tau_r). */
#ifndef ROOTLESS_DATA_IMPL_H
#define ROOTLESS_DATA_IMPL_H

#include "model_impl.h"
#include "rootless/dynamics.h"

struct rr_Data {
  const rr_Model *model;
  int N, n;

  /* positions (rr__kin_positions) */
  double head[3];  /* x_h, y_h, phi_1 */
  double Tv[9];    /* d head / d theta_v (3 x 3); identity for PPR */
  double rpr[3];   /* theta_v of the last RPR position pass */
  double cs1, sn1; /* cos, sin of theta_1 (RPR) */
  double *phi;     /* (N) link angles */
  double *e;       /* (N x 2) link tangents e(phi_k) */
  double *p;       /* ((N+1) x 2) joint points, p_0 the head tip */
  double *c;       /* (N x 2) centres of mass */

  /* velocities (rr__kin_velocities) */
  double vd[3];    /* theta_v_dot of the last velocity pass */
  double vdd[3];   /* theta_v_ddot of the last acceleration pass */
  double headd[3]; /* x_h_dot, y_h_dot, phi_1_dot */
  double hbias[2]; /* T_v_dot theta_v_dot: the head's velocity-product acceleration */
  double *Om;      /* (N) link angular rates */
  double *cd;      /* (N x 2) centre-of-mass velocities */

  /* accelerations and wrenches (rr__kin_accelerations, rr__wrenches) */
  double headdd[2];/* head tip acceleration */
  double *al;      /* (N) link angular accelerations */
  double *cdd;     /* (N x 2) centre-of-mass accelerations */
  double *F;       /* (N x 3) ground wrenches */
  double *W;       /* (N x 3) inertial minus ground wrenches */

  /* composite-body sums (rr__mass_matrix): over links k >= t */
  double *Q;       /* (N) sum m_k |c_k - p_t|^2 */
  double *R;       /* (N x 2) sum m_k (c_k - p_t) */
  double *Ms;      /* (N) sum m_k */
  double *Js;      /* (N) sum J_k */

  /* the mass matrix and its Cholesky factor at the last factored theta */
  double *M;       /* (n x n) */
  double *L;       /* (n x n) lower triangle */

  /* tangent pass scratch */
  double *dphi, *dOm, *dal;   /* (N) */
  double *dW;                 /* (N x 3) */
  double *dF;                 /* (N x 3) */
  double *dcd;                /* (N x 2) */

  /* vectors of size n for the callers */
  double *v1, *v2, *v3, *v4;
  /* reference-path scratch: G^r, H^r of rr_influence (3 x n, 3 x n x n),
   * and G_k, H_k for the reference sums */
  double *G, *H, *Gk, *Hk;
  /* (3 x n) the gait reference theta_s and its two rates (rr_observe) */
  double *ref;

  char err[256];
};

/* kinematics.c */
rr_Status rr__kin_positions(const rr_Model *m, rr_Data *d, const double *theta);
void rr__kin_velocities(const rr_Model *m, rr_Data *d, const double *thetadot);
void rr__kin_accelerations(const rr_Model *m, rr_Data *d, const double *thetadot,
                           const double *thetaddot);
void rr__chain_transpose(const rr_Model *m, const rr_Data *d, const double *W, double *tau);
void rr__nominal_transpose(const rr_Data *d, double *tau);

/* inertia.c */
void rr__mass_matrix(const rr_Model *m, rr_Data *d, double *M);

void rr__mass_matrix_vrows(const rr_Model *m, rr_Data *d, double *Mv);

/* friction.c */
void rr__friction(const rr_Model *m, rr_Data *d);
void rr__friction_tangent(const rr_Model *m, const rr_Data *d, int k, const double dcd[2],
                          double dphi, double dOm, double dF[3]);

/* linalg.c: small dense kernels, row-major */
int rru_cholesky(int n, const double *A, double *L);
void rru_cholesky_solve(int n, const double *L, double *x);
int rru_solve3(const double A[9], const double b[3], double x[3]);
int rru_inv3(const double A[9], double Ainv[9]);

/* tangent.c */
void rr__id_tangent(const rr_Model *m, rr_Data *d, const double *dtheta,
                    const double *dthetadot, const double *dthetaddot, double *dtau);

/* dynamics.c */
rr_Status rr__nonfinite(rr_Data *d, const char *what, const double *x, int n);
rr_Status rr__id_base(const rr_Model *m, rr_Data *d, const double *theta,
                      const double *thetadot, const double *thetaddot);
void rr__id_tau(const rr_Model *m, rr_Data *d, double *tau);
rr_Status rr__factor_mass_matrix(const rr_Model *m, rr_Data *d);

#endif
