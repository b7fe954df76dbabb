/* rootless/plan.h: gait planning to a target head pose.
 *
 * Direct multiple shooting (Bock and Plitt) over serpenoid gait parameters:
 * the horizon [0, T] is split into S segments; the decision variables are the
 * gait parameters (one vector, or one per node for a schedule) and the state
 * at every node after the first (the first is the initial state, with the
 * joints on the reference, so it depends on the gait). Constraints: continuity
 * between segments, the terminal pose on the target (or within a box of the
 * tolerance), joint limits at the nodes and |A| + |gamma| <= q_max, an
 * optional torque limit. Derivatives come from CVODES forward sensitivities;
 * the NLP is solved by Ipopt (a limited-memory Hessian) or, for comparison, by
 * an NLopt algorithm on the single-shooting terminal error. For targets a
 * body length or more away Ipopt starts from the robot's gait-cycle map
 * (plan.guess; a target beyond the map's reach ends not_reached without a
 * solve). Every result is verified by one tight single-shooting simulation
 * of the returned gait. */
#ifndef ROOTLESS_PLAN_H
#define ROOTLESS_PLAN_H

#include "rootless/gait.h"
#include "rootless/model.h"
#include "rootless/replay.h"
#include "rootless/sim.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rr_PlanMode {
  RR_PLAN_CONSTANT = 0, /* one parameter vector for the whole horizon */
  RR_PLAN_SCHEDULE = 1  /* a vector at each of the S+1 nodes, smoothly blended */
} rr_PlanMode;

typedef enum rr_Objective {
  RR_OBJECTIVE_EFFORT = 0, /* integral of sum tau_j^2 */
  RR_OBJECTIVE_ENERGY = 1, /* integral of positive mechanical power, smoothed */
  RR_OBJECTIVE_TIME = 2,   /* the horizon T itself, free within plan.horizon_bounds */
  RR_OBJECTIVE_NONE = 3    /* feasibility only */
} rr_Objective;

typedef enum rr_TargetPoint {
  RR_TARGET_HEAD = 0, /* the head tip (x_h, y_h) and heading phi_1 */
  RR_TARGET_COM = 1   /* the centre of mass, and the head's heading phi_1 */
} rr_TargetPoint;

typedef enum rr_Terminal {
  RR_TERMINAL_EQUALITY = 0, /* the terminal pose equals the target */
  RR_TERMINAL_BOX = 1       /* each component within the tolerance of the target */
} rr_Terminal;

typedef struct rr_Target {
  double pose[3];          /* x, y (m), phi (rad); NaN marks a free component */
  rr_TargetPoint point;
  double tol_position;     /* (m): distance of the reached point from the target */
  double tol_heading;      /* (rad) */
} rr_Target;

/* One solver option from a free-form problem-file mapping (plan.ipopt). */
typedef enum rr_OptionType { RR_OPT_NUMBER = 0, RR_OPT_INTEGER = 1, RR_OPT_STRING = 2 } rr_OptionType;
typedef struct rr_SolverOption {
  char name[64];
  rr_OptionType type;
  double number;
  long integer;
  char string[64];
} rr_SolverOption;
typedef struct rr_SolverOptions {
  int n;
  rr_SolverOption *items; /* (n), owned by whoever filled it */
} rr_SolverOptions;

typedef struct rr_NloptOptions {
  long maxeval;       /* objective evaluations */
  double xtol_rel;
  double ftol_abs;
  double maxtime;     /* s; 0: none */
  double weight_heading; /* (m/rad)^2: weight of the heading error against position */
  double weight_objective; /* weight of the plan objective in the NLopt cost */
  int seed;           /* for the global algorithms */
} rr_NloptOptions;

typedef enum rr_Derivatives {
  RR_DERIVATIVES_SENSITIVITIES = 0, /* CVODES forward sensitivities (exact to integration) */
  RR_DERIVATIVES_DIFFERENCES = 1    /* central differences of plain runs: a baseline */
} rr_Derivatives;

