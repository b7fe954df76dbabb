/* plan_guess.h: the planner's global first guess (internal).
 *
 * Before Ipopt starts, plan.guess decides where from: `problem` (the
 * problem's gait, then a spread over the bounds: rr__plan_guess), `map`
 * (the gait-cycle map of gait_map.h: its best few gaits, each simulated
 * over the horizon, ranked with the problem's own gait by how near they end
 * to the target) or `auto` (the default: the map when the target is at least
 * one body length from where its point starts and the problem's own gait,
 * simulated, ends more than RR_GUESS_NEAR body lengths from it; else the
 * problem's gait).
 * Given prob->map_motions (a motion library of the robot), the map is made
 * of those instead of short runs, unless none is inside plan.bounds or they
 * put the target beyond reach (a library's reach is its grid's): then the
 * map is simulated, and map_note says why.
 * The map also bounds how far the robot can go: a target beyond it ends
 * not_reached at once (rr__plan_beyond_reach). */
#ifndef ROOTLESS_PLAN_GUESS_H
#define ROOTLESS_PLAN_GUESS_H

#include <signal.h>

#include "rootless/plan.h"

/* auto keeps the problem's gait when it ends this many body lengths from
 * the target or nearer (the pose metric) */
#define RR_GUESS_NEAR 0.5
/* map gaits simulated over the whole horizon before the starts are chosen */
#define RR_GUESS_EXACT 4
#define RR_GUESS_MAX (RR_GUESS_EXACT + 1)
/* the solve for the target alone from a map guess: on while it halves its
 * least violation every RR_IPOPT_STALL_WINDOW (10) iterations, stopped
 * ("Stalled") from iteration RR_GUESS_REACH_STALL_FROM on when it does not
 * (solve_ipopt.h's stall rule), at most RR_GUESS_REACH_MAX_ITER; it was a
 * flat cap of 20 (results/BENCHMARKS.md, "The capped reach's stall rule");
 * the minimizing one after it: at most RR_GUESS_POLISH_ITER */
#define RR_GUESS_REACH_STALL_FROM 10
#define RR_GUESS_REACH_MAX_ITER 60
#define RR_GUESS_POLISH_ITER 15
/* map guesses tried one after another while none has reached: the first
 * RR_GUESS_TRIES (their landing pass, then their starts), then, when none
 * reached, the rest up to RR_GUESS_TRIES_ALL the same way (results/BENCHMARKS.md,
 * "A second round of map guesses") */
#define RR_GUESS_TRIES 3
#define RR_GUESS_TRIES_ALL RR_GUESS_MAX
/* beyond reach: farther than RR_MAP_REACH_FACTOR (gait_map.h) times the
 * map's best reach plus one body length (a coarse grid may miss the
 * fastest gait) */

typedef struct rr__PlanGuesses {
  int n;                              /* guesses, nearest end first; 0: as before the map */
  rr_GaitParams gait[RR_GUESS_MAX];   /* (n) */
  char source[RR_GUESS_MAX][16];      /* (n) "map", "library" or "problem" */
  double gap[RR_GUESS_MAX];           /* (n) end distance from the target (pose metric) */
  double heading[RR_GUESS_MAX];       /* (n) the simulated end heading phi_1, unwrapped (rad) */
  double own_heading;                 /* the problem's own gait's, when simulated; else NaN */
  int used_map;
  int map_library;                    /* the map came from prob->map_motions */
  double map_simulations;             /* horizon equivalents the map cost: its short runs
                                         (none from a library) and its best gaits' runs */
  char map_note[256];                 /* why prob->map_motions were not used, or "" */
  int beyond_reach;                   /* the map says no gait gets there in the horizon */
  int screened;                       /* ... and its screen alone said so */
  double distance;                    /* the target's distance from its point's start (m) */
  double best_reach, best_speed, length; /* the map's reach (rr__gait_map_reach) and best
                                            speed (m, m/s), the robot's length (m) */
  double simulations;                 /* horizon equivalents spent on the guess */
  long rhs_evaluations;
} rr__PlanGuesses;

/* Choose the first guesses of an Ipopt plan (plan.guess). */
rr_Status rr__plan_guesses(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                           const volatile sig_atomic_t *interrupt, rr__PlanGuesses *g, char *err,
                           int errlen);

