/* pool.h: a pool of workers (internal): forked processes or threads that
 * take jobs, send back results and progress records, and are stopped and
 * reaped by the pool alone.
 *
 * One pool serves the planner's starts (one forked process per start), the
 * library build (long-lived workers, threads or processes, several jobs in
 * flight each) and the bench (one process per run, which execs the bench
 * worker). Each worker talks to the parent over a socket pair of its own:
 * jobs (an int64 index; end of stream: stop) and answers go to it, framed
 * records (a result, progress) come back; an exec'ed worker may instead
 * write raw bytes (its standard output), taken whole as its result.
 *
 * What the pool does to its process: it forks (or makes threads) and waits
 * for the pids it forked, by pid, never for any other child; it installs no
 * signal handler and changes no signal mask; it sends SIGTERM, then SIGKILL
 * after a grace period, only to its own workers and only when stopped or
 * past a timeout; it writes to its sockets with MSG_NOSIGNAL, so a dead
 * worker raises no SIGPIPE here; it flushes no stdio stream of the parent.
 * In a forked worker: PR_SET_PDEATHSIG (SIGKILL) on Linux, then the parent
 * checked (a worker whose parent died before that exits at once), the
 * pool's other sockets closed, stdout and stderr purged of what the parent
 * had buffered (so nothing is written twice) and flushed at the end, and
 * _exit: no atexit handler and no other stream of the parent runs there. */
#ifndef ROOTLESS_POOL_H
#define ROOTLESS_POOL_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

typedef struct rr_Pool rr_Pool;
typedef struct rr_PoolChannel rr_PoolChannel; /* a worker's end of its socket */

typedef enum rr_PoolKind {
  RR_POOL_PROCESSES = 0, /* forked workers: nothing shared after the fork */
  RR_POOL_THREADS = 1    /* threads of this process (long-lived workers only) */
} rr_PoolKind;

enum { RR_POOL_MAX_DEPTH = 4 };

/* What became of a job, as the parent learns it. */
typedef struct rr_PoolOutcome {
  long job;
  const void *data; /* the job's result record (or raw output), valid during the call; */
  size_t len;       /* NULL when it sent none */
  int ended;        /* its worker ended with it (one-shot workers always do) */
  int wstatus;      /* that worker's wait status, when ended (processes) */
  int start_error;  /* errno when the worker could not be started, else 0 */
  int stopped;      /* the worker was signalled by rr_pool_stop */
  int timed_out;    /* the worker was signalled past the timeout */
  double elapsed;   /* s from handing the job out to its end */
} rr_PoolOutcome;

/* In a worker: the work of one job, with state from begin (or ctx). It
 * sends its result with rr_pool_result; a job that sends none is reported
 * with data NULL. */
typedef void (*rr_PoolJobFn)(void *state, long job, rr_PoolChannel *ch);

typedef struct rr_PoolConfig {
  rr_PoolKind kind;
  int workers;          /* at most this many at once (>= 1) */
  int depth;            /* jobs in flight per long-lived worker (1..RR_POOL_MAX_DEPTH);
                           0: one-shot, a process forked for each job */
  int raw;              /* one-shot: the result is all the worker writes to its
                           channel fd until it ends (an exec'ed program's stdout) */
  double timeout;       /* s per job before SIGTERM (processes); 0: none */
  double grace;         /* s from SIGTERM to SIGKILL; 0: 5 s */
  int max_respawns;     /* long-lived processes that die are replaced this often */
  /* the worker's side */
  void *ctx;
  void (*after_fork)(void *ctx); /* in a forked worker first (close what is the parent's alone) */
  void *(*begin)(void *ctx); /* a long-lived worker's state, made in the worker; NULL: ctx */
  void (*end)(void *state);
  rr_PoolJobFn job;
  /* the parent's side, called from rr_pool_step in the calling thread */
  void *user;
  long (*next)(void *user); /* the next job to hand out, or -1: no more */
  /* a progress record from a worker; a one-shot worker waits for the answer
   * (nonzero: stop), a long-lived one does not. NULL: answered 0. */
  int (*progress)(void *user, long job, const void *data, size_t len);
  void (*done)(void *user, const rr_PoolOutcome *o); /* every job handed out, once */
  /* a long-lived worker ended with n jobs in flight (each also reported to
   * done with ended set); respawned is 1 when a replacement was started */
  void (*died)(void *user, pid_t pid, int wstatus, long first_job, int n, int respawned);
} rr_PoolConfig;

/* Make the pool; long-lived workers are started here, one-shot ones as jobs
 * come. NULL on failure, err saying why (err may be NULL). */
rr_Pool *rr_pool_create(const rr_PoolConfig *c, char *err, size_t errlen);
/* Hand out jobs, wait up to timeout_ms for the workers, and deliver what
 * came (progress, done, died). Returns 1 while work remains, 0 when every
 * job is done (or, once stopped, every worker has ended). */
int rr_pool_step(rr_Pool *p, int timeout_ms);
/* rr_pool_step until it returns 0, stopping the pool (with signals) when
 * *interrupt (may be NULL) becomes nonzero. */
void rr_pool_run(rr_Pool *p, const volatile sig_atomic_t *interrupt);
/* Hand out no more jobs and let each worker end after what it holds; with
 * signal, SIGTERM the worker processes now (SIGKILL after the grace). */
void rr_pool_stop(rr_Pool *p, int signal);
int rr_pool_inflight(const rr_Pool *p); /* jobs handed out and not done */
int rr_pool_alive(const rr_Pool *p);    /* workers running */
/* Stop, wait for every worker the pool started (SIGKILL after the grace),
 * and free. NULL is fine. */
void rr_pool_destroy(rr_Pool *p);

/* --- in a worker ---------------------------------------------------------------------------- */

/* Send the job's result (once). 0, or -1 when the parent is gone. */
int rr_pool_result(rr_PoolChannel *ch, const void *data, size_t len);
/* Send a progress record; returns the parent's answer (one-shot workers),
 * 1 when the parent is gone, else 0. */
int rr_pool_progress(rr_PoolChannel *ch, const void *data, size_t len);
/* The socket (raw one-shot workers dup2 it onto their standard output). */
int rr_pool_channel_fd(const rr_PoolChannel *ch);

#endif
