/* rootless/sim.h: time integration of the model with SUNDIALS CVODES.
 *
 * An rr_Sim is an opaque integrator handle: create it with a model and
 * options, reset it with an initial state and a gait, then advance it to
 * output times. It owns its CVODES memory and reuses it across resets
 * (CVodeReInit), so one handle serves every shooting segment of a plan.
 *
 * State vector y (rr_model_nstates entries):
 *   compliant:  (theta (N+2), theta_dot (N+2))
 *   prescribed: (theta_v (3), theta_v_dot (3)); q = theta_s(t) is not a state.
 *
 * Optional forward sensitivities: ns directions, each an initial state
 * perturbation s_i(t0) and a gait-parameter direction dp_i; CVODES integrates
 * s_i_dot = (df/dy) s_i + (df/dp) dp_i with an analytic right-hand side. */
#ifndef ROOTLESS_SIM_H
#define ROOTLESS_SIM_H

#include <signal.h>
#include <stddef.h>

#include "rootless/dynamics.h"
#include "rootless/gait.h"
#include "rootless/model.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rr_Method {
  RR_METHOD_BDF = 0,  /* CV_BDF, for stiff joints */
  RR_METHOD_ADAMS = 1 /* CV_ADAMS, for undamped oscillatory joints */
} rr_Method;

typedef enum rr_LinearSolver {
  RR_LINSOL_STRUCTURED = 0, /* Newton systems reduced to (N+2) square (second-order structure) */
  RR_LINSOL_DENSE = 1       /* SUNDIALS' dense LU on the full 2(N+2) system */
} rr_LinearSolver;

typedef struct rr_SimOptions {
  double duration;     /* simulated time (s) */
  double output_step;  /* sampling interval of outputs (s) */
  double rtol;         /* CVODES relative tolerance */
  double atol;         /* CVODES absolute tolerance */
  rr_Method method;
  rr_LinearSolver linear_solver;
  long max_steps;      /* internal steps allowed between two outputs */
  double max_step;     /* largest step (s); 0: no limit */
} rr_SimOptions;

/* The integrator tolerances accepted, here and in problem files (the
 * planner's plan.rtol / plan.atol and plan.verify_* too). Below the floors
 * the error test asks for less than round-off; above the ceilings the
 * integration of paper-8r stops being a trajectory of the model (at rtol 1e-1
 * its head ends 580 m away instead of 0.22 m; at atol 1e-2 it travels 20 %
 * short; at the ceilings it ends within 5 mm of the tight run). */
#define RR_RTOL_MIN 1e-15
#define RR_RTOL_MAX 1e-2
#define RR_ATOL_MIN 1e-16
#define RR_ATOL_MAX 1e-3

/* duration 10 s, output_step 0.01 s, rtol 1e-8, atol 1e-10, BDF, structured,
 * max_steps 100000, max_step 0. */
rr_SimOptions rr_default_sim_options(void);
/* RR_OK, or RR_ERR_INPUT with a message naming the key in err (at most errlen
 * bytes; err may be NULL). */
rr_Status rr_sim_options_check(const rr_SimOptions *o, char *err, size_t errlen);

/* Counts since the last reset (CVodeReInit starts CVODES' counters afresh). */
typedef struct rr_SimStats {
  long steps;        /* internal steps */
  long rhs_evals;    /* right-hand-side evaluations, the Jacobian's included */
  long jac_evals;    /* Jacobian evaluations */
  long lin_setups;   /* Newton matrix factorizations */
  long nonlin_iters; /* Newton iterations */
  long err_fails;    /* local error test failures */
  long sens_rhs_evals;/* calls of the sensitivity right-hand side (each covers every direction) */
  long tangent_evals; /* analytic tangent directions evaluated (Jacobian columns, sensitivities) */
  double last_step;  /* last step size (s) */
} rr_SimStats;

/* Integrated quadratures, in this order (see rr_sim_quadratures). */
enum {
  RR_QUAD_EFFORT = 0,       /* integral of sum_j tau_j^2 (N^2 m^2 s) */
  RR_QUAD_ENERGY = 1,       /* integral of sum_j max(tau_j q_dot_j, 0), smoothed (J);
                               see rr_sim_set_energy_smoothing */
  RR_QUAD_DRIVE_WORK = 2,   /* integral of tau_e . theta_dot (J) */
  RR_QUAD_FRICTION_WORK = 3,/* integral of tau_f . theta_dot (J), <= 0 */
  RR_NQUAD = 4
};

typedef struct rr_Sim rr_Sim;

/* Make an integrator for the model. Returns NULL on failure with a message in
 * err (at most errlen bytes; err may be NULL). The model must outlive the handle. */
