/* bench_spawn.c: the bench's runs as worker processes, b->jobs at a time.
 *
 * Each run is `rootless bench --worker PROBLEM --solver S` started with
 * posix_spawn: its standard output (one row) goes to a pipe read when it
 * ends, its standard error to OUT/runs/NAME.SOLVER.MODE.log (removed when
 * empty), and the first repeat writes OUT/runs/NAME.SOLVER.MODE.json. The
 * parent polls: it reaps finished workers, stops those past --timeout
 * (SIGTERM, then SIGKILL 5 s later), and on SIGINT/SIGTERM stops them all. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli/bench.h"

extern char **environ;

#define KILL_GRACE 5.0 /* s between SIGTERM and SIGKILL */
#define POLL_NS 20000000L

static void run_path(const rr_Bench *b, const rr_BenchRun *r, const char *ext, char *out,
                     size_t len) {
  char stem[64], rep[16] = "";
  rr_bench_solver_stem(b->solvers[r->solver], stem, sizeof stem);
  if (r->rep > 0) snprintf(rep, sizeof rep, ".rep%d", r->rep + 1);
  snprintf(out, len, "%s/runs/%s.%s.%s%s.%s", b->out, b->problems[r->problem].name, stem,
           rr_bench_mode_str(r->mode), rep, ext);
}

static void free_argv(char **argv) {
  for (int i = 0; argv && argv[i]; i++) free(argv[i]);
  free(argv);
}