/* Where Ipopt starts from (plan.guess; src/plan_guess.h). */
typedef enum rr_PlanGuess {
  RR_GUESS_AUTO = 0,   /* the map when the target is a body length or more away, else problem */
  RR_GUESS_MAP = 1,    /* the gait-cycle map's best gaits, simulated, and the problem's gait */
  RR_GUESS_PROBLEM = 2 /* the problem's gait, then a spread over plan.bounds */
} rr_PlanGuess;

/* plan.polish: how a reached gait is minimized further (reach first) */
typedef enum rr_PlanPolish {
  RR_POLISH_DESCENT = 0, /* along the constraints, every iterate on them and each lower */
  RR_POLISH_IPOPT = 1    /* Ipopt warm-started from the reached gait */
} rr_PlanPolish;

/* plan.segments: auto, chosen by rr_plan_auto_segments */
#define RR_PLAN_SEGMENTS_AUTO 0

typedef struct rr_PlanOptions {
  double horizon;          /* T (s) */
  double horizon_bounds[2];/* [T_min, T_max] (s) with RR_OBJECTIVE_TIME */
  int segments;            /* S >= 1 (1 is single shooting), or RR_PLAN_SEGMENTS_AUTO */
  int nodes;               /* schedule nodes with one segment (>= 2); else S + 1 (0) */
  rr_PlanMode mode;
  rr_Objective objective;
  rr_Terminal terminal;
  rr_PlanGuess guess;
  double bounds[4][2];     /* [lo, hi] of (A, omega, beta, gamma) */
  double joint_limit;      /* q_max (rad) */
  double torque_limit;     /* |tau_j| at the nodes (N m), checked between them by the
                              verification (RR_PLAN_TORQUE_SLACK); 0: none */
  int starts;              /* deterministic initial guesses, the best verified kept */
  int derivative_check;    /* compare the constraint Jacobian with central differences */
  double rtol, atol;       /* integrator tolerances while iterating */
  double verify_rtol, verify_atol; /* for the verification run */
  int sens_errcon;         /* sensitivities in CVODES' error test while iterating */
  int newton;         /* a warm start is first corrected by Gauss-Newton steps on the
                              constraints and returned when that verifies (no objective
                              minimized); else (or 0) Ipopt solves from it in full */
  rr_Derivatives derivatives;
  double energy_smoothing; /* width of the smoothed max(P, 0) in the energy objective (W) */
  int threads;             /* segment integrations in parallel; 0: one per core */
  char solver[32];         /* "ipopt", or "nlopt:ALG" */
  rr_SolverOptions ipopt;  /* passed to Ipopt as given (a real option as RR_OPT_NUMBER:
                            * an RR_OPT_INTEGER value is tried as an integer first, and
                            * Ipopt prints its refusal on the standard output; the
                            * problem loader stores such values as numbers) */
  rr_NloptOptions nlopt;
  rr_PlanPolish polish;    /* how a reached gait is minimized after a reach first */
} rr_PlanOptions;

/* Defaults (documented in README.md): T = 10 s, S auto, guess auto, constant gait,
 * effort, equality terminal, A in [0, 1] rad, omega in [0.5, 12] rad/s,
 * beta in [-pi, pi], gamma in [-0.5, 0.5] rad, q_max 1.2 rad, no torque
 * limit, 1 start, rtol 1e-7 / atol 1e-9 while iterating, verification at
 * 1e-10 / 1e-12, energy smoothing 1e-2 W, Ipopt. */
