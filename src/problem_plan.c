/* problem_plan.c: the planning problem of a loaded problem, and a plan of it
 * (rootless/problem.h). */
#include <string.h>

#include "rootless/problem.h"

void rr_problem_plan_input(const rr_Problem *p, const rr_Model *m, rr_PlanProblem *out) {
  memset(out, 0, sizeof *out);
  out->model = m;
  out->gait = p->gait;
  out->phase0 = p->phase0;
  memcpy(out->head, p->head, sizeof out->head);
  out->nominal_rates = p->nominal_rates;
  out->target = p->target;
  out->sim = &p->sim; /* the planner's integrator follows simulation.* */
}

rr_Status rr_problem_plan(const rr_Problem *p, const rr_PlanResult *warm, rr_PlanCallback cb,
                          void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                          char *err, int errlen) {
  memset(out, 0, sizeof *out);
  rr_Model *m = rr_model_create(&p->model, err, errlen);
  if (!m) return RR_ERR_INPUT;
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  if (warm) {
    prob.warm_params = warm->params;
    prob.warm_nnodes = warm->nnodes;
    prob.warm_horizon = warm->horizon;
  }
  rr_Status st = rr_plan(&prob, &p->plan, cb, user, interrupt, out, err, errlen);
  rr_model_destroy(m);
  return st;
}