rr_Sim *rr_sim_create(const rr_Model *model, const rr_SimOptions *opt,
                      char *err, size_t errlen);
void rr_sim_destroy(rr_Sim *sim);

/* Replace tolerances (takes effect at the next reset). */
rr_Status rr_sim_set_tolerances(rr_Sim *sim, double rtol, double atol);

/* Start (or restart) at time t0 from state y0 (nstates) under gait g. The gait
 * and the arrays it points at must stay valid until the next reset. */
rr_Status rr_sim_reset(rr_Sim *sim, double t0, const double *y0, const rr_Gait *g);

/* Integrate to tout (> current time) and copy the state to y (nstates).
 * On failure the message names the time reached and CVODES' return flag. */
rr_Status rr_sim_advance(rr_Sim *sim, double tout, double *y);

/* Enable forward sensitivities before a reset: ns directions; S0 holds the
 * initial perturbations (ns x nstates, row-major); dp the gait-parameter
 * direction of each (ns x np, row-major, np = rr_gait_nparams of the gait
 * given at reset; NULL: no parameter part). errcon: include sensitivities in
 * the local error test. Call with ns = 0 to disable. The arrays are copied. */
rr_Status rr_sim_set_sensitivities(rr_Sim *sim, int ns, const double *S0,
                                   const double *dp, int np, int errcon);

/* The sensitivities at the current time: S (ns x nstates, row-major). */
rr_Status rr_sim_get_sensitivities(rr_Sim *sim, double *S);

/* Quadratures since the last reset (RR_NQUAD), and, when sensitivities are
 * on, their derivatives along every direction (ns x RR_NQUAD, row-major; may
 * be NULL). */
rr_Status rr_sim_quadratures(rr_Sim *sim, double *q, double *dq);

/* Integrate the quadratures (and, with sensitivities, their derivatives):
 * on (1, the default) or off (0), from the next reset. Off, a run spends
 * nothing on them and rr_sim_quadratures fails with RR_ERR_INPUT. */
void rr_sim_set_quadratures(rr_Sim *sim, int on);

/* Include the quadratures in the local error test (default off; takes
 * effect at the next reset). */
void rr_sim_set_quadrature_errcon(rr_Sim *sim, int errcon);

/* The width e (W) of the smoothed max(P, 0) = (P + sqrt(P^2 + e^2)) / 2 in
 * RR_QUAD_ENERGY; default 1e-2 W. Smaller is closer to the true positive
 * work but less smooth for an optimizer. */
rr_Status rr_sim_set_energy_smoothing(rr_Sim *sim, double eps);

/* Watch a flag (set by a signal handler): once it is nonzero the next
 * right-hand side stops the integration with RR_ERR_INTERRUPTED. */
void rr_sim_set_interrupt(rr_Sim *sim, const volatile sig_atomic_t *flag);

/* The right-hand side y_dot = f(t, y) under gait g (nstates each), outside
 * any integration. */
rr_Status rr_sim_rhs(rr_Sim *sim, const rr_Gait *g, double t, const double *y, double *ydot);

double rr_sim_time(const rr_Sim *sim);
void rr_sim_stats(const rr_Sim *sim, rr_SimStats *stats);
/* The last error message with context; "" when none. */
const char *rr_sim_error(const rr_Sim *sim);

/* --- initial states ----------------------------------------------------- */

typedef enum rr_NominalRates {
  RR_RATES_ZERO = 0,         /* theta_v_dot = 0 */
  RR_RATES_MOMENTUM_FREE = 1 /* theta_v_dot such that linear and angular momentum vanish */
} rr_NominalRates;

/* The initial state at time t0 for a head pose (x, y, phi): joints on the
 * reference theta_s(t0) with rates theta_s_dot(t0), nominal rates as asked.
 * y: (nstates). */
rr_Status rr_initial_state(const rr_Model *model, const rr_Gait *g, double t0,
                           const double head[3], rr_NominalRates rates,
                           double *y, char *err, size_t errlen);
/* The same in the caller's workspace d (rr_data_create of the model):
 * no allocation, for callers that make initial states often. */
rr_Status rr_initial_state_data(const rr_Model *model, rr_Data *d, const rr_Gait *g, double t0,
                                const double head[3], rr_NominalRates rates, double *y,
                                char *err, size_t errlen);

/* The coordinates theta (N+2) that state y (nstates) stands for at time t
 * under gait g: the compliant state's own joints, or the prescribed drive's
 * reference theta_s(t). */
void rr_state_coordinates(const rr_Model *model, const rr_Gait *g, double t, const double *y,
                          double *theta);

#ifdef __cplusplus
}
#endif
#endif
