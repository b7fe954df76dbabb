/* shooting.h: the direct multiple-shooting transcription of a plan (internal).
 *
 * Variables z = [gait (ngp) | T (if free) | s_1 .. s_{S-1} (nx each)]:
 *   constant gait: (A, omega, beta, gamma);
 *   schedule:      (A, omega, beta, gamma) at nodes 0..S, then psi_1..psi_S
 *                  (the phase at each node; psi_0 is the problem's phase0).
 * The initial state s_0 = x0(gait) and the end state are not variables: with
 * S = 1 this is single shooting over the gait alone. With a compliant drive
 * the node joints are lifted (shooting_lift.c): their entries of s_i hold
 * the deviations q - theta_s(t_i) and q_dot - theta_s_dot(t_i) from the
 * gait's reference, so that a change of the gait does not drag the node
 * states along with it.
 * Constraints g(z), in this order:
 *   continuity   Phi_i(s_i, gait) - s_{i+1} = 0        i = 0..S-2
 *   terminal     the target's constrained pose components at the end state
 *   phase        psi_{i+1} - psi_i - h (omega_i + omega_{i+1}) / 2 = 0 (schedule)
 *   amplitude    A + gamma <= q_max, A - gamma <= q_max at every node
 *   joint limit  |q_j| <= q_max at the end state (compliant)
 *   torque       |tau_j| <= tau_max at nodes 1..S (compliant, when limited)
 *   node joints  |q_j| <= q_max at nodes 1..S-1 (compliant: theta_s + the
 *                lifted deviation)
 * Segment i integrates the local gait of its two nodes (a schedule) or the
 * constant gait from t_i = i T / S; its forward sensitivities give the
 * Jacobian blocks, and rows on the end state use the last segment's
 * sensitivities by the chain rule. Segments are independent and run on
 * several threads. */
#ifndef ROOTLESS_SHOOTING_H
#define ROOTLESS_SHOOTING_H

#include <signal.h>

#include "rootless/plan.h"

typedef struct rr_Shooting rr_Shooting;

/* Counters of the work done (accumulated over every evaluation). */
typedef struct rr_ShootingWork {
  double simulations;   /* horizon equivalents */
  long rhs_evaluations; /* RHS calls plus analytic tangent directions */
  long evaluations;     /* transcription evaluations (values or sensitivities) */
} rr_ShootingWork;

rr_Shooting *rr_shooting_create(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                int threads, char *err, size_t errlen);
void rr_shooting_destroy(rr_Shooting *sh);
void rr_shooting_set_interrupt(rr_Shooting *sh, const volatile sig_atomic_t *flag);
/* Integrator tolerances, and error control of the sensitivities and the
 * quadratures, from now on. */
rr_Status rr_shooting_set_accuracy(rr_Shooting *sh, double rtol, double atol, int errcon);

int rr_shooting_nvar(const rr_Shooting *sh);
int rr_shooting_ncon(const rr_Shooting *sh);
int rr_shooting_nnz(const rr_Shooting *sh);   /* constraint Jacobian nonzeros */
int rr_shooting_ngait(const rr_Shooting *sh); /* gait variables (and T) at the front of z */
/* 1 when the Jacobian is central differences of plain runs (plan.derivatives:
 * differences), whose last runs are at perturbed points: the constraints at z
 * are then a run of their own after it */
int rr_shooting_differences(const rr_Shooting *sh);

/* Variable and constraint bounds (+-1e19 for none). */
void rr_shooting_bounds(const rr_Shooting *sh, double *zl, double *zu, double *gl, double *gu);

/* An initial guess: gait from nnodes parameter vectors (1: the same at every
 * node) and horizon T, node states from one simulation of that gait. */
rr_Status rr_shooting_guess(rr_Shooting *sh, const rr_GaitParams *params, int nnodes, double T,
                            double *z);

/* Values at z: objective, constraints. Sensitivities are computed only for
 * the derivative functions. Each returns RR_OK or the integration failure
 * (message in rr_shooting_error). */
rr_Status rr_shooting_objective(rr_Shooting *sh, const double *z, double *f);
rr_Status rr_shooting_gradient(rr_Shooting *sh, const double *z, double *grad);
rr_Status rr_shooting_constraints(rr_Shooting *sh, const double *z, double *g);
void rr_shooting_jacobian_structure(rr_Shooting *sh, int *row, int *col);
rr_Status rr_shooting_jacobian(rr_Shooting *sh, const double *z, double *values);

/* The schedule z describes: nnodes = 1 or S + 1 entries of params, times and
 * phases (caller's storage, S + 1 each), and its horizon. */
void rr_shooting_decode(const rr_Shooting *sh, const double *z, rr_GaitParams *params,
                        double *times, double *phases, int *nnodes, double *T);

/* The terminal rows: the constrained pose components comp[0..n-1] (0 x,
 * 1 y, 2 phi_1, of the target point), component comp[a] in row first + a of
 * g; returns n. */
int rr_shooting_terminal(const rr_Shooting *sh, int *first, int comp[3]);
/* Move the target of the constrained components to pose (free ones are
 * ignored): the terminal rows' bounds from now on. */
void rr_shooting_set_target(rr_Shooting *sh, const double pose[3]);

/* Condensing (shooting_condense.c), for a Newton method on the constraints
 * that keeps the node states as variables without paying their
 * sensitivities: the continuity rows' linearization, solved forward from
 * node to node, gives every node state's step as an affine function of the
 * gait variables' step,
 *   d s_i = a_i + M_i d gait,  a_{i+1} = c_i + A_i a_i,  M_{i+1} = A_i M_i + B_i
 * (c_i the continuity residual, A_i and B_i segment i's end sensitivities to
 * its start state and to the gait; M_0 = d x0 / d gait, a_0 = 0), which
 * ngait + 1 directional sensitivities per segment carry (single shooting
 * takes ngait, the sparse Jacobian nx + the local gait's); every other row is
 * then linear in d gait alone. 1 with multiple shooting, a fixed horizon and
 * sensitivities, where that is fewer directions than the sparse Jacobian's
 * (a constant gait; not a schedule of many segments, whose later segments
 * carry every earlier node's); 0 otherwise. */
int rr_shooting_condensable(const rr_Shooting *sh);
/* At z: the constraints g (ncon), and every row's condensed linearization,
 * row r at the step of d gait ~ gc[r] + Jc[r] . d gait (Jc: ncon x ngait,
 * row-major; the continuity rows, eliminated, hold 0). One pass over the
 * segments in turn, on one thread. RR_OK, the integration failure
 * (rr_shooting_error), or RR_ERR_INPUT when sh is not condensable. */
rr_Status rr_shooting_condensed(rr_Shooting *sh, const double *z, double *g, double *gc,
                                double *Jc);
/* The step in absolute variables as an affine function of d gait, from the
 * last rr_shooting_condensed (which must have succeeded): dz = a + M d gait,
 * a (nvar) and M (nvar x ngait, row-major); the gait's rows 0 and I, each
 * node state's a_i and M_i. */
void rr_shooting_condensed_nodes(const rr_Shooting *sh, double *a, double *M);
/* z in absolute variables (the node joints not lifted), and back (za and z
 * may be the same array). */
void rr_shooting_to_abs(rr_Shooting *sh, const double *z, double *za);
void rr_shooting_from_abs(rr_Shooting *sh, const double *za, double *z);

void rr_shooting_work(const rr_Shooting *sh, rr_ShootingWork *w);
const char *rr_shooting_error(const rr_Shooting *sh);

#endif