rr_PlanOptions rr_default_plan_options(void);
/* What plan.segments auto resolves to: a gait is planned by single shooting
 * (1 segment) up to a horizon of RR_PLAN_AUTO_SINGLE_HORIZON s (the upper
 * horizon bound with the time objective); beyond it a constant gait gets
 * segments of at most that length, a schedule RR_PLAN_AUTO_SCHEDULE_SEGMENTS;
 * a plan with a torque limit (checked at the segment boundaries) gets
 * RR_PLAN_AUTO_SCHEDULE_SEGMENTS at any horizon. A schedule in one segment
 * whose plan.nodes is 0 gets RR_PLAN_AUTO_SCHEDULE_NODES nodes (the nodes
 * its RR_PLAN_AUTO_SCHEDULE_SEGMENTS segments had when auto gave those).
 * Measured on problems/far and problems/bench (results/BENCHMARKS.md, "Far
 * targets" and "Schedules in one segment"). */
#define RR_PLAN_AUTO_SINGLE_HORIZON 30.0
#define RR_PLAN_AUTO_SCHEDULE_SEGMENTS 10
#define RR_PLAN_AUTO_SCHEDULE_NODES 11
int rr_plan_auto_segments(const rr_PlanOptions *o);
/* o with plan.segments auto (and, where it applies, plan.nodes 0) resolved
 * as rr_plan resolves them: what every layer below it sees */
rr_PlanOptions rr_plan_resolved(const rr_PlanOptions *o);
/* the gait nodes a plan with options o has: 1 for a constant gait, a
 * schedule's nodes (plan.nodes in one segment, else segments + 1) */
int rr_plan_nodes(const rr_PlanOptions *o);
rr_Target rr_default_target(void); /* all components free, head, 1e-3 m, 1e-2 rad */
/* Check options, and the target unless t is NULL. */
rr_Status rr_plan_options_check(const rr_PlanOptions *o, const rr_Target *t, char *err,
                                size_t errlen);

/* The torque limit is a constraint at the shooting nodes only. The
 * verification samples |tau_j| over the whole verified trajectory (at
 * RR_PLAN_TORQUE_SAMPLES evenly spaced times or every RR_PLAN_TORQUE_STEP s,
 * whichever is finer) and a plan whose peak exceeds plan.torque_limit by more
 * than this relative slack is not reached, whatever its pose. */
#define RR_PLAN_TORQUE_SLACK 1e-3
#define RR_PLAN_TORQUE_SAMPLES 2000
#define RR_PLAN_TORQUE_STEP 0.005

typedef enum rr_PlanStatus {
  RR_PLAN_REACHED = 0,     /* verified pose within the tolerance */
  RR_PLAN_NOT_REACHED = 1, /* the solver stopped; the verified pose misses the target,
                              or the torque limit is exceeded between the nodes */
  RR_PLAN_INFEASIBLE = 2,  /* Ipopt stopped at a point of local infeasibility (a local
                              verdict, not a proof), and the verified pose misses */
  RR_PLAN_FAILED = 3       /* a numerical failure stopped the plan */
} rr_PlanStatus;
const char *rr_plan_status_str(rr_PlanStatus s); /* "reached", "not_reached", ... */

/* One entry of a plan's solver history: an iterate of one start.
 * Ipopt: every iteration (its intermediate callback: the objective and
 * inf_pr, the max-norm constraint violation, scaled, as rr_PlanProgress). A Gauss-Newton landing
 * (plan.newton): one entry, its step count, the verified objective and the
 * violation it left. NLopt: every improvement of the best cost (the
 * evaluation number, the cost f of solve_nlopt.c, the larger pose error in
 * m or rad), and a last entry at the final evaluation count. Reach first
 * (plan.guess map): the reach solve is phase 0, the minimizing one phase 1,
 * its iterations numbered on from the reach solve's last (so the last entry
 * of a start is its `iterations`). Iterates with a non-finite value are
 * left out. */
typedef struct rr_PlanIterate {
  int start;            /* the start (0-based), as rr_PlanResult.start */
  int phase;            /* 0, or 1 for reach first's minimizing solve */
  int iteration;
  double objective;
  double infeasibility;
} rr_PlanIterate;
/* At most this many entries per solve (a reach-first start has two solves):
 * past it every other entry is dropped and only every 2nd, 4th, ...
 * iterate kept from then on, so a long solve keeps its whole course at a
 * coarser step; its last iterate is always kept. */
