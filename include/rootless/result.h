/* rootless/result.h: plan results as JSON files (cJSON).
 *
 * The file holds what rr_PlanResult holds (status, solver, verified pose,
 * errors, the gait, horizon, objective, counts of work, every start's solver
 * history, one line per iterate) with the target and
 * the fully resolved problem, so a run can be repeated and a gait replayed. */
#ifndef ROOTLESS_RESULT_H
#define ROOTLESS_RESULT_H

#include <stdio.h>

#include "rootless/plan.h"
#include "rootless/problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Write r as JSON. p (may be NULL) is the resolved problem; its target and
 * plan objective are recorded. partial marks a result cut short (interrupted). */
rr_Status rr_result_write_json(const rr_PlanResult *r, const rr_Problem *p, int partial, FILE *f);
/* The same JSON text (malloc'd, free it), or NULL when out of memory. */
char *rr_result_to_json(const rr_PlanResult *r, const rr_Problem *p, int partial);

/* Read the gait and horizon (and the status, errors and the solver history,
 * `history`, which files before it lack) of a result file into r (arrays
 * owned by r: rr_plan_result_free). Every field read is checked for type and
 * finiteness; a message naming the file and the field goes to err. */
rr_Status rr_result_read_json(const char *path, rr_PlanResult *r, char *err, int errlen);

/* The same from a string (a fuzzing entry point); name labels messages. */
rr_Status rr_result_parse_json(const char *text, const char *name, rr_PlanResult *r, char *err,
                               int errlen);

#ifdef __cplusplus
}
#endif
#endif