/* the worker's command line (NULL-terminated, each entry owned) */
static char **worker_argv(const rr_Bench *b, const rr_BenchRun *r, const char *json) {
  char **argv = calloc(2 * (size_t)b->nsets + 14, sizeof(char *));
  if (!argv) return NULL;
  int n = 0;
  argv[n++] = strdup(b->self);
  argv[n++] = strdup("bench");
  argv[n++] = strdup("--worker");
  argv[n++] = strdup(b->problems[r->problem].path);
  argv[n++] = strdup("--solver");
  argv[n++] = strdup(b->solvers[r->solver]);
  char weight[32];
  snprintf(weight, sizeof weight, "%.17g", b->effort_weight);
  argv[n++] = strdup("--mode");
  argv[n++] = strdup(rr_bench_mode_str(r->mode));
  argv[n++] = strdup("--effort-weight");
  argv[n++] = strdup(weight);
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

static int spawn_run(rr_Bench *b, rr_BenchRun *r) {
  char json[4096], log[4096];
  run_path(b, r, "json", json, sizeof json);
  run_path(b, r, "log", log, sizeof log);
  char **argv = worker_argv(b, r, json);
  int pfd[2];
  if (!argv || pipe(pfd) != 0) {
    free_argv(argv);
    snprintf(r->note, sizeof r->note, "cannot start a worker: %s", strerror(errno));
    return -1;
  }
  fcntl(pfd[0], F_SETFD, FD_CLOEXEC);
  fcntl(pfd[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, pfd[1], 1);
  posix_spawn_file_actions_addopen(&fa, 2, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int e = posix_spawn(&r->pid, b->self, &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  free_argv(argv);
  close(pfd[1]);
  if (e != 0) {
    close(pfd[0]);
    snprintf(r->note, sizeof r->note, "cannot start a worker: %s", strerror(e));
    return -1;
  }
  r->fd = pfd[0];
  r->state = RR_RUN_RUNNING;
  r->started = rr_cli_now();
  return 0;
}

/* the worker's row, its exit, and its log (kept only when it says something) */
static void finish_run(const rr_Bench *b, rr_BenchRun *r, int wstatus) {
  char buf[2048], log[4096];
  size_t len = 0;
  ssize_t k;
  while (len + 1 < sizeof buf && (k = read(r->fd, buf + len, sizeof buf - 1 - len)) != 0) {
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) break;
    len += (size_t)k;
  }
  buf[len] = '\0';
  close(r->fd);
  r->state = RR_RUN_DONE;
  double elapsed = rr_cli_now() - r->started;
  r->exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  run_path(b, r, "log", log, sizeof log);
  if (r->exit_code == 0 && rr_bench_parse_row(buf, r) == 0) {
    struct stat sb;
    if (stat(log, &sb) == 0 && sb.st_size == 0) remove(log);
    return;
  }
  r->have_row = 0;
  snprintf(r->status, sizeof r->status, "failed");
  r->wall_time = elapsed;
  if (r->term_sent && !r->note[0])
    snprintf(r->note, sizeof r->note, "stopped after %.0f s", elapsed);
  else if (WIFSIGNALED(wstatus) && !r->note[0])
    snprintf(r->note, sizeof r->note, "the worker died of signal %d (see %.80s)", WTERMSIG(wstatus), log);
  else if (!r->note[0])
    snprintf(r->note, sizeof r->note, "the worker exited with %d (see %.80s)", r->exit_code, log);
}

static rr_BenchRun *running_pid(rr_Bench *b, pid_t pid) {
  for (int i = 0; i < b->nruns; i++)
    if (b->runs[i].state == RR_RUN_RUNNING && b->runs[i].pid == pid) return &b->runs[i];
  return NULL;
}

/* timeouts, and stopping everything on an interrupt */
static void police(rr_Bench *b, int stop_all) {
  double now = rr_cli_now();
  for (int i = 0; i < b->nruns; i++) {
    rr_BenchRun *r = &b->runs[i];
    if (r->state != RR_RUN_RUNNING) continue;
    int late = b->timeout > 0 && now - r->started > b->timeout;
    if (!r->term_sent && (late || stop_all)) {
      kill(r->pid, SIGTERM);
      r->term_sent = 1;
      r->term_time = now;
      if (late) snprintf(r->note, sizeof r->note, "timed out after %.3g s (--timeout)", b->timeout);
    } else if (r->term_sent == 1 && now - r->term_time > KILL_GRACE) {
      kill(r->pid, SIGKILL);
      r->term_sent = 2;
    }
  }
}

static void announce(const rr_Bench *b, const rr_BenchRun *r, int done, rr_Progress *pg) {
  if (b->quiet) return;
  rr_progress_end(pg);
  const rr_BenchProblem *p = &b->problems[r->problem];
  char rep[16] = "";
  if (b->repeat > 1) snprintf(rep, sizeof rep, " #%d", r->rep + 1);
  fprintf(stderr, "rootless bench: [%*d/%d] problem %2d of %d  %-30s %-17s %-6s %-11s %8.2f s%s%s%s\n",
          b->nruns >= 1000 ? 4 : b->nruns >= 100 ? 3 : 2, done, b->nruns, p->ordinal, b->nrunnable, p->name,
          b->solvers[r->solver], rr_bench_mode_str(r->mode), r->status, r->wall_time, rep, r->note[0] ? "  " : "", r->note);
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
    snprintf(detail + at, sizeof detail - (size_t)at, " (%s%s: problem %d of %d, %s %s %s)",
             running > 1 ? "longest " : "", running > 1 ? "running" : "now",
             b->problems[oldest->problem].ordinal, b->nrunnable, b->problems[oldest->problem].name,
             b->solvers[oldest->solver], rr_bench_mode_str(oldest->mode));
  rr_progress_update(pg, (double)done / (b->nruns > 0 ? b->nruns : 1), detail);
}

int rr_bench_execute(rr_Bench *b) {
  rr_Progress pg;
  rr_progress_start(&pg, "rootless bench:", b->quiet);
  int next = 0, running = 0, done = 0;
  const struct timespec pause = {0, POLL_NS};
  while (done < b->nruns) {
    int stop = rr_cli_interrupted != 0;
    while (!stop && running < b->jobs && next < b->nruns) {
      rr_BenchRun *r = &b->runs[next++];
      if (spawn_run(b, r) == 0) {
        running++;
        continue;
      }
      r->state = RR_RUN_DONE;
      snprintf(r->status, sizeof r->status, "failed");
      r->exit_code = RR_EXIT_INTERNAL;
      announce(b, r, ++done, &pg);
    }
    if (stop && running == 0) break;
    int wstatus;
    pid_t pid = waitpid(-1, &wstatus, WNOHANG);
    rr_BenchRun *r = pid > 0 ? running_pid(b, pid) : NULL;
    if (r) {
      finish_run(b, r, wstatus);
      running--;
      announce(b, r, ++done, &pg);
      continue;
    }
    police(b, stop);
    show_progress(b, done, &pg);
    nanosleep(&pause, NULL);
  }
  rr_progress_end(&pg);
  return rr_cli_interrupted ? RR_EXIT_INTERRUPTED : 0;
}
