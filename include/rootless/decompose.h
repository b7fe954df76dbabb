/* rootless/decompose.h: the position-orientation constraint (MODEL.md
 * section 5, paper Eq. 6-11).
 *
 * At a state, splits Eq. 1 into the nominal rows v (3) and the actual rows a
 * (N-1):
 *   M_vv theta_v_ddot + M_va theta_a_ddot + c_v - tau_vf = 0          (Eq. 7)
 *   M_av theta_v_ddot + M_aa theta_a_ddot + c_a - tau_af = tau_a      (Eq. 8)
 * and eliminates theta_a_ddot with the Schur complement
 * S = M_vv - M_va M_aa^-1 M_av:
 *   general:  theta_v_ddot = S^-1 [M_va M_aa^-1 (c_a - tau_af - tau_a) - c_v + tau_vf]
 *   Eq. 11:   theta_v_ddot = M_cr (theta_s - theta_a) + theta_dot^T C_VA theta_dot,
 *             M_cr = -S^-1 M_va M_aa^-1 K_a                          (Eq. 10)
 *             theta_dot^T C_VA theta_dot = S^-1 (M_va M_aa^-1 c_a - c_v)
 * Eq. 11 holds exactly only with tau_f = 0 and D = 0 (the paper's setting).
 *
 * A prescribed drive is the limit K -> infinity with theta_a = theta_s: M_cr
 * grows without bound while theta_s - theta_a is zero, so Eq. 10-11's spring
 * form does not apply (M_cr and eq11_paper are left zero, spring_form 0). The
 * general form still holds with tau_a the holding torques, and the constraint
 * becomes Eq. 7 with the joints on the reference (MODEL.md section 6):
 *   prescribed: theta_v_ddot = M_vv^-1 (tau_vf - c_v - M_va theta_s_ddot). */
#ifndef ROOTLESS_DECOMPOSE_H
#define ROOTLESS_DECOMPOSE_H

#include "rootless/dynamics.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rr_Decomposition {
  int nj;            /* N - 1 */
  double Mvv[9];     /* (3 x 3) */
  double *Mva;       /* (3 x nj) */
  double *Mav;       /* (nj x 3) */
  double *Maa;       /* (nj x nj) */
  double cv[3], *ca; /* Coriolis/centrifugal, (3) and (nj) */
  double tau_vf[3], *tau_af; /* ground forces, (3) and (nj) */
  double *tau_a;     /* joint torques (nj): the drive's, or the prescribed holding torques */
  double S[9];       /* Schur complement (3 x 3) */
  double *Mcr;       /* Eq. 10 (3 x nj); zero for the prescribed drive (undefined there) */
  double cva[3];     /* theta_dot^T C_VA theta_dot (3) */
  double eq11_general[3]; /* theta_v_ddot from the general form */
  double eq11_paper[3];   /* theta_v_ddot from Eq. 11 as printed (tau_f, D neglected);
                           * zero for the prescribed drive (undefined there) */
  double thetaddot_v[3];  /* theta_v_ddot from the full forward dynamics */
  double eq7_residual[3]; /* Eq. 7 evaluated with the forward dynamics' accelerations */
  int paper_applies; /* 1 when tau_f = 0 and D = 0, so Eq. 11 must match exactly */
  int spring_form;   /* 1: compliant drive, M_cr and eq11_paper defined; 0: prescribed */
  double prescribed_v[3]; /* prescribed drive: M_vv^-1 (tau_vf - c_v - M_va theta_s_ddot),
                           * exact with any friction; zero for the compliant drive */
  double *work;      /* scratch, owned */
} rr_Decomposition;

/* Storage for a model's decomposition; NULL when out of memory. */
rr_Decomposition *rr_decomposition_create(const rr_Model *m);
void rr_decomposition_destroy(rr_Decomposition *dec);

/* Decompose at a state. Compliant: theta, thetadot (n) are the full state.
 * Prescribed: theta_v, thetadot_v are the first 3 entries and the joints are
 * taken from the reference ref, refd, refdd (nj each; refdd is used by the
 * prescribed drive only). */
rr_Status rr_decompose(const rr_Model *m, rr_Data *d, const double *theta,
                       const double *thetadot, const double *ref, const double *refd,
                       const double *refdd, rr_Decomposition *dec);

#ifdef __cplusplus
}
#endif
#endif
