/* rootless/problem.h: problem files (YAML) and their resolved contents.
 *
 * A problem file describes a robot, its ground, drive, gait, initial pose and
 * simulation settings (and, for planning, a target and plan options). It is
 * read with libfyaml; `--set key.path=value` overrides apply to the parsed
 * document before validation. Every key is checked against a schema: unknown
 * keys, wrong types, missing required keys and out-of-range or non-finite
 * values are rejected with "FILE:LINE:COL: key: what is wrong".
 *
 * The keys (SI units; * marks the required ones):
 *   name, description                        strings, default ""
 *   robot.links*                             N, integer in [2, RR_MAX_LINKS]
 *   robot.length* robot.mass* robot.inertia* a number > 0, broadcast, or a list of N
 *   nominal.type                             RPR | PPR (default PPR)
 *   nominal.base                             [bx, by] (default [0, 0]), each in
 *                                            [-RR_MAX_COORDINATE, RR_MAX_COORDINATE]
 *   nominal.singular_distance                > 0
 *   friction.model                           viscous | coulomb | none
 *   friction.ct cn mu_t mu_n g               >= 0
 *   friction.cr                              >= 0, or `auto` (the default:
 *                                            c_n l_i^2 / 12 per link, stored as -1)
 *   friction.eps                             > 0
 *   drive.type                               compliant | prescribed
 *   drive.stiffness drive.damping            >= 0, a number (broadcast) or a list of N-1
 *   gait.amplitude* gait.frequency* gait.phase_lag*, gait.offset, gait.phase0
 *   initial.head*                            [x, y, phi], each in
 *                                            [-RR_MAX_COORDINATE, RR_MAX_COORDINATE]
 *   initial.nominal_rates                    zero | momentum-free
 *   simulation.duration*                     > 0
 *   simulation.output_step                   > 0 and <= duration
 *   simulation.rtol                          in [RR_RTOL_MIN, RR_RTOL_MAX] (sim.h)
 *   simulation.atol                          in [RR_ATOL_MIN, RR_ATOL_MAX]
 *   simulation.method                        bdf | adams
 *   simulation.linear_solver                 structured | dense
 *   simulation.max_steps                     integer >= 1
 *   simulation.max_step                      >= 0 (0: no limit)
 *   library.kind                             none | motion | targets (default none:
 *                                            not a library spec; see rootless/library.h)
 *   library.transient library.max_transient  motion: cycles skipped, at least and at most
 *   library.settle                           motion: settling tolerance (m; 0: skip transient)
 *   library.cycles                           motion: cycles measured (>= 1)
 *   library.grid.AXIS.from .to .count .step  AXIS: amplitude frequency phase_lag offset
 *                                            (motion) or x y phi (targets); absent: the
 *                                            problem's gait / target.pose value
 * Defaults are those of rr_default_model_def(), rr_default_friction_def(),
 * rr_default_gait_params(), rr_default_gait_phase0() and
 * rr_default_sim_options(), except nominal.type (PPR). */
#ifndef ROOTLESS_PROBLEM_H
#define ROOTLESS_PROBLEM_H

#include <stdio.h>

#include "rootless/gait.h"
#include "rootless/model.h"
#include "rootless/plan.h"
#include "rootless/sim.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The largest |component| of initial.head and nominal.base (m, and rad for
 * the heading): a robot of links ~0.1 m 1000 km away is already a typo, and
 * at 1e300 m the RPR distance d2 overflows to inf. */
#define RR_MAX_COORDINATE 1e6

typedef enum rr_Expect {
  RR_EXPECT_REACHABLE = 0,  /* a gait within the bounds reaches the target */
  RR_EXPECT_UNREACHABLE = 1 /* none does: every solver must report it not reached */
} rr_Expect;

/* A gait library spec (the `library:` section; rootless/library.h). */
typedef enum rr_LibraryKind {
  RR_LIBRARY_NONE = 0,    /* not a library spec */
  RR_LIBRARY_MOTION = 1,  /* the forward map: gait parameters -> motion per cycle */
  RR_LIBRARY_TARGETS = 2  /* the inverse map: target poses -> planned gaits */
} rr_LibraryKind;

/* The grid axes, in grid order (the last varies fastest within each kind). */
enum {
  RR_AXIS_AMPLITUDE = 0, RR_AXIS_FREQUENCY = 1, RR_AXIS_PHASE_LAG = 2, RR_AXIS_OFFSET = 3,
  RR_AXIS_X = 4, RR_AXIS_Y = 5, RR_AXIS_PHI = 6, RR_NAXES = 7
};

/* One grid axis: `count` values evenly from `from` to `to`, or from `from`
 * by `step` up to `to`; one value when from == to. NaN in from/to: free
 * (target axes only). After loading, from and to are always resolved. */
typedef struct rr_LibraryAxis {
  double from, to;
  double step;   /* 0: none */
  int count;     /* 0: automatic (from step, or 1 when from == to) */
} rr_LibraryAxis;

