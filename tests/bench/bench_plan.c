/* bench_plan.c: the planner's speed on the shipped problems (issue 3).
 *
 * For each problem: wall time, Ipopt iterations, simulations (horizon
 * equivalents) and RHS evaluations with CVODES sensitivities and with
 * central-difference derivatives of plain runs, the two taken in turn
 * repetition by repetition so that they share the machine's noise; the
 * ratios are of medians. Then the first two problems over 1 to 10 shooting
 * segments (--sweep: only that). Not a test: it prints numbers.
 *
 *   bench_plan [--reps K] [--sweep] [PROBLEM.yaml...]
 *   (default: forward, turn, sidestep) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rootless/plan.h"
#include "rootless/problem.h"
#include "rootless/sim.h"

typedef struct Sample {
  double wall, sims, obj;
  long rhs;
  int iters;
  rr_PlanStatus status;
} Sample;

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int plan_once(const rr_Problem *p, const rr_PlanOptions *o, Sample *s) {
  char err[1024];
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  if (!m) {
    fprintf(stderr, "bench_plan: %s\n", err);
    return -1;
  }
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  rr_PlanResult r;
  rr_Status st = rr_plan(&prob, o, NULL, NULL, NULL, &r, err, sizeof err);
  rr_model_destroy(m);
  if (st != RR_OK) {
    fprintf(stderr, "bench_plan: %s: %s\n", p->source, err);
    return -1;
  }
  s->wall = r.wall_time;
  s->sims = r.simulations;
  s->rhs = r.rhs_evaluations;
  s->iters = r.iterations;
  s->status = r.status;
  s->obj = r.objective;
  rr_plan_result_free(&r);
  return 0;
}

/* medians over reps of the k-th variant (samples laid out [rep][variant]) */
static void summarize(const Sample *s, int reps, int nvar, int k, Sample *out) {
  double *w = malloc((size_t)reps * sizeof(double)), *x = malloc((size_t)reps * sizeof(double));
  double *y = malloc((size_t)reps * sizeof(double)), *it = malloc((size_t)reps * sizeof(double));
  int reached = 1;
  for (int r = 0; r < reps; r++) {
    const Sample *q = &s[r * nvar + k];
    w[r] = q->wall;
    x[r] = q->sims;
    y[r] = (double)q->rhs;
    it[r] = q->iters;
    reached &= q->status == RR_PLAN_REACHED;
  }
  out->wall = median(w, reps);
  out->sims = median(x, reps);
  out->rhs = (long)median(y, reps);
  out->iters = (int)median(it, reps);
  out->status = reached ? RR_PLAN_REACHED : RR_PLAN_NOT_REACHED;
  free(w);
  free(x);
  free(y);
  free(it);
}

static void row(const char *label, const Sample *s) {
  printf("| %-32s | %8.3f | %5d | %8.1f | %10ld | %-11s |\n", label, s->wall, s->iters, s->sims,
         s->rhs, s->status == RR_PLAN_REACHED ? "reached" : "NOT reached");
}

