/* solve_nlopt.h: the derivative-free baselines, NLopt on single shooting
 * (internal). */
#ifndef ROOTLESS_SOLVE_NLOPT_H
#define ROOTLESS_SOLVE_NLOPT_H

#include "rootless/plan.h"

/* Is alg (the part of plan.solver after "nlopt:") one of the algorithms
 * offered? 1 if so. */
int rr__nlopt_known(const char *alg);
/* Their names, "cobyla, bobyqa, ...", for messages (static storage). */
const char *rr__nlopt_names(void);

/* Plan with opt->solver = "nlopt:ALG": minimize the weighted squared
 * terminal pose error (plus plan.nlopt.weight_objective times the plan's
 * objective) over the gait parameters by single shooting, from each of
 * opt->starts guesses; verify the best point of each start with
 * rr__plan_verify and keep the best verified result. The contract is
 * rr_plan's: *out is filled unless an input error (or an interrupt before
 * any result) is returned. */
rr_Status rr__plan_nlopt(const rr_PlanProblem *prob, const rr_PlanOptions *opt, rr_PlanCallback cb,
                         void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                         char *err, size_t errlen);

#endif
