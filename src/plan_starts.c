/* plan_starts.c: several initial guesses of one plan at once, each in its own
 * worker process.
 *
 * Ipopt's linear solver MUMPS is not thread-safe (coin-or/Ipopt#733), so the
 * starts cannot share a process; a forked worker solves one start and sends
 * its result back through a pipe. This is the library's one POSIX file. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plan_impl.h"

/* the fixed part of a result (its arrays zeroed), then nnodes entries of
 * params, times, phases */
static int write_all(int fd, const void *buf, size_t n) {
  const char *p = buf;
  while (n > 0) {
    ssize_t k = write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k;
    n -= (size_t)k;
  }
  return 0;
}

static int read_all(int fd, void *buf, size_t n) {
  char *p = buf;
  while (n > 0) {
    ssize_t k = read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k;
    n -= (size_t)k;
  }
  return 0;
}

static int send_result(int fd, rr_Status st, const rr_PlanResult *r) {
  rr_PlanResult head = *r;
  head.params = NULL;
  head.times = head.phases = NULL;
  if (write_all(fd, &st, sizeof st) || write_all(fd, &head, sizeof head)) return -1;
  size_t n = (size_t)(r->params ? r->nnodes : 0);
  if (n && (write_all(fd, r->params, n * sizeof *r->params) ||
            write_all(fd, r->times, n * sizeof *r->times) ||
            write_all(fd, r->phases, n * sizeof *r->phases)))
    return -1;
  return 0;
}

static int receive_result(int fd, rr_Status *st, rr_PlanResult *r) {
  if (read_all(fd, st, sizeof *st) || read_all(fd, r, sizeof *r)) return -1;
  r->params = NULL;
  r->times = r->phases = NULL;
  size_t n = (size_t)(r->nnodes > 0 ? r->nnodes : 0);
  if (n == 0) return 0;
  r->params = malloc(n * sizeof *r->params);
  r->times = malloc(n * sizeof *r->times);
  r->phases = malloc(n * sizeof *r->phases);
  if (!r->params || !r->times || !r->phases || read_all(fd, r->params, n * sizeof *r->params) ||
      read_all(fd, r->times, n * sizeof *r->times) || read_all(fd, r->phases, n * sizeof *r->phases)) {
    rr_plan_result_free(r);
    return -1;
  }
  return 0;
}

rr_Status rr__plan_starts_parallel(int starts, int workers, rr__PlanStartFn fn, void *ctx,
                                   rr_PlanResult *results, rr_Status *status) {
  typedef struct Worker {
    pid_t pid;
    int fd, start;
  } Worker;
  Worker *w = calloc((size_t)workers, sizeof *w);
  if (!w) return RR_ERR_MEMORY;
  int next = 0, running = 0, stopping = 0;
  rr_Status overall = RR_OK;
  fflush(NULL); /* no buffered output is written twice */
  while (next < starts || running > 0) {
    /* fill the free slots */
    for (int s = 0; s < workers && next < starts && !stopping; s++) {
      if (w[s].pid > 0) continue;
      int fds[2];
      if (pipe(fds) != 0) {
        overall = RR_ERR_MEMORY;
        break;
      }
      pid_t pid = fork();
      if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        overall = RR_ERR_MEMORY;
        break;
      }
      if (pid == 0) { /* the worker: one start, its result, and out */
        close(fds[0]);
        rr_PlanResult r;
        memset(&r, 0, sizeof r);
        r.jacobian_check = -1;
        rr_Status st = fn(ctx, next, &r);
        int bad = send_result(fds[1], st, &r);
        close(fds[1]);
        fflush(NULL);
        _exit(bad ? 1 : 0);
      }
      close(fds[1]);
      w[s] = (Worker){pid, fds[0], next++};
      running++;
    }
    if (overall != RR_OK && running == 0) break;
    /* collect one finished worker (its pipe holds its whole result) */
    int wstatus = 0;
    pid_t done = waitpid(-1, &wstatus, 0);
    if (done < 0) {
      if (errno != EINTR) break;
      /* a caught signal (the CLI's SIGINT/SIGTERM handler) reached this
       * process only (kill PID, not the group): pass it on as SIGTERM, whose
       * inherited handler stops each worker's start, and start no more */
      stopping = 1;
      for (int s = 0; s < workers; s++)
        if (w[s].pid > 0) kill(w[s].pid, SIGTERM);
      continue;
    }
    for (int s = 0; s < workers; s++) {
      if (w[s].pid != done) continue;
      int k = w[s].start;
      memset(&results[k], 0, sizeof results[k]);
      if (!WIFEXITED(wstatus) || receive_result(w[s].fd, &status[k], &results[k]) != 0) {
        status[k] = RR_OK;
        results[k].status = RR_PLAN_FAILED;
        results[k].start = k;
        snprintf(results[k].message, sizeof results[k].message,
                 "start %d: its worker process ended abnormally", k);
      }
      close(w[s].fd);
      w[s].pid = 0;
      running--;
    }
  }
  free(w);
  return overall;
}
