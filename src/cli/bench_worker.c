/* bench_worker.c: one plan of `rootless bench`, in a process of its own
 * (Ipopt's MUMPS is not known to be thread-safe, NLopt's random generator
 * is global, and a crash costs one run, not the bench). The worker prints
 * one row on standard output:
 *
 *   ROW status position_error heading_error objective wall_time iterations
 *       simulations rhs_evaluations solver_status          (tab-separated)
 *
 * and, with --json, writes the full plan result (rootless plan's JSON). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/bench.h"
#include "rootless/result.h"

void rr_bench_solver_stem(const char *solver, char *out, size_t len) {
  snprintf(out, len, "%s", solver);
  for (char *c = out; *c; c++)
    if (*c == ':' || *c == '/') *c = '-';
}

static int write_json(const rr_PlanResult *r, const rr_Problem *p, const char *path) {
  char err[512];
  rr_AtomicFile af;
  if (rr_atomic_open(&af, path, err, sizeof err) != 0) {
    rr_cli_error("bench", "--json: %s", err);
    return -1;
  }
  if (rr_result_write_json(r, p, 0, af.f) != RR_OK || rr_atomic_commit(&af, err, sizeof err) != 0) {
    rr_cli_error("bench", "--json: %s", err);
    rr_atomic_abort(&af);
    return -1;
  }
  return 0;
}

typedef struct WorkerArgs {
  const char *problem, *solver, *json;
  const char **sets;
  int nsets;
} WorkerArgs;

static int worker_args(int argc, char **argv, WorkerArgs *w) {
  memset(w, 0, sizeof *w);
  w->sets = calloc((size_t)argc + 2, sizeof(char *));
  if (!w->sets) return RR_EXIT_INTERNAL;
  for (int i = 1; i < argc; i++) {
    int more = i + 1 < argc;
    if (!strcmp(argv[i], "--solver") && more) w->solver = argv[++i];
    else if (!strcmp(argv[i], "--json") && more) w->json = argv[++i];
    else if (!strcmp(argv[i], "--set") && more) w->sets[w->nsets++] = argv[++i];
    else if (argv[i][0] != '-' && !w->problem) w->problem = argv[i];
    else {
      rr_cli_error("bench", "--worker: unexpected argument '%s'", argv[i]);
      return RR_EXIT_INPUT;
    }
  }
  if (!w->problem || !w->solver) {
    rr_cli_error("bench", "--worker needs PROBLEM.yaml and --solver S");
    return RR_EXIT_INPUT;
  }
  return -1;
}

static int plan_and_report(const rr_Problem *p, const WorkerArgs *w) {
  char err[1024] = "";
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  if (!m) {
    rr_cli_error("bench", "%s: %s", p->source, err);
    return RR_EXIT_INPUT;
  }
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  rr_PlanResult r;
  memset(&r, 0, sizeof r);
  rr_Status st = rr_plan(&prob, &p->plan, NULL, NULL, &rr_cli_interrupted, &r, err, sizeof err);
  int code = RR_EXIT_OK;
  if (st != RR_OK) {
    if (st != RR_ERR_INTERRUPTED) rr_cli_error("bench", "%s with %s: %s", p->source, w->solver, err);
    code = rr_cli_exit_code(st);
  } else {
    if (w->json && write_json(&r, p, w->json) != 0) code = RR_EXIT_INPUT;
    printf("ROW\t%s\t%.17g\t%.17g\t%.17g\t%.17g\t%d\t%.17g\t%ld\t%s\n", rr_plan_status_str(r.status),
           r.err_position, r.err_heading, r.objective, r.wall_time, r.iterations, r.simulations,
           r.rhs_evaluations, r.solver_status[0] ? r.solver_status : "-");
    if (fflush(stdout) != 0) code = RR_EXIT_INTERNAL;
  }
  rr_plan_result_free(&r);
  rr_model_destroy(m);
  return code;
}

int rr_bench_worker(int argc, char **argv) {
  WorkerArgs w;
  int code = worker_args(argc, argv, &w);
  if (code >= 0) {
    free(w.sets);
    return code;
  }
  /* the solver as one more override, quoted: a YAML flow scalar */
  char solver_set[96];
  snprintf(solver_set, sizeof solver_set, "plan.solver=\"%.60s\"", w.solver);
  w.sets[w.nsets++] = solver_set;
  rr_CommonArgs a = {w.problem, w.sets, w.nsets, 1, NULL};
  rr_Problem *p = rr_cli_load_problem("bench", &a, &code);
  if (p) {
    code = plan_and_report(p, &w);
    rr_problem_free(p);
  }
  free(w.sets);
  return code;
}

/* --- the parent's side --------------------------------------------------------- */

static int field_double(const char *s, double *v) {
  if (!strcmp(s, "nan") || !strcmp(s, "-nan")) {
    *v = NAN;
    return 0;
  }
  return rr_cli_parse_double(s, v);
}

int rr_bench_parse_row(const char *line, rr_BenchRun *r) {
  char buf[1024], *save = NULL, *f[10];
  if (strlen(line) >= sizeof buf) return -1;
  snprintf(buf, sizeof buf, "%s", line);
  buf[strcspn(buf, "\r\n")] = '\0';
  int n = 0;
  for (char *t = strtok_r(buf, "\t", &save); t && n < 10; t = strtok_r(NULL, "\t", &save)) f[n++] = t;
  if (n != 10 || strcmp(f[0], "ROW") != 0) return -1;
  static const char *known[] = {"reached", "not_reached", "infeasible", "failed"};
  int ok = 0;
  for (int i = 0; i < 4; i++) ok |= !strcmp(f[1], known[i]);
  double it = 0, rhs = 0;
  if (!ok || field_double(f[2], &r->position_error) || field_double(f[3], &r->heading_error) ||
      field_double(f[4], &r->objective) || field_double(f[5], &r->wall_time) ||
      field_double(f[6], &it) || field_double(f[7], &r->simulations) || field_double(f[8], &rhs))
    return -1;
  snprintf(r->status, sizeof r->status, "%s", f[1]);
  r->iterations = (long)it;
  r->rhs_evaluations = (long)rhs;
  snprintf(r->solver_status, sizeof r->solver_status, "%s", f[9]);
  r->have_row = 1;
  return 0;
}