#define RR_PLAN_HISTORY_MAX 500

/* What a plan found. Arrays are owned by the result. */
typedef struct rr_PlanResult {
  rr_PlanStatus status;
  char solver[32];          /* "ipopt", "nlopt:cobyla", ... */
  int solver_code;          /* the solver's own return code */
  char solver_status[64];   /* and its name (Solve_Succeeded, XTOL_REACHED, ...) */
  char message[512];        /* why, in a sentence */
  rr_PlanMode mode;
  int nnodes;               /* 1 (constant) or S + 1 */
  rr_GaitParams *params;    /* (nnodes) */
  double *times;            /* (nnodes) node times (s) */
  double *phases;           /* (nnodes) psi at each node (rad) */
  double phase0;
  double horizon;           /* T (s) */
  /* reached, head, com, err_* and objective: the verification run's, and
   * meaningless when status is RR_PLAN_FAILED (no verification run ended;
   * the CLI and the result JSON then give none of them) */
  double reached[3];        /* the verified terminal x, y (of the target point), phi */
  double head[3];           /* the verified terminal head pose */
  double com[2];            /* the verified terminal centre of mass */
  double err_position;      /* (m), free components excluded */
  double err_heading;       /* (rad), wrapped to [0, pi]; 0 when free */
  double objective;         /* the verified objective value */
  double solver_objective;  /* the objective the solver reported */
  int iterations;
  double simulations;       /* forward-model integrations in horizon equivalents */
  long rhs_evaluations;     /* every RHS evaluation, sensitivity and Jacobian directions included */
  double wall_time;         /* s */
  int start;                /* which initial guess gave this result (0-based) */
  int starts;               /* how many were run */
  double jacobian_check;    /* largest relative Jacobian error (derivative_check), else -1 */
  double peak_torque;       /* the largest |tau_j| over the verified trajectory (N m) */
  double peak_torque_time;  /* when (s) */
  int peak_torque_joint;    /* and at which joint (1-based; 0 when there is none) */
  int segments;             /* the shooting segments used (plan.segments auto resolved) */
  char guess[16];           /* where the winning start began: "map", "library", "problem",
                               "spread", "warm" */
  rr_GaitParams guess_gait; /* and its gait (the first node's for a warm schedule) */
  int nhistory;
  rr_PlanIterate *history;  /* (nhistory) every start's iterates that ran, start by start
                               in the order they ran, each in iteration order */
  char map[16];             /* the gait-cycle map the guesses came from: "grid" (built
                               on the fly), "library" (rr_PlanProblem.map_motions), or ""
                               when none was needed */
  double map_simulations;   /* horizon equivalents spent on it (in simulations too) */
  char map_note[256];       /* why given map motions were not used, else "" */
} rr_PlanResult;

void rr_plan_result_free(rr_PlanResult *r); /* frees the arrays, not r */

/* Progress reports while a solver works; return nonzero to stop. */
typedef struct rr_PlanProgress {
  int start, starts;        /* which initial guess, of how many at most (plan.starts, or the
                               gait-cycle map's guesses where the plan may try more) */
  int iteration;
  double objective;
  double infeasibility;     /* constraint violation (max norm, scaled) */
  double elapsed;           /* s */
} rr_PlanProgress;
typedef int (*rr_PlanCallback)(const rr_PlanProgress *p, void *user);

/* One constant gait's steady motion per gait cycle in the body frame
 * (centre of mass, mean link angle), measured after `transient` cycles
 * from rest: a motion library entry (rootless/library.h). Given to the
 * planner (rr_PlanProblem.map_motions), these are the gait-cycle map's
 * samples in place of the short runs it would simulate (docs/planning.md). */
typedef struct rr_MapMotion {
  rr_GaitParams gait;
  double motion[3];         /* forward, lateral (m), turn (rad) per cycle */
  double transient;         /* gait cycles run before it was measured */
} rr_MapMotion;