static double now(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* median wall time of one whole-horizon run of the problem's gait at the
 * planner's iteration tolerance, without (ns = 0) or with ns = 4 gait
 * parameter sensitivities (single shooting's directions) */
static double horizon_run(const rr_Problem *p, int ns, int reps) {
  char err[512];
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  rr_SimOptions so = rr_default_sim_options();
  so.rtol = p->plan.rtol;
  so.atol = p->plan.atol;
  so.max_steps = 500000;
  rr_Sim *sim = rr_sim_create(m, &so, err, sizeof err);
  rr_Gait g = rr_gait_constant(&p->gait, p->phase0);
  double y[2 * (RR_MAX_LINKS + 2)], S0[4 * 2 * (RR_MAX_LINKS + 2)], dp[16], t[32];
  int nx = rr_model_nstates(m);
  memset(S0, 0, sizeof S0);
  memset(dp, 0, sizeof dp);
  for (int k = 0; k < 4; k++) dp[k * 4 + k] = 1.0;
  if (reps > 32) reps = 32;
  for (int r = 0; r < reps; r++) {
    rr_initial_state(m, &g, 0, p->head, p->nominal_rates, y, err, sizeof err);
    rr_sim_set_sensitivities(sim, ns, S0, dp, 4, 0);
    double t0 = now();
    rr_sim_reset(sim, 0, y, &g);
    rr_sim_advance(sim, p->plan.horizon, y);
    t[r] = now() - t0;
  }
  (void)nx;
  rr_sim_destroy(sim);
  rr_model_destroy(m);
  return median(t, reps);
}

static int load(const char *path, rr_Problem **p) {
  rr_ProblemError e;
  if (rr_problem_load(path, NULL, 0, p, &e) != RR_OK) {
    fprintf(stderr, "bench_plan: %s\n", e.message);
    return -1;
  }
  return 0;
}

int main(int argc, char **argv) {
  int reps = 5, first = 1, sweep_only = 0;
  if (argc > first + 1 && strcmp(argv[first], "--reps") == 0) {
    reps = atoi(argv[first + 1]);
    first += 2;
  }
  if (argc > first && strcmp(argv[first], "--sweep") == 0) {
    sweep_only = 1;
    first++;
  }
  if (reps < 1) reps = 1;
  static const char *defaults[] = {ROOTLESS_SOURCE_DIR "/problems/forward.yaml",
                                   ROOTLESS_SOURCE_DIR "/problems/turn.yaml",
                                   ROOTLESS_SOURCE_DIR "/problems/sidestep.yaml"};
  const char *files[64];
  int nfiles = 0;
  for (int i = first; i < argc && nfiles < 64; i++) files[nfiles++] = argv[i];
  if (nfiles == 0)
    for (int i = 0; i < 3; i++) files[nfiles++] = defaults[i];

  if (!sweep_only) {
    printf("## Sensitivities against finite differences (medians of %d runs, taken in turn)\n\n", reps);
    printf("| problem, derivatives               | wall (s) | iters | sims     | RHS evals  | status      |\n");
    printf("|----------------------------------|----------|-------|----------|------------|-------------|\n");
    double ratio_wall[64], ratio_rhs[64];
    for (int f = 0; f < nfiles && f < 64; f++) {
      rr_Problem *p;
      if (load(files[f], &p) != 0) return 2;
      Sample *s = calloc((size_t)(2 * reps), sizeof(Sample));
      for (int r = 0; r < reps; r++)
        for (int k = 0; k < 2; k++) {
          rr_PlanOptions o = p->plan;
          o.derivatives = k ? RR_DERIVATIVES_DIFFERENCES : RR_DERIVATIVES_SENSITIVITIES;
          if (plan_once(p, &o, &s[r * 2 + k]) != 0) return 3;
        }
      Sample a, b;
      summarize(s, reps, 2, 0, &a);
      summarize(s, reps, 2, 1, &b);
      char label[80];
      snprintf(label, sizeof label, "%s, sensitivities", p->name);
      row(label, &a);
      snprintf(label, sizeof label, "%s, differences", p->name);
      row(label, &b);
      ratio_wall[f] = b.wall / a.wall;
      ratio_rhs[f] = (double)b.rhs / (double)a.rhs;
      free(s);
      rr_problem_free(p);
    }
    printf("\n| problem | differences / sensitivities: wall | RHS evaluations |\n|---|---|---|\n");
    for (int f = 0; f < nfiles && f < 64; f++)
      printf("| %s | %.2f | %.2f |\n", files[f], ratio_wall[f], ratio_rhs[f]);

    /* what a plan's time is made of */
    printf("\n## One horizon of each problem's initial gait at the planner's tolerance (medians of 9)\n\n");
    printf("| problem | plain run (s) | with 4 gait-parameter sensitivities (s) | ratio |\n|---|---|---|---|\n");
    for (int f = 0; f < nfiles && f < 64; f++) {
      rr_Problem *q;
      if (load(files[f], &q) != 0) return 2;
      double a = horizon_run(q, 0, 9), b = horizon_run(q, 4, 9);
      printf("| %s | %.4f | %.4f | %.1f |\n", q->name, a, b, b / a);
      rr_problem_free(q);
    }

  }

  /* the first two problems over 1 .. 10 shooting segments */
  static const int segs[] = {1, 2, 3, 5, 10};
  const int nseg = (int)(sizeof segs / sizeof segs[0]);
  for (int f = 0; f < 2 && f < nfiles; f++) {
    rr_Problem *p;
    if (load(files[f], &p) != 0) return 2;
    printf("\n## %s over shooting segments (sensitivities, medians of %d runs)\n\n", p->name,
           reps);
    printf("| segments                         | wall (s) | iters | sims     | RHS evals  | status      | objective |\n");
    printf("|----------------------------------|----------|-------|----------|------------|-------------|-----------|\n");
    Sample *s = calloc((size_t)(nseg * reps), sizeof(Sample));
    for (int r = 0; r < reps; r++)
      for (int k = 0; k < nseg; k++) {
        rr_PlanOptions o = p->plan;
        o.segments = segs[k];
        if (plan_once(p, &o, &s[r * nseg + k]) != 0) return 3;
      }
    for (int k = 0; k < nseg; k++) {
      Sample a;
      summarize(s, reps, nseg, k, &a);
      printf("| %-32d | %8.3f | %5d | %8.1f | %10ld | %-11s | %9.4f |\n", segs[k], a.wall,
             a.iters, a.sims, a.rhs, a.status == RR_PLAN_REACHED ? "reached" : "NOT reached",
             s[k].obj);
    }
    free(s);
    rr_problem_free(p);
  }
  return 0;
}
