/* rootless/gait.h: the serpenoid joint reference (MODEL.md section 7).
 *
 *   theta_s,j(t) = A(t) sin(psi(t) + (j-1) beta(t)) + gamma(t),  psi_dot = omega(t)
 *
 * A gait is either constant (one parameter vector) or a schedule: parameter
 * vectors at node times t_0 < t_1 < ... < t_S, blended between neighbouring
 * nodes by the smoothstep s(u) = 3u^2 - 2u^3. The parameters are then C1 in
 * time, the phase psi is their exact integral, and theta_s, theta_s_dot are
 * continuous (theta_s_ddot is bounded), so the reference never jumps. Before
 * t_0 and after t_S the end parameters hold. */
#ifndef ROOTLESS_GAIT_H
#define ROOTLESS_GAIT_H

#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The four serpenoid parameters, in this order wherever they form a vector. */
typedef struct rr_GaitParams {
  double amplitude; /* A (rad) */
  double frequency; /* omega (rad/s) */
  double phase_lag; /* beta (rad) */
  double offset;    /* gamma (rad) */
} rr_GaitParams;

#define RR_GAIT_NPARAMS 4

typedef struct rr_Gait {
  int nnodes;                  /* 1: constant gait; >= 2: schedule */
  const double *times;         /* (nnodes) node times (s), increasing; ignored when nnodes == 1 */
  const rr_GaitParams *params; /* (nnodes) parameter vector at each node */
  double phase0;               /* psi(t_0) (rad); for a constant gait psi(0) */
  const double *node_phase;    /* (nnodes) psi at each node; NULL: computed on the fly */
  int phase_param;             /* nonzero: phase0 is a parameter too (see rr_gait_reference_dp) */
} rr_Gait;

/* The paper's gait: A = pi/6, omega = pi, beta = 2 pi/3, gamma = 0, psi_0 = pi/3. */
rr_GaitParams rr_default_gait_params(void);
double rr_default_gait_phase0(void);

/* A constant gait over the given parameters (the struct points at *p). */
rr_Gait rr_gait_constant(const rr_GaitParams *p, double phase0);

/* Validate a gait: node count, increasing times, finite values. */
rr_Status rr_gait_check(const rr_Gait *g, char *err, int errlen);

/* Fill phase (nnodes) with psi at every node, for rr_Gait.node_phase. */
void rr_gait_node_phases(const rr_Gait *g, double *phase);

/* Reference angles, rates and accelerations of the first njoints joints at
 * time t. Any output may be NULL. th, thd, thdd: (njoints). */
void rr_gait_reference(const rr_Gait *g, double t, int njoints,
                       double *th, double *thd, double *thdd);

/* Derivatives of the reference with respect to the gait's parameters.
 * For a constant gait the parameters are (A, omega, beta, gamma); for a
 * schedule, the 4 parameters of every node in order, 4 * nnodes in all; with
 * phase_param set, phase0 is one more, the last. Outputs are row-major
 * (njoints x nparams); any may be NULL. Only the columns in [*first, *first
 * + *count) (if not NULL) can be nonzero at time t. With node_phase given,
 * the node phases are taken as they are (not as integrals of omega), so
 * the derivatives see only the current segment's omega. */
void rr_gait_reference_dp(const rr_Gait *g, double t, int njoints,
                          double *dth, double *dthd, double *dthdd,
                          int *first, int *count);

/* Number of parameters rr_gait_reference_dp differentiates by. */
int rr_gait_nparams(const rr_Gait *g);

#ifdef __cplusplus
}
#endif
#endif