/* The result's map, map_simulations and map_note from the guesses. */
void rr__plan_guess_report(const rr__PlanGuesses *g, const rr_PlanProblem *prob,
                           const rr_PlanOptions *opt, rr_PlanResult *r);

/* The target start k aims at: prob's, its heading (when imposed) moved by
 * the whole turns that bring it nearest the end heading of start k's guess
 * (when that guess was simulated). The heading is an angle: the
 * verification accepts it modulo 2 pi (rr__plan_errors), and so do the
 * NLopt baselines, but the transcription's terminal row is the unwrapped
 * phi_1, so a gait that turns a full circle on its way would otherwise be
 * pulled back by 2 pi. */
void rr__plan_guess_aim(const rr__PlanGuesses *g, int k, rr_PlanProblem *prob);

/* Start k's gait: the k-th guess, then rr__plan_guess's spread; *source
 * gets what it is ("map", "problem", "spread"). Not for a warm start's k = 0. */
void rr__plan_guess_start(const rr__PlanGuesses *g, const rr_PlanProblem *prob,
                          const rr_PlanOptions *opt, int k, rr_GaitParams *out,
                          const char **source);

/* Reach first: from a map guess (far from the target) a start solves for
 * the target alone (plan.objective none, Ipopt until it stalls, at most
 * RR_GUESS_REACH_MAX_ITER iterations), then minimizes the objective from the feasible gait it
 * found (at most RR_GUESS_POLISH_ITER; plan.ipopt.max_iter if fewer); it keeps the second solve's result when that
 * is verified reached, else the first one's (its objective verified under
 * the real objective). A plan without an objective (the reach race) takes
 * the capped reach alone, so a poor guess hands over to the next one once
 * it stalls instead of after Ipopt's max_iter. One start of
 * the plan with the given options: */
typedef rr_Status (*rr__PlanSolveFn)(void *ctx, const rr_PlanProblem *prob,
                                     const rr_PlanOptions *opt, int k, int how, rr_PlanResult *r);
/* how a start solves: as configured, or as the polish of the reached gait
 * its warm start is (plan.polish) */
enum { RR_SOLVE_FULL = 0, RR_SOLVE_POLISH = 1, RR_SOLVE_REACH = 2 };
int rr__plan_reach_first_applies(const rr__PlanGuesses *g, const rr_PlanProblem *prob, int k);
rr_Status rr__plan_reach_first(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                               const rr_PlanOptions *opt, int k,
                               const volatile sig_atomic_t *interrupt, rr_PlanResult *r);
/* The second half of reach first: r is start k's reach (objective none);
 * minimize from it when it reached (plan.polish: by the descent along the
 * constraints of plan_descent.c, or by Ipopt capped at
 * RR_GUESS_POLISH_ITER iterations), else verify its gait under opt's
 * objective. */
rr_Status rr__plan_polish(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                          const rr_PlanOptions *opt, int k, const volatile sig_atomic_t *interrupt,
                          rr_PlanResult *r);

/* Reach, then minimize, after a minimizing solve r of start k from its own
 * guess (not a map guess, which reaches first anyway) ended in a point of
 * local infeasibility (RR_PLAN_INFEASIBLE): the objective's pull can end Ipopt at a point where the
 * target rows lose rank (the effort drives the amplitude to 0, where no gait
 * parameter moves the robot). A solve for the target alone (objective none,
 * plan.ipopt.max_iter) from the same guess, then the polish of
 * rr__plan_polish. r becomes that plan when it is verified reached (the
 * failed solve's work and history kept in it, and its message says so);
 * otherwise r stays, with the work added. */
rr_Status rr__plan_reach_fallback(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                                  const rr_PlanOptions *opt, int k,
                                  const volatile sig_atomic_t *interrupt, rr_PlanResult *r);

/* How many starts a plan may run: plan.starts, or with a map guess up to
 * tries (RR_GUESS_TRIES, or RR_GUESS_TRIES_ALL for the second round), those
 * past plan.starts only while no start has reached. */
int rr__plan_guess_fallbacks(const rr__PlanGuesses *g, const rr_PlanOptions *opt, int tries);

/* The result of a target beyond reach into r (blank: rr__plan_result_blank):
 * the nearest guess verified, status not_reached, and why (the distance the
 * robot can cover). */
rr_Status rr__plan_beyond_reach(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                const rr__PlanGuesses *g, const volatile sig_atomic_t *interrupt,
                                rr_PlanResult *out, char *err, int errlen);

#endif
