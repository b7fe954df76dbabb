/* plan_starts.c: several initial guesses of one plan at once, each in a
 * worker process of its own (the pool, pool.c).
 *
 * Ipopt's linear solver MUMPS is not thread-safe (coin-or/Ipopt#733), so the
 * starts cannot share a process: a forked worker solves one start and sends
 * its result back. The caller's progress callback runs here, in the
 * caller's process and thread: a worker sends each progress report as a
 * record and waits for the callback's answer (nonzero stops that start, as
 * it would in one process). */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "plan_impl.h"
#include "pool.h"

typedef struct Starts {
  rr__PlanStartFn fn;
  void *ctx;
  rr_PlanCallback cb; /* the caller's, called in this process */
  void *user;
  int starts, next;
  rr_PlanResult *results;
  rr_Status *status;
} Starts;

/* --- in a worker ---------------------------------------------------------------------------- */

static int forward(const rr_PlanProgress *p, void *user) {
  rr_PlanProgress q; /* its padding zeroed: no uninitialised byte is sent */
  memset(&q, 0, sizeof q);
  q.start = p->start;
  q.starts = p->starts;
  q.iteration = p->iteration;
  q.objective = p->objective;
  q.infeasibility = p->infeasibility;
  q.elapsed = p->elapsed;
  return rr_pool_progress(user, &q, sizeof q);
}

/* the result as bytes: the status, the fixed part (its arrays NULL), then
 * nnodes entries of params, times and phases, then nhistory of history */
static void start_job(void *state, long job, rr_PoolChannel *ch) {
  Starts *s = state;
  rr_PlanResult r;
  memset(&r, 0, sizeof r);
  r.jacobian_check = -1;
  rr_Status st = s->fn(s->ctx, (int)job, s->cb ? forward : NULL, ch, &r);
  size_t n = (size_t)(r.params && r.nnodes > 0 ? r.nnodes : 0);
  size_t nh = (size_t)(r.history && r.nhistory > 0 ? r.nhistory : 0);
  size_t len = sizeof st + sizeof r + n * (sizeof *r.params + 2 * sizeof(double)) +
               nh * sizeof *r.history;
  unsigned char *buf = malloc(len);
  if (buf) {
    rr_PlanResult head = r;
    head.params = NULL;
    head.times = head.phases = NULL;
    head.history = NULL;
    head.nnodes = (int)n;
    head.nhistory = (int)nh;
    unsigned char *at = buf;
    memcpy(at, &st, sizeof st), at += sizeof st;
    memcpy(at, &head, sizeof head), at += sizeof head;
    if (n) {
      memcpy(at, r.params, n * sizeof *r.params), at += n * sizeof *r.params;
      memcpy(at, r.times, n * sizeof(double)), at += n * sizeof(double);
      memcpy(at, r.phases, n * sizeof(double)), at += n * sizeof(double);
    }
    if (nh) memcpy(at, r.history, nh * sizeof *r.history);
    rr_pool_result(ch, buf, len);
  }
  free(buf);
  rr_plan_result_free(&r);
}

/* --- here ------------------------------------------------------------------------------------ */

static long next_start(void *user) {
  Starts *s = user;
  return s->next < s->starts ? s->next++ : -1;
}

static int on_progress(void *user, long job, const void *data, size_t len) {
  Starts *s = user;
  (void)job;
  rr_PlanProgress p;
  if (!s->cb || len != sizeof p) return 0;
  memcpy(&p, data, sizeof p);
  return s->cb(&p, s->user);
}

