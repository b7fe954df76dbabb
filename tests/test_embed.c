/* test_embed.c: rr_plan with several starts (worker processes) inside a host
 * program that has a child process and a buffered stream of its own: the
 * child is left to the host (reaped by it, with its own exit status), the
 * progress callback runs in the host's process, the host's stream is not
 * flushed behind its back nor written twice, and the result is the one the
 * same starts give in one process. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "rootless/plan.h"
#include "test_util.h"

typedef struct Calls {
  int n, foreign; /* calls, and calls from another process */
  pid_t host;
} Calls;

static int count_call(const rr_PlanProgress *p, void *user) {
  Calls *c = user;
  (void)p;
  c->n++;
  if (getpid() != c->host) c->foreign++;
  return 0;
}

static void plan_two_starts(int threads, rr_PlanCallback cb, void *user, rr_PlanResult *r) {
  char err[512];
  rr_Model *m = tu_rod(RR_DRIVE_COMPLIANT, 1);
  rr_PlanProblem p;
  memset(&p, 0, sizeof p);
  p.model = m;
  p.gait = (rr_GaitParams){0.5, 6.0, -1.0, 0.05};
  p.phase0 = 0.3;
  p.target = rr_default_target();
  p.target.pose[0] = 0.05;
  p.target.pose[1] = 0.01;
  rr_PlanOptions o = rr_default_plan_options();
  o.horizon = 1.5;
  o.segments = 1;
  o.starts = 2;
  o.threads = threads; /* 2: the starts in two worker processes; 1: one after another here */
  rr_SolverOption few = {"max_iter", RR_OPT_INTEGER, 0, 4, ""};
  o.ipopt.n = 1;
  o.ipopt.items = &few;
  assert_int_equal(rr_plan(&p, &o, cb, user, NULL, r, err, sizeof err), RR_OK);
  rr_model_destroy(m);
}

static void test_host_child_left_alone(void **state) {
  (void)state;
  /* the host's own child: it ends at once, so a waitpid(-1) in the planner
   * would take its status */
  pid_t child = fork();
  assert_true(child >= 0);
  if (child == 0) _exit(42);
  /* and a buffered stream of the host, not flushed yet */
  char path[] = "/tmp/rootless-embed.XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  assert_non_null(f);
  assert_int_equal(setvbuf(f, NULL, _IOFBF, 4096), 0);
  fputs("host", f);

  Calls calls = {0, 0, getpid()};
  rr_PlanResult par, one;
  plan_two_starts(2, count_call, &calls, &par);

  /* the child is the host's to reap, with its status */
  int st = 0;
  assert_int_equal(waitpid(child, &st, 0), child);
  assert_true(WIFEXITED(st));
  assert_int_equal(WEXITSTATUS(st), 42);
  /* the planner left no other child behind */
  assert_int_equal(waitpid(-1, &st, WNOHANG), -1);
  /* the callback ran here, for both starts' iterations */
  assert_true(calls.n >= 2);
  assert_int_equal(calls.foreign, 0);
  /* the host's stream: untouched until the host flushes it, then once */
  struct stat sb;
  assert_int_equal(stat(path, &sb), 0);
  assert_int_equal((int)sb.st_size, 0);
  assert_int_equal(fclose(f), 0);
  assert_int_equal(stat(path, &sb), 0);
  assert_int_equal((int)sb.st_size, 4);
  unlink(path);

  /* the same starts in one process give the same plan, to the bit */
  Calls calls1 = {0, 0, getpid()};
  plan_two_starts(1, count_call, &calls1, &one);
  assert_int_equal(par.status, one.status);
  assert_int_equal(par.start, one.start);
  assert_int_equal(par.starts, one.starts);
  assert_int_equal(par.nnodes, one.nnodes);
  assert_memory_equal(par.params, one.params, (size_t)par.nnodes * sizeof *par.params);
  assert_memory_equal(par.reached, one.reached, sizeof par.reached);
  assert_true(par.objective == one.objective);
  assert_int_equal(calls.n, calls1.n);
  rr_plan_result_free(&par);
  rr_plan_result_free(&one);
}

/* a callback that asks to stop ends every start from the host */
static int stop_now(const rr_PlanProgress *p, void *user) {
  (void)p;
  (*(int *)user)++;
  return 1;
}

static void test_callback_stops_workers(void **state) {
  (void)state;
  int n = 0;
  rr_PlanResult r;
  plan_two_starts(2, stop_now, &n, &r);
  assert_int_equal(n, 2); /* one call per start: each stopped at its first report */
  assert_int_equal(r.iterations, 0);
  rr_plan_result_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_host_child_left_alone),
      cmocka_unit_test(test_callback_stops_workers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