/* A planning problem: everything rr_plan needs besides the options. */
typedef struct rr_PlanProblem {
  const rr_Model *model;
  rr_GaitParams gait;       /* the initial guess (and the constant gait of a warm start) */
  double phase0;            /* psi(0) (rad), not optimized */
  double head[3];           /* initial head pose */
  rr_NominalRates nominal_rates;
  rr_Target target;
  const rr_GaitParams *warm_params; /* (warm_nnodes) a previous result, or NULL */
  int warm_nnodes;
  double warm_horizon;      /* 0: the options' horizon */
  const rr_SimOptions *sim; /* the integrator's method, linear_solver, max_step and
                               max_steps (a problem's simulation.*); NULL:
                               rr_default_sim_options(). Its tolerances, duration and
                               output step are not used: plan.rtol / plan.atol while
                               iterating, plan.verify_* for the verification.
                               Not copied: it must outlive the call */
  const rr_MapMotion *map_motions; /* (nmap_motions) the gait-cycle map from a motion
                               library of this robot, or NULL: the map is simulated.
                               Not copied: it must outlive the call */
  int nmap_motions;
} rr_PlanProblem;

/* The settings of the verification run of a plan (rr_replay): the
 * problem's integrator at plan.verify_rtol / plan.verify_atol, the plan's
 * energy smoothing, and the torque times of RR_PLAN_TORQUE_SAMPLES /
 * RR_PLAN_TORQUE_STEP. Replaying a result's gait (rr_plan_result_gait) over
 * its horizon with these repeats the run that decided its status. */
rr_ReplayOptions rr_plan_replay_options(const rr_PlanProblem *prob, const rr_PlanOptions *opt);

/* Plan. Fills *out (to free with rr_plan_result_free) unless it returns an
 * input error; a numerical failure or a missed target is reported in
 * out->status with RR_OK returned. interrupt (may be NULL) stops the work
 * when nonzero: RR_ERR_INTERRUPTED is returned, and *out holds the best
 * verified start finished by then (out->params NULL, RR_PLAN_FAILED, when
 * none had). After any other error *out is RR_PLAN_FAILED too, never a
 * reach that was not verified.
 *
 * What it does to the calling program. With plan.starts > 1 and more than
 * one core (plan.threads, or the cores OpenMP sees) the starts run in
 * forked worker processes, at most one per core, one process per start
 * (Ipopt's MUMPS is not thread-safe); otherwise everything runs in the
 * calling thread (and OpenMP threads for the segments). The workers:
 * - are waited for by their own pids only: the caller's other children are
 *   never reaped, and SIGCHLD's disposition is not touched (a caller that
 *   ignores SIGCHLD loses the workers' exit status: their starts are then
 *   reported as ended abnormally);
 * - report progress to cb, which is called here, in the calling process and
 *   thread, never in a worker; its nonzero return stops that start;
 * - die with the caller (PR_SET_PDEATHSIG, SIGKILL, on Linux), inherit its
 *   signal handlers, mask and open file descriptors (fork), and end with
 *   _exit: no atexit handler runs, and no stdio stream of the caller is
 *   flushed, here or there (buffered stdout and stderr are purged in the
 *   worker, so nothing the caller buffered is written twice);
 * - are sent SIGTERM when *interrupt becomes nonzero (the caller's handler
 *   for it should set the flag: the worker's copy then stops its start),
 *   and SIGKILL 5 s later.
 * No signal handler is installed, no signal mask changed, and no file
 * descriptor of the caller is closed or written; the one socket per worker
 * is close-on-exec and written with MSG_NOSIGNAL (no SIGPIPE). Forking from
 * a multithreaded caller is as safe as its other threads' locks allow: the
 * worker runs only the planner. */
rr_Status rr_plan(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                  void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                  char *err, size_t errlen);

/* The gait a result describes (pointing into r). */
rr_Gait rr_plan_result_gait(const rr_PlanResult *r);

#ifdef __cplusplus
}
#endif
#endif
