/* test_run.c: the sampled run in memory (src/run.c, rootless/run.h) and the
 * trajectory columns (src/trajectory_csv.c, rootless/trajectory.h): the
 * callback and the array see the same samples as the CSV, the callback and
 * the interrupt flag stop a run (also between output times too close for the
 * right-hand side to run), and the plan input of a loaded problem. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rootless/problem.h"
#include "rootless/run.h"
#include "rootless/trajectory.h"

static rr_Problem *load(const char *name, const char *const *set, int nset) {
  char path[1024];
  const char *src = getenv("ROOTLESS_SOURCE_DIR");
  snprintf(path, sizeof path, "%s/problems/%s", src ? src : ".", name);
  rr_Problem *p = NULL;
  rr_ProblemError err;
  rr_Status st = rr_problem_load(path, set, nset, &p, &err);
  if (st != RR_OK) fail_msg("%s", err.message);
  return p;
}

/* the CSV header, split at commas, is the list of column names */
static void test_columns_are_the_csv_header(void **state) {
  (void)state;
  for (int nj = 1; nj <= 12; nj += 11) {
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(rr_csv_header(f, nj), RR_OK);
    rewind(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    line[strcspn(line, "\n")] = '\0';
    int i = 0;
    for (char *save = NULL, *tok = strtok_r(line, ",", &save); tok; tok = strtok_r(NULL, ",", &save), i++) {
      char name[16];
      assert_int_equal(rr_trajectory_column_name(nj, i, name, sizeof name), RR_OK);
      assert_string_equal(name, tok);
    }
    assert_int_equal(i, rr_trajectory_ncols(nj));
    assert_int_equal(rr_trajectory_ncols(nj), 3 * nj + 24);
    char name[16];
    assert_int_equal(rr_trajectory_column_name(nj, i, name, sizeof name), RR_ERR_INPUT);
    assert_int_equal(rr_trajectory_column_name(nj, -1, name, sizeof name), RR_ERR_INPUT);
  }
}

static void test_nsamples(void **state) {
  (void)state;
  assert_int_equal(rr_run_nsamples(10.0, 0.01), 1001);
  assert_int_equal(rr_run_nsamples(1.0, 0.3), 5); /* 0, 0.3, 0.6, 0.9, 1 */
  assert_int_equal(rr_run_nsamples(1.0, 1.0), 2);
  assert_int_equal(rr_run_nsamples(0.0, 1.0), 0);
  assert_int_equal(rr_run_nsamples(1.0, NAN), 0);
  assert_int_equal(rr_run_nsamples(1e300, 1e-300), -1);
}

/* Every sample of a callback run, as rows, and the state */
typedef struct Collect {
  double *rows;
  int nj, ncols;
  long n, cap;
  long stop_at;                   /* return 1 at this sample (-1: never) */
  volatile sig_atomic_t *flag;    /* set at sample flag_at, as a signal handler would */
  long flag_at;
} Collect;

static int collect(const rr_Observation *o, const double *y, void *user) {
  (void)y;
  Collect *c = user;
  if (c->rows && c->n < c->cap)
    assert_int_equal(rr_trajectory_fill_row(o, c->nj, c->rows + c->n * c->ncols, NULL, 0), RR_OK);
  if (c->flag && c->n == c->flag_at) *c->flag = 1;
  return c->n++ == c->stop_at;
}

/* the array, the callback and the CSV writer hold the same numbers */
static void test_array_equals_callback_and_csv(void **state) {
  (void)state;
  const char *set[] = {"simulation.duration=0.5", "simulation.output_step=0.05"};
  rr_Problem *p = load("paper-8r.yaml", set, 2);
  const int nj = p->links - 1, nc = rr_trajectory_ncols(nj);
  long n = rr_problem_nsamples(p, NULL);
  assert_int_equal(n, 11);
  double *a = calloc((size_t)(n * nc), sizeof(double)), *b = calloc((size_t)(n * nc), sizeof(double));
  rr_RunResult ra, rb;
  assert_int_equal(rr_problem_simulate(p, NULL, a, n, NULL, NULL, NULL, &ra), RR_OK);
  assert_int_equal(ra.samples, n);
  assert_true(ra.t_end == 0.5);
  assert_true(a[0] == 0.0 && a[(n - 1) * nc] == 0.5);
  assert_true(ra.quad[RR_QUAD_EFFORT] > 0 && ra.stats.steps > 0);
  Collect c = {b, nj, nc, 0, n, -1, NULL, 0};
  assert_int_equal(rr_problem_run(p, NULL, collect, &c, NULL, &rb), RR_OK);
  assert_int_equal(c.n, n);
  assert_memory_equal(a, b, (size_t)(n * nc) * sizeof(double));
  assert_memory_equal(ra.quad, rb.quad, sizeof ra.quad);
  /* one row short is refused before any work */
  assert_int_equal(rr_problem_simulate(p, NULL, a, n - 1, NULL, NULL, NULL, &ra), RR_ERR_INPUT);
  assert_non_null(strstr(ra.message, "holds 10 rows"));
  free(a);
  free(b);
  rr_problem_free(p);
}

/* the callback's nonzero return ends the run right there */
static void test_callback_stops(void **state) {
  (void)state;
  rr_Problem *p = load("turn.yaml", NULL, 0);
  Collect c = {NULL, p->links - 1, 0, 0, 0, 3, NULL, 0};
  rr_RunResult r;
  assert_int_equal(rr_problem_run(p, NULL, collect, &c, NULL, &r), RR_ERR_INTERRUPTED);
  assert_int_equal(c.n, 4);
  assert_int_equal(r.samples, 4);
  assert_true(fabs(r.t_end - 0.03) < 1e-15);
  assert_non_null(strstr(r.message, "stopped by the sample callback"));
  rr_problem_free(p);
}

/* issue 12.8: output steps so close that CVODES interpolates between them
 * without a right-hand side; the flag must still stop the run at once
 * (before, all 10^7 samples were delivered) */
static void test_interrupt_between_close_outputs(void **state) {
  (void)state;
  const char *set[] = {"simulation.duration=1e-9", "simulation.output_step=1e-16"};
  rr_Problem *p = load("turn.yaml", set, 2);
  assert_int_equal(rr_problem_nsamples(p, NULL), 10000001);
  volatile sig_atomic_t flag = 0;
  Collect c = {NULL, p->links - 1, 0, 0, 0, -1, &flag, 1000};
  rr_RunResult r;
  assert_int_equal(rr_problem_run(p, NULL, collect, &c, &flag, &r), RR_ERR_INTERRUPTED);
  assert_int_equal(c.n, 1001);
  assert_non_null(strstr(r.message, "interrupted at t = "));
  rr_problem_free(p);
}

/* a model and gait built in code, and the plan input of a loaded problem */
static void test_model_in_code_and_plan_input(void **state) {
  (void)state;
  rr_Problem *p = load("turn.yaml", NULL, 0);
  char err[256];
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  assert_non_null(m);
  rr_Gait g = rr_gait_constant(&p->gait, p->phase0);
  rr_SimOptions o = p->sim;
  o.duration = 0.2;
  Collect c = {NULL, p->links - 1, 0, 0, 0, -1, NULL, 0};
  rr_RunResult r;
  assert_int_equal(rr_run(m, &g, &o, p->head, p->nominal_rates, collect, &c, NULL, &r), RR_OK);
  assert_int_equal(c.n, 21);
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  assert_ptr_equal(prob.model, m);
  assert_memory_equal(&prob.gait, &p->gait, sizeof prob.gait);
  assert_true(prob.phase0 == p->phase0);
  assert_memory_equal(prob.head, p->head, sizeof prob.head);
  assert_int_equal(prob.nominal_rates, p->nominal_rates);
  /* field by field: the struct has padding */
  assert_memory_equal(prob.target.pose, p->target.pose, sizeof prob.target.pose);
  assert_int_equal(prob.target.point, p->target.point);
  assert_true(prob.target.tol_position == p->target.tol_position);
  assert_true(prob.target.tol_heading == p->target.tol_heading);
  assert_null(prob.warm_params);
  assert_int_equal(prob.warm_nnodes, 0);
  rr_model_destroy(m);
  rr_problem_free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_columns_are_the_csv_header),
      cmocka_unit_test(test_nsamples),
      cmocka_unit_test(test_array_equals_callback_and_csv),
      cmocka_unit_test(test_callback_stops),
      cmocka_unit_test(test_interrupt_between_close_outputs),
      cmocka_unit_test(test_model_in_code_and_plan_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