static int decode(const unsigned char *d, size_t len, rr_Status *st, rr_PlanResult *r) {
  if (!d || len < sizeof *st + sizeof *r) return -1;
  memcpy(st, d, sizeof *st);
  memcpy(r, d + sizeof *st, sizeof *r);
  d += sizeof *st + sizeof *r;
  size_t n = (size_t)(r->nnodes > 0 ? r->nnodes : 0);
  size_t nh = (size_t)(r->nhistory > 0 ? r->nhistory : 0);
  r->params = NULL;
  r->times = r->phases = NULL;
  r->history = NULL;
  r->nhistory = 0;
  if (len != sizeof *st + sizeof *r + n * (sizeof *r->params + 2 * sizeof(double)) +
                 nh * sizeof *r->history)
    return -1;
  if (nh) {
    r->history = malloc(nh * sizeof *r->history);
    if (!r->history) return -1;
    memcpy(r->history, d + n * (sizeof *r->params + 2 * sizeof(double)), nh * sizeof *r->history);
    r->nhistory = (int)nh;
  }
  if (n == 0) return 0;
  r->params = malloc(n * sizeof *r->params);
  r->times = malloc(n * sizeof *r->times);
  r->phases = malloc(n * sizeof *r->phases);
  if (!r->params || !r->times || !r->phases) {
    rr_plan_result_free(r);
    return -1;
  }
  memcpy(r->params, d, n * sizeof *r->params), d += n * sizeof *r->params;
  memcpy(r->times, d, n * sizeof(double)), d += n * sizeof(double);
  memcpy(r->phases, d, n * sizeof(double));
  return 0;
}

/* slot k for a start that did not run or send its result */
static void not_run(rr_PlanResult *r, rr_Status *st, int k, rr_Status why, const char *what) {
  rr__plan_result_blank(r);
  r->start = k;
  snprintf(r->message, sizeof r->message, "start %d: not run: %s", k, what);
  *st = why;
}

static void on_done(void *user, const rr_PoolOutcome *o) {
  Starts *s = user;
  int k = (int)o->job;
  rr_PlanResult *r = &s->results[k];
  char why[200];
  if (o->start_error) {
    snprintf(why, sizeof why, "cannot start its worker process: %s", strerror(o->start_error));
    not_run(r, &s->status[k], k, RR_ERR_MEMORY, why);
    return;
  }
  if (WIFEXITED(o->wstatus) && WEXITSTATUS(o->wstatus) == 0 &&
      decode(o->data, o->len, &s->status[k], r) == 0)
    return;
  rr__plan_result_blank(r);
  r->start = k;
  if (o->stopped) { /* the interrupt's SIGTERM ended it before it sent a result */
    s->status[k] = RR_ERR_INTERRUPTED;
    snprintf(r->message, sizeof r->message, "start %d: stopped by the interrupt", k);
  } else {
    s->status[k] = RR_OK;
    snprintf(r->message, sizeof r->message, "start %d: its worker process ended abnormally", k);
  }
}

rr_Status rr__plan_starts_parallel(int starts, int workers, rr__PlanStartFn fn, void *ctx,
                                   rr_PlanCallback cb, void *user,
                                   const volatile sig_atomic_t *interrupt, rr_PlanResult *results,
                                   rr_Status *status) {
  Starts s = {fn, ctx, cb, user, starts, 0, results, status};
  /* a start the pool never hands out (an interrupt stops it first) keeps
   * this: an error, never a zeroed slot, whose status would read as
   * RR_PLAN_REACHED (0) */
  for (int k = 0; k < starts; k++) not_run(&results[k], &status[k], k, RR_ERR_INTERRUPTED,
                                           "the plan was interrupted first");
  rr_PoolConfig c;
  memset(&c, 0, sizeof c);
  c.kind = RR_POOL_PROCESSES;
  c.workers = workers;
  c.depth = 0; /* a fresh process for each start, as one run alone would have */
  c.ctx = &s;
  c.job = start_job;
  c.user = &s;
  c.next = next_start;
  c.progress = on_progress;
  c.done = on_done;
  char why[160];
  rr_Pool *p = rr_pool_create(&c, why, sizeof why);
  if (!p) {
    for (int k = 0; k < starts; k++) not_run(&results[k], &status[k], k, RR_ERR_MEMORY, why);
    return RR_ERR_MEMORY;
  }
  /* an interrupt (the flag set by the caller's handler) stops the workers:
   * SIGTERM, whose inherited handler ends each start, SIGKILL 5 s later */
  rr_pool_run(p, interrupt);
  rr_pool_destroy(p);
  return RR_OK;
}
