/* gait_map.h: the gait-cycle map (internal), the planner's global first guess.
 *
 * For a constant gait the motion per gait cycle, measured in the body frame
 * (centre of mass, mean link angle; the motion library's frame,
 * rootless/library.h), is the same every cycle once the start-up transient
 * has passed. So the pose at the horizon is the pose a cycle or two into the
 * run composed with that motion n times: an arc. The map simulates a coarse
 * grid of constant gaits over plan.bounds for about two cycles each, predicts
 * every gait's end pose that way, interpolates in the offset gamma between
 * the grid's offsets, and ranks the gaits by how near their end passes to the
 * target. It also knows how far the robot can go in the horizon. */
#ifndef ROOTLESS_GAIT_MAP_H
#define ROOTLESS_GAIT_MAP_H

#include <signal.h>

#include "rootless/plan.h"

/* The grid: amplitudes, frequencies, phase lags and offsets sampled. */
#define RR_MAP_NA 2
#define RR_MAP_NW 3
#define RR_MAP_NB 6
#define RR_MAP_NG 3
/* offsets scanned through the interpolation of the samples */
#define RR_MAP_NG_FINE 25

typedef struct rr__MapGait {
  rr_GaitParams gait;
  double end[3]; /* the end pose of the target point (x, y) and the heading phi_1 */
  double gap;    /* its distance from the target (the pose metric of rootless/library.h) */
  double reach;  /* its distance from the target point's start (m) */
  int exact;     /* 1: simulated over the whole horizon, else predicted */
} rr__MapGait;

typedef struct rr__GaitMap {
  int n;                /* candidates, one per (A, omega, beta) family, sorted by gap */
  rr__MapGait *gaits;   /* (n) */
  double rho;           /* heading scale L / sqrt(12) (m/rad) */
  double length;        /* the robot's length L (m) */
  double best_reach;    /* the farthest any gait of the map ends from the start (m) */
                        /* (rr__gait_map_reach bounds the reach with it) */
  double best_speed;    /* the fastest steady centre-of-mass speed on the grid (m/s) */
  int screened;         /* the build stopped after the screen (beyond reach) */
  int samples;          /* rr__gait_map_from_motions: the given gaits inside the bounds */
  double simulations;   /* horizon equivalents spent */
  long rhs_evaluations;
} rr__GaitMap;

/* Build the map for prob over opt's horizon and bounds. The screen comes
 * first: every (A, omega, beta) of the grid at the middle offset. When
 * stop_distance (m; 0: never) exceeds RR_MAP_REACH_FACTOR times the
 * screen's best reach plus one body length, the build stops there
 * (map->screened): the target is beyond reach. Otherwise the other offsets
 * are sampled, and every sampled (A, omega, beta) is scanned over
 * RR_MAP_NG_FINE offsets through the interpolation of its samples: the
 * nearest offset of each is a candidate. NULL-safe free. */
#define RR_MAP_REACH_FACTOR 2.0
/* How far the map says the robot gets in T: the farthest predicted end, or
 * the best steady speed times T if that is more (a robot that spins up
 * slowly, like the paper's heavy links, turns its early arcs into circles). */
double rr__gait_map_reach(const rr__GaitMap *map, double T);
rr_Status rr__gait_map_build(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             double stop_distance, const volatile sig_atomic_t *interrupt,
                             rr__GaitMap *map, char *err, int errlen);
void rr__gait_map_free(rr__GaitMap *map);

/* The map from prob->map_motions (a motion library's steady motions per
 * cycle) instead of the grid's short runs, with no simulation. Every given
 * gait inside plan.bounds (and |A| + |gamma| <= q_max) is a sample; each
 * family (A, omega, beta) is scanned over RR_MAP_NG_FINE offsets between its
 * first and last, its motion interpolated in gamma as the grid's samples
 * are, and its nearest end is a candidate. An end is predicted as the body
 * frame at t = 0 composed with the motion for T / P cycles, as if steady
 * from the start (the library does not store the transient's own motion),
 * then the target point in the frame of the reference shape at T's phase.
 * Sorted by gap; map->n may be 0. map->screened is never set: a library's
 * reach is its grid's, not the robot's. */
rr_Status rr__gait_map_from_motions(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                    const volatile sig_atomic_t *interrupt, rr__GaitMap *map,
                                    char *err, int errlen);

/* Simulate constant gait *g over the whole horizon at plan.rtol from prob's
 * initial state: fills c (its end, gap, reach; exact = 1) and adds the work
 * to *sims and *rhs. */
rr_Status rr__gait_map_exact(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             const rr_GaitParams *g, double rho,
                             const volatile sig_atomic_t *interrupt, rr__MapGait *c,
                             double *sims, long *rhs, char *err, int errlen);

/* The robot's length L, the sum of its links' (m). */
double rr__gait_map_robot_length(const rr_Model *m);

/* The distance of pose a from target t in the pose metric (free components left out). */
double rr__gait_map_gap(const rr_Target *t, const double a[3], double rho);

#endif
