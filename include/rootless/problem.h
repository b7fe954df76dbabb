/* rootless/problem.h: problem files (YAML) and their resolved contents.
 *
 * A problem file describes a robot, its ground, drive, gait, initial pose and
 * simulation settings (and, for planning, a target and plan options). It is
 * read with libfyaml; `--set key.path=value` overrides apply to the parsed
 * document before validation. Every key is checked against a schema: unknown
 * keys, wrong types, missing required keys and out-of-range or non-finite
 * values are rejected with "FILE:LINE:COL: key: what is wrong". */
#ifndef ROOTLESS_PROBLEM_H
#define ROOTLESS_PROBLEM_H

#include <stdio.h>

#include "rootless/gait.h"
#include "rootless/model.h"
#include "rootless/sim.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rr_Problem {
  char *source;          /* file name the problem was read from (owned) */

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
} rr_Problem;

/* Where a problem diagnostic points. */
typedef struct rr_ProblemError {
  char message[512];     /* "FILE:LINE:COL: key.path: what is wrong" */
} rr_ProblemError;

/* Read a problem file and apply overrides ("dotted.key=value", YAML flow
 * syntax for the value) in order. On success *out is a fully resolved
 * problem (every default filled in) to free with rr_problem_free. */
rr_Status rr_problem_load(const char *path, const char *const *overrides,
                          int noverrides, rr_Problem **out, rr_ProblemError *err);

void rr_problem_free(rr_Problem *p);

/* Write the resolved problem as YAML that rr_problem_load reads back to the
 * same values (every key present, defaults filled in). */
rr_Status rr_problem_write_yaml(const rr_Problem *p, FILE *f);

#ifdef __cplusplus
}
#endif
#endif