typedef struct rr_LibrarySpec {
  rr_LibraryKind kind;
  double transient;              /* motion: gait cycles simulated before measuring, at least */
  double max_transient;          /* motion: and at most */
  double settle;                 /* motion: measure once two cycles' motions differ by this (m) */
  int cycles;                    /* motion: cycles measured */
  rr_LibraryAxis axis[RR_NAXES];
} rr_LibrarySpec;

typedef struct rr_Problem {
  char *source;          /* file name the problem was read from (owned) */
  char *name;            /* top-level `name:`, "" when absent (owned, never NULL) */
  char *description;     /* top-level `description:`, "" when absent (owned, never NULL) */

  /* robot: (N) arrays, owned; scalars in the file are broadcast */
  int links;
  double *length, *mass, *inertia;

  /* nominal, friction, drive: model.def points into the arrays above */
  rr_ModelDef model;
  double *stiffness, *damping; /* (N-1), owned */

  /* gait: constant parameters and the initial phase */
  rr_GaitParams gait;
  double phase0;

  /* initial: head pose (x, y, phi) and nominal rates */
  double head[3];
  rr_NominalRates nominal_rates;

  /* simulation */
  rr_SimOptions sim;

  /* planning: the target and the plan options (plan.ipopt items owned);
   * plan.horizon absent means simulation.duration */
  rr_Target target;
  rr_PlanOptions plan;
  char *solver;          /* plan.solver (owned): "ipopt" or "nlopt:ALG" */

  /* benchmark problems: what a planner should find */
  rr_Expect expect;

  /* gait library specs (library.kind RR_LIBRARY_NONE otherwise) */
  rr_LibrarySpec library;
} rr_Problem;

/* Where a problem diagnostic points. */
typedef struct rr_ProblemError {
  char message[512];     /* "FILE:LINE:COL: key.path: what is wrong", or
                            "--set KEY=VALUE: key.path: what is wrong" */
  char key[128];         /* the dotted key path the message is about ("" if none) */
  int line, column;      /* 1-based position in the file; 0 when not from the file */
} rr_ProblemError;

/* Read a problem file and apply overrides ("dotted.key=value", YAML flow
 * syntax for the value) in order. On success *out is a fully resolved
 * problem (every default filled in) to free with rr_problem_free. On failure
 * *out is NULL and err (if not NULL) says why: RR_ERR_IO when the file cannot
 * be read, RR_ERR_INPUT for anything wrong in it or in an override,
 * RR_ERR_MEMORY when an allocation fails. */
rr_Status rr_problem_load(const char *path, const char *const *overrides,
                          int noverrides, rr_Problem **out, rr_ProblemError *err);

/* The same from text in memory (len bytes, need not be NUL-terminated);
 * name labels messages as the file name would. A fuzzing entry point, and
 * how a library database's stored spec is read back. */
rr_Status rr_problem_parse(const char *text, size_t len, const char *name,
                           const char *const *overrides, int noverrides, rr_Problem **out,
                           rr_ProblemError *err);

void rr_problem_free(rr_Problem *p);

/* Write the resolved problem as YAML that rr_problem_load reads back to the
 * same values (every key present, defaults filled in, doubles as %.17g;
 * the library: section only when library.kind is not none).
 * Returns RR_ERR_IO if writing fails. */
rr_Status rr_problem_write_yaml(const rr_Problem *p, FILE *f);

/* The resolved problem as a JSON object text (malloc'd; free it), or NULL
 * when out of memory. */
char *rr_problem_to_json(const rr_Problem *p);

/* The problem's constant gait: *out points at p->gait, so p must outlive it. */
rr_Status rr_problem_gait(const rr_Problem *p, rr_Gait *out);

/* The planning problem of p for m (a model made from p->model): p's gait as
 * the initial guess, its phase0, initial head pose, nominal rates and
 * target, no warm start. *out points into p and m, which must outlive it. */
void rr_problem_plan_input(const rr_Problem *p, const rr_Model *m, rr_PlanProblem *out);

/* Plan p with its plan options (rr_plan), on a model made and destroyed
 * here, from warm's gait when warm (a previous result) is not NULL. *out is
 * always initialized (rr_plan_result_free is safe); otherwise as rr_plan. */
rr_Status rr_problem_plan(const rr_Problem *p, const rr_PlanResult *warm, rr_PlanCallback cb,
                          void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                          char *err, int errlen);

/* Is an angle (rad) beyond 2 pi in magnitude, as one given in degrees by
 * mistake would be? 1 and "KEY: VALUE rad is beyond 2 pi: given in degrees?"
 * in msg (len bytes; may be NULL), else 0. NaN (a free component) is not. */
int rr_angle_suspicious(const char *key, double value, char *msg, size_t len);

/* The warnings of a loaded problem, one call of warn(user, message) each
 * (warn may be NULL), their number returned: every angle key (rad, the
 * schema's; a pose's phi) beyond 2 pi, and gait.amplitude + |gait.offset|
 * beyond plan.joint_limit. Warnings, not errors: the problem still runs. */
int rr_problem_warnings(const rr_Problem *p, void (*warn)(void *user, const char *msg),
                        void *user);

#ifdef __cplusplus
}
#endif
#endif
