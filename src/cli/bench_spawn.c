/* bench_spawn.c: the bench's runs as worker processes, b->jobs at a time,
 * on the worker pool (pool.c).
 *
 * Each run is a process forked by the pool that execs `rootless bench
 * --worker PROBLEM --solver S`: its standard output (one row) goes to the
 * pool's socket, taken whole when it ends, its standard error to
 * WORK/runs/NAME.SOLVER.log (removed when empty), and the first repeat
 * writes WORK/runs/NAME.SOLVER.json, WORK being the run directory under
 * construction (cmd_bench.c). The pool stops runs past --timeout (SIGTERM,
 * then SIGKILL 5 s later), and on SIGINT/SIGTERM stops them all; a worker
 * dies with the bench (PR_SET_PDEATHSIG survives the exec). */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/bench.h"
#include "pool.h"

#define KILL_GRACE 5.0 /* s between SIGTERM and SIGKILL */

typedef struct Exec {
  rr_Bench *b;
  int next, done; /* runs handed out, and finished */
  rr_Progress pg;
} Exec;

/* DIR/runs/NAME.SOLVER[.repK].EXT under dir (the run directory being built,
 * or where it will be) */
static void run_path(const rr_Bench *b, const char *dir, const rr_BenchRun *r, const char *ext,
                     char *out, size_t len) {
  char stem[64], rep[16] = "";
  rr_bench_solver_stem(b->solvers[r->solver], stem, sizeof stem);
  if (r->rep > 0) snprintf(rep, sizeof rep, ".rep%d", r->rep + 1);
  snprintf(out, len, "%s/runs/%s.%s%s.%s", dir, b->problems[r->problem].name, stem, rep, ext);
}

static void free_argv(char **argv) {
  for (int i = 0; argv && argv[i]; i++) free(argv[i]);
  free(argv);
}

/* the worker's command line (NULL-terminated, each entry owned) */
static char **worker_argv(const rr_Bench *b, const rr_BenchRun *r, const char *json) {
  char **argv = calloc(2 * (size_t)b->nsets + 10, sizeof(char *));
  if (!argv) return NULL;
  int n = 0;
  argv[n++] = strdup(b->self);
  argv[n++] = strdup("bench");
  argv[n++] = strdup("--worker");
  argv[n++] = strdup(b->problems[r->problem].path);
  argv[n++] = strdup("--solver");
  argv[n++] = strdup(b->solvers[r->solver]);
  if (r->rep == 0) {
    argv[n++] = strdup("--json");
    argv[n++] = strdup(json);
  }
  for (int i = 0; i < b->nsets; i++) {
    argv[n++] = strdup("--set");
    argv[n++] = strdup(b->sets[i]);
  }
  for (int i = 0; i < n; i++)
    if (!argv[i]) {
      for (int k = i + 1; k < n; k++) free(argv[k]);
      argv[i] = NULL;
      free_argv(argv);
      return NULL;
    }
  return argv;
}

/* In the forked worker: standard input from /dev/null, output to the pool's
 * socket (the row), errors to the log, and exec `rootless bench --worker`. */
static void exec_run(void *state, long job, rr_PoolChannel *ch) {
  const Exec *e = state;
  const rr_Bench *b = e->b;
  const rr_BenchRun *r = &b->runs[job];
  char json[4400], log[4400];
  run_path(b, b->work, r, "json", json, sizeof json);
  run_path(b, b->work, r, "log", log, sizeof log);
  char **argv = worker_argv(b, r, json);
  int in = open("/dev/null", O_RDONLY), errfd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!argv || in < 0 || errfd < 0 || dup2(in, 0) < 0 || dup2(rr_pool_channel_fd(ch), 1) < 0 ||
      dup2(errfd, 2) < 0)
    _exit(RR_EXIT_INTERNAL);
  execv(b->self, argv);
  dprintf(2, "rootless bench: cannot run %s: %s\n", b->self, strerror(errno));
  _exit(RR_EXIT_INTERNAL);
}

static long next_run(void *user) {
  Exec *e = user;
  rr_Bench *b = e->b;
  if (e->next >= b->nruns || rr_cli_interrupted) return -1;
  rr_BenchRun *r = &b->runs[e->next];
  r->state = RR_RUN_RUNNING;
  r->started = rr_cli_now();
  return e->next++;
}

