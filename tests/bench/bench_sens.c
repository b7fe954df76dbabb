/* bench_sens.c: where a sensitivity run's work goes (issue 14.2).
 *
 * For each problem, the single-shooting transcription at the problem's gait:
 * one plain run (the constraints) and one sensitivity run (the constraint
 * Jacobian) at the planner's tolerances, each with CVODES' own counters
 * (steps, RHS evaluations, error-test and nonlinear convergence failures,
 * Jacobians and linear-solver setups, and the sensitivities' share of each),
 * and the least processor time of K repetitions (the process's own time, the
 * least of several: on a shared machine the rest is other programs' noise).
 * Not a test: it prints numbers.
 *
 *   bench_sens [--reps K] PROBLEM.yaml [--set KEY=VALUE]... [PROBLEM.yaml ...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>

#include "bench_util.h"
#include "rootless/problem.h"
#include "shooting.h"
#include "shooting_impl.h"
#include "sim_impl.h"

#define MAX_SETS 16
#define MAX_REPS 64

/* CVODES' counters of the last run of the transcription's (only) integrator */
static void counters(const char *label, void *cv, int sens, long tangent, double cpu) {
  long steps = 0, nfe = 0, nfeLS = 0, nje = 0, nsetups = 0, nni = 0, ncfn = 0, netf = 0;
  realtype hlast = 0, hcur = 0;
  CVodeGetNumSteps(cv, &steps);
  CVodeGetNumRhsEvals(cv, &nfe);
  CVodeGetNumLinRhsEvals(cv, &nfeLS);
  CVodeGetNumJacEvals(cv, &nje);
  CVodeGetNumLinSolvSetups(cv, &nsetups);
  CVodeGetNumNonlinSolvIters(cv, &nni);
  CVodeGetNumNonlinSolvConvFails(cv, &ncfn);
  CVodeGetNumErrTestFails(cv, &netf);
  CVodeGetLastStep(cv, &hlast);
  CVodeGetCurrentStep(cv, &hcur);
  printf("  %-5s steps %6ld  rhs %7ld  tangent %8ld  jac %5ld  setups %5ld  nni %6ld  ncfn %5ld  "
         "netf %5ld  cpu %.4f s\n",
         label, steps, nfe + nfeLS, tangent, nje, nsetups, nni, ncfn, netf, cpu);
  if (!sens) return;
  long nfSe = 0, nfeS = 0, netfS = 0, nsetupsS = 0, nniS = 0, ncfnS = 0;
  CVodeGetSensNumRhsEvals(cv, &nfSe);
  CVodeGetNumRhsEvalsSens(cv, &nfeS);
  CVodeGetSensNumErrTestFails(cv, &netfS);
  CVodeGetSensNumLinSolvSetups(cv, &nsetupsS);
  CVodeGetSensNumNonlinSolvIters(cv, &nniS);
  CVodeGetSensNumNonlinSolvConvFails(cv, &ncfnS);
  printf("        sens: fS calls %6ld  rhs for sens %5ld  netfS %5ld  setupsS %5ld  nniS %6ld  "
         "ncfnS %5ld\n",
         nfSe, nfeS, netfS, nsetupsS, nniS, ncfnS);
}

static int profile(const char *path, const char *const *sets, int nsets, int reps) {
  rr_Problem *p;
  rr_ProblemError pe;
  char err[1024];
  if (rr_problem_load(path, sets, nsets, &p, &pe) != RR_OK) {
    fprintf(stderr, "bench_sens: %s\n", pe.message);
    return -1;
  }
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  if (!m) return fprintf(stderr, "bench_sens: %s\n", err), rr_problem_free(p), -1;
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  rr_PlanOptions o = p->plan;
  o.segments = 1;
  rr_Shooting *sh = rr_shooting_create(&prob, &o, 1, err, sizeof err);
  int nv = sh ? rr_shooting_nvar(sh) : 0, nc = sh ? rr_shooting_ncon(sh) : 0;
  double *z = calloc((size_t)nv + 1, sizeof *z), *g = calloc((size_t)nc + 1, sizeof *g);
  double *jac = calloc((size_t)(sh ? rr_shooting_nnz(sh) : 0) + 1, sizeof *jac);
  double tp[MAX_REPS], ts[MAX_REPS];
  int rc = -1;
  if (!sh || !z || !g || !jac || rr_shooting_guess(sh, &p->gait, 1, o.horizon, z) != RR_OK) {
    fprintf(stderr, "bench_sens: %s: %s\n", path, sh ? rr_shooting_error(sh) : err);
    goto done;
  }
  printf("%s (%d variables, ns = %d)\n", path, nv, rr_shooting_ngait(sh));
  rr_Sim *sim = sh->th[0].sim;
  for (int r = 0; r < reps; r++) {
    /* a changed z each time, so that neither evaluation is served from the cache */
    z[0] += 1e-12;
    double t0 = bu_cpu_now();
    if (rr_shooting_constraints(sh, z, g) != RR_OK) goto fail;
    tp[r] = bu_cpu_now() - t0;
    if (r == 0) counters("plain", sim->cv, 0, sim->ntangent, tp[0]);
    z[0] += 1e-12;
    t0 = bu_cpu_now();
    if (rr_shooting_jacobian(sh, z, jac) != RR_OK) goto fail;
    ts[r] = bu_cpu_now() - t0;
    if (r == 0) counters("sens", sim->cv, 1, sim->ntangent, ts[0]);
  }
  printf("  least of %d: plain %.4f s, sens %.4f s (%.2fx); g = (%.9f, %.9f, %.9f)\n", reps,
         bu_min(tp, reps), bu_min(ts, reps), bu_min(ts, reps) / bu_min(tp, reps), g[0], nc > 1 ? g[1] : 0.0,
         nc > 2 ? g[2] : 0.0);
  rc = 0;
  goto done;
fail:
  fprintf(stderr, "bench_sens: %s: %s\n", path, rr_shooting_error(sh));
done:
  free(z), free(g), free(jac);
  rr_shooting_destroy(sh);
  rr_model_destroy(m);
  rr_problem_free(p);
  return rc;
}

int main(int argc, char **argv) {
  int reps = 3, rc = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--reps") && i + 1 < argc) {
      reps = atoi(argv[++i]);
      if (reps < 1 || reps > MAX_REPS) return fprintf(stderr, "bench_sens: --reps 1..%d\n", MAX_REPS), 2;
      continue;
    }
    const char *sets[MAX_SETS];
    int nsets = 0;
    const char *path = argv[i];
    while (i + 2 < argc && !strcmp(argv[i + 1], "--set") && nsets < MAX_SETS) {
      sets[nsets++] = argv[i + 2];
      i += 2;
    }
    if (profile(path, sets, nsets, reps) != 0) rc = 1;
  }
  return rc;
}
