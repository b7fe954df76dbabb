/* bench_rootless.h: the rootless side of the benchmark: robots of any size,
 * one right-hand side, and whole runs of a problem. */
#ifndef ROOTLESS_BENCH_ROOTLESS_H
#define ROOTLESS_BENCH_ROOTLESS_H

#include "rootless/dynamics.h"
#include "rootless/gait.h"
#include "rootless/problem.h"
#include "rootless/sim.h"

/* The paper-8r robot (l 0.1 m, m 0.1 kg, J 0.1 kg m^2, K 1e4, D 0, viscous
 * c_t 0.1, c_n 1.0) with N links on the given nominal mechanism. */
rr_Model *br_robot(int N, rr_NominalType nominal);

/* One right-hand side as the integrator calls it: the gait reference at t,
 * then rr_forward_dynamics at (theta, theta_dot). A bu_Fn over this. */
typedef struct br_Rhs {
  const rr_Model *model;
  rr_Data *data;
  const rr_Gait *gait;
  double t;
  double *theta, *thetadot, *thetaddot; /* (n) */
  double *ref, *refd;                   /* (N-1) */
  rr_Status status;
} br_Rhs;

/* A state with the head at (1, 0.5, 0.3) and joint angles and rates drawn
 * from seed, the same physical state for either nominal mechanism; the PPR
 * coordinates (MuJoCo's qpos, qvel) in ppr, pprd if not NULL. */
rr_Status br_rhs_init(br_Rhs *r, const rr_Model *model, const rr_Gait *gait, unsigned seed,
                      double *ppr, double *pprd);
void br_rhs_free(br_Rhs *r);
void br_rhs_call(void *rhs);
/* The pieces of the right-hand side, for the breakdown: the gait reference,
 * then those of rr_forward_dynamics: kinematics and
 * wrenches (inverse dynamics at theta_ddot = 0), M, its Cholesky factor and
 * the two triangular solves. bu_Fn over a br_Rhs. */
void br_piece_gait(void *rhs);
void br_piece_id(void *rhs);
void br_piece_mass(void *rhs);
void br_piece_cholesky(void *rhs);
void br_piece_solve(void *rhs);
/* One column of the analytic Jacobian (tangent of inverse dynamics along a
 * unit direction, then M^-1), as in the Newton matrix. */
void br_piece_tangent(void *rhs);

/* head accelerations (x_h_ddot, y_h_ddot, phi_1_ddot) of theta_ddot, for
 * comparing either mechanism with MuJoCo's PPR qacc */
void br_head_accel(const br_Rhs *r, double acc[3]);

/* One whole run of a problem from its initial state to its duration. */
typedef struct br_Run {
  rr_Status status;
  double wall;        /* s, reset and integration (not model or handle creation) */
  double pose[3];     /* final head pose */
  rr_SimStats stats;
  char err[512];
} br_Run;

/* The problem's run with the method and tolerances given, in one advance to
 * the duration, reps times on one handle; wall is the median. */
void br_run(const rr_Problem *p, rr_Method method, double rtol, double atol, int reps,
            br_Run *out);

/* The initial state of the problem in PPR coordinates (N+2 each), as MuJoCo
 * starts from it. */
rr_Status br_initial_ppr(const rr_Problem *p, double *qpos, double *qvel);

#endif