/* the worker's row, its exit, and its log (kept only when it says something) */
static void finish_run(const rr_Bench *b, rr_BenchRun *r, const rr_PoolOutcome *o) {
  char buf[2048], log[4400], shown[4400];
  size_t len = o->data ? (o->len < sizeof buf - 1 ? o->len : sizeof buf - 1) : 0;
  if (len) memcpy(buf, o->data, len);
  buf[len] = '\0';
  r->state = RR_RUN_DONE;
  int wstatus = o->wstatus;
  r->exit_code = o->start_error ? RR_EXIT_INTERNAL : WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  run_path(b, b->work, r, "log", log, sizeof log);
  run_path(b, b->out, r, "log", shown, sizeof shown); /* where it will be */
  if (!o->start_error && r->exit_code == 0 && rr_bench_parse_row(buf, r) == 0) {
    struct stat sb;
    if (stat(log, &sb) == 0 && sb.st_size == 0) remove(log);
    return;
  }
  r->have_row = 0;
  r->wall_time = o->elapsed;
  r->term_sent = o->stopped || o->timed_out;
  /* stopped by the user (SIGINT/SIGTERM to the bench, which passed it on, or
   * to its whole process group): not a failure of the run */
  int stopped = !o->timed_out && (o->stopped || rr_cli_interrupted);
  snprintf(r->status, sizeof r->status, "%s", stopped ? "stopped" : "failed");
  if (stopped) r->term_sent = 1;
  if (o->start_error)
    snprintf(r->note, sizeof r->note, "cannot start a worker: %s", strerror(o->start_error));
  else if (o->timed_out)
    snprintf(r->note, sizeof r->note, "timed out after %.3g s (--timeout)", b->timeout);
  else if (stopped)
    snprintf(r->note, sizeof r->note, "stopped by an interrupt after %.1f s", o->elapsed);
  else if (WIFSIGNALED(wstatus))
    snprintf(r->note, sizeof r->note, "the worker died of signal %d (see %.80s)", WTERMSIG(wstatus), shown);
  else
    snprintf(r->note, sizeof r->note, "the worker exited with %d (see %.80s)", r->exit_code, shown);
}

static void announce(const rr_Bench *b, const rr_BenchRun *r, int done, rr_Progress *pg) {
  if (b->quiet) return;
  rr_progress_end(pg);
  const rr_BenchProblem *p = &b->problems[r->problem];
  char rep[16] = "";
  if (b->repeat > 1) snprintf(rep, sizeof rep, " #%d", r->rep + 1);
  fprintf(stderr, "rootless bench: [%*d/%d] problem %2d of %d  %-30s %-17s %-11s %8.2f s%s%s%s\n",
          b->nruns >= 100 ? 3 : 2, done, b->nruns, p->ordinal, b->nrunnable, p->name,
          b->solvers[r->solver], r->status, r->wall_time, rep, r->note[0] ? "  " : "", r->note);
}

/* the progress line: runs finished of the total, how many are running now,
 * and the longest-running one (finished and running are counted apart:
 * "run 3 of 4" at 75% read as if the third were still going) */
static void show_progress(const rr_Bench *b, int done, rr_Progress *pg) {
  const rr_BenchRun *oldest = NULL;
  int running = 0;
  for (int i = 0; i < b->nruns; i++)
    if (b->runs[i].state == RR_RUN_RUNNING) {
      running++;
      if (!oldest || b->runs[i].started < oldest->started) oldest = &b->runs[i];
    }
  char detail[256];
  int at = snprintf(detail, sizeof detail, "%d of %d runs finished, %d running", done, b->nruns,
                    running);
  if (oldest && at > 0 && (size_t)at < sizeof detail)
    snprintf(detail + at, sizeof detail - (size_t)at, " (%s%s: problem %d of %d, %s %s)",
             running > 1 ? "longest " : "", running > 1 ? "running" : "now",
             b->problems[oldest->problem].ordinal, b->nrunnable, b->problems[oldest->problem].name,
             b->solvers[oldest->solver]);
  rr_progress_update(pg, (double)done / (b->nruns > 0 ? b->nruns : 1), detail);
}

static void run_done(void *user, const rr_PoolOutcome *o) {
  Exec *e = user;
  rr_BenchRun *r = &e->b->runs[o->job];
  finish_run(e->b, r, o);
  announce(e->b, r, ++e->done, &e->pg);
}

int rr_bench_execute(rr_Bench *b) {
  Exec e = {b, 0, 0, {0}};
  rr_progress_start(&e.pg, "rootless bench:", b->quiet);
  rr_PoolConfig c;
  memset(&c, 0, sizeof c);
  c.kind = RR_POOL_PROCESSES;
  c.workers = b->jobs;
  c.depth = 0; /* a process for each run */
  c.raw = 1;   /* its standard output is the row */
  c.timeout = b->timeout;
  c.grace = KILL_GRACE;
  c.ctx = &e;
  c.job = exec_run;
  c.user = &e;
  c.next = next_run;
  c.done = run_done;
  char err[256];
  rr_Pool *p = rr_pool_create(&c, err, sizeof err);
  if (!p) {
    rr_cli_error("bench", "%s", err);
    return RR_EXIT_INTERNAL;
  }
  int stopping = 0;
  while (rr_pool_step(p, 100)) {
    if (rr_cli_interrupted && !stopping) {
      rr_pool_stop(p, 1); /* SIGTERM now, SIGKILL after the grace */
      stopping = 1;
    }
    show_progress(b, e.done, &e.pg);
  }
  rr_pool_destroy(p);
  rr_progress_end(&e.pg);
  return rr_cli_interrupted ? RR_EXIT_INTERRUPTED : 0;
}
