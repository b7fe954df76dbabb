/* pool.c: the worker pool (see pool.h): workers, their sockets, the records
 * on them, and reaping by pid. With plan_starts.c, the library's POSIX
 * files. */
#define _GNU_SOURCE

#include "pool.h"

#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#ifdef __GLIBC__
#include <stdio_ext.h>
#endif

enum { REC_RESULT = 1, REC_PROGRESS = 2, READ_CHUNK = 65536 };

/* one record on a worker's socket: this header, then len bytes */
typedef struct Header {
  int32_t type;
  int32_t pad;
  int64_t job;
  uint64_t len;
} Header;

struct rr_PoolChannel {
  int fd;
  int one_shot;
  long job;
  int sent; /* a result went out for this job */
};

typedef struct Worker {
  int fd;            /* the parent's end of the socket; -1: none */
  pid_t pid;         /* processes */
  pthread_t thread;  /* threads */
  int alive, has_thread, eof, wr_closed;
  int inflight;
  long queue[RR_POOL_MAX_DEPTH]; /* jobs handed out, oldest first */
  double started;    /* when the oldest job in flight was handed out */
  int term_sent;     /* 1: SIGTERM, 2: SIGKILL too */
  double term_time;
  int stopped, timed_out;
  unsigned char *buf; /* output not yet taken */
  size_t len, cap;
  unsigned char *result; /* a one-shot worker's result, kept until it ends */
  size_t result_len;
  int have_result;
} Worker;

struct rr_Pool {
  rr_PoolConfig c;
  Worker *w;
  struct pollfd *pfd;
  int *which;
  int drained, stopping, respawns;
  pid_t self;
};

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int send_all(int fd, const void *buf, size_t n) {
  const char *p = buf;
  while (n > 0) {
    ssize_t k = send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k;
    n -= (size_t)k;
  }
  return 0;
}

/* 0: all n bytes; 1: end of stream before the first; -1: error or short */
static int recv_all(int fd, void *buf, size_t n) {
  char *p = buf;
  size_t got = 0;
  while (got < n) {
    ssize_t k = recv(fd, p + got, n - got, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) return -1;
    if (k == 0) return got == 0 ? 1 : -1;
    got += (size_t)k;
  }
  return 0;
}

/* --- the worker's side ----------------------------------------------------------------------- */

static int send_record(rr_PoolChannel *ch, int type, const void *data, size_t len) {
  Header h = {type, 0, ch->job, len};
  if (send_all(ch->fd, &h, sizeof h) != 0) return -1;
  return len ? send_all(ch->fd, data, len) : 0;
}

int rr_pool_result(rr_PoolChannel *ch, const void *data, size_t len) {
  if (ch->sent) return 0;
  ch->sent = 1;
  return send_record(ch, REC_RESULT, data, len);
}

int rr_pool_progress(rr_PoolChannel *ch, const void *data, size_t len) {
  if (send_record(ch, REC_PROGRESS, data, len) != 0) return 1;
  if (!ch->one_shot) return 0;
  int32_t answer = 1;
  return recv_all(ch->fd, &answer, sizeof answer) == 0 ? answer : 1;
}

int rr_pool_channel_fd(const rr_PoolChannel *ch) { return ch->fd; }

/* a long-lived worker: jobs in, results out, until its socket says stop */
static void serve(const rr_PoolConfig *c, int fd) {
  void *state = c->begin ? c->begin(c->ctx) : c->ctx;
  rr_PoolChannel ch = {fd, 0, -1, 0};
  int64_t job;
  while (recv_all(fd, &job, sizeof job) == 0 && job >= 0) {
    ch.job = (long)job;
    ch.sent = 0;
    c->job(state, (long)job, &ch);
    if (!ch.sent && rr_pool_result(&ch, NULL, 0) != 0) break;
  }
  if (c->end) c->end(state);
}

typedef struct ThreadArg {
  const rr_PoolConfig *c;
  int fd;
} ThreadArg;

static void *thread_main(void *arg) {
  ThreadArg a = *(ThreadArg *)arg;
  free(arg);
  serve(a.c, a.fd);
  close(a.fd);
  return NULL;
}

/* in a forked worker, first thing: die with the parent, drop the pool's
 * other sockets and the parent's buffered output */
static void child_setup(rr_Pool *p) {
#ifdef __linux__
  prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
  if (getppid() != p->self) _exit(127); /* the parent died before prctl */
  for (int i = 0; i < p->c.workers; i++)
    if (p->w[i].fd >= 0) close(p->w[i].fd);
#ifdef __GLIBC__
  __fpurge(stdout);
  __fpurge(stderr);
#endif
  if (p->c.after_fork) p->c.after_fork(p->c.ctx);
}

static void child_exit(void) {
  fflush(stdout); /* the worker's own output only: purged at the fork */
  fflush(stderr);
  _exit(0);
}

/* --- starting and ending workers ------------------------------------------------------------ */

static int start(rr_Pool *p, Worker *w, long job) {
  int sv[2];
  int one_shot = p->c.depth == 0;
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return errno;
  if (p->c.kind == RR_POOL_THREADS) {
    ThreadArg *a = malloc(sizeof *a);
    if (a) *a = (ThreadArg){&p->c, sv[1]};
    if (!a || pthread_create(&w->thread, NULL, thread_main, a) != 0) {
      int e = a ? EAGAIN : ENOMEM;
      free(a);
      close(sv[0]);
      close(sv[1]);
      return e;
    }
    w->has_thread = 1;
  } else {
    pid_t pid = fork();
    if (pid < 0) {
      int e = errno;
      close(sv[0]);
      close(sv[1]);
      return e;
    }
    if (pid == 0) {
      close(sv[0]);
      child_setup(p);
      if (one_shot) {
        void *state = p->c.begin ? p->c.begin(p->c.ctx) : p->c.ctx;
        rr_PoolChannel ch = {sv[1], 1, job, 0};
        p->c.job(state, job, &ch);
        if (!p->c.raw && !ch.sent) rr_pool_result(&ch, NULL, 0);
        if (p->c.end) p->c.end(state);
      } else {
        serve(&p->c, sv[1]);
      }
      child_exit();
    }
    w->pid = pid;
    close(sv[1]);
  }
  w->fd = sv[0];
  w->alive = 1;
  w->eof = w->wr_closed = w->inflight = 0;
  w->term_sent = w->stopped = w->timed_out = 0;
  w->len = 0;
  w->have_result = 0;
  w->result_len = 0;
  w->started = now();
  return 0;
}

static void deliver(rr_Pool *p, Worker *w, long job, const void *data, size_t len, int ended,
                    int wstatus) {
  rr_PoolOutcome o = {job, data, len, ended, wstatus, 0, w->stopped, w->timed_out, now() - w->started};
  if (p->c.done) p->c.done(p->c.user, &o);
}

/* a worker has ended (its pid reaped or its thread joined): what it held */
static void ended(rr_Pool *p, Worker *w, int wstatus) {
  if (w->fd >= 0) close(w->fd);
  w->fd = -1;
  w->alive = 0;
  if (p->c.depth == 0) {
    if (w->inflight > 0) {
      int raw = p->c.raw;
      deliver(p, w, w->queue[0], raw ? w->buf : w->have_result ? w->result : NULL,
              raw ? w->len : w->result_len, 1, wstatus);
    }
    w->inflight = 0;
    return;
  }
  int n = w->inflight;
  if (n == 0) return; /* told to stop, with nothing left */
  long first = w->queue[0];
  pid_t pid = w->pid;
  long lost[RR_POOL_MAX_DEPTH];
  memcpy(lost, w->queue, (size_t)n * sizeof *lost);
  w->inflight = 0;
  for (int i = 0; i < n; i++) deliver(p, w, lost[i], NULL, 0, 1, wstatus);
  int again = !p->stopping && p->c.kind == RR_POOL_PROCESSES && p->respawns < p->c.max_respawns;
  if (again && start(p, w, -1) == 0) p->respawns++;
  else again = 0;
  if (p->c.died) p->c.died(p->c.user, pid, wstatus, first, n, again);
}

/* --- the parent's side ----------------------------------------------------------------------- */

static int reserve(Worker *w, size_t extra) {
  if (w->len + extra <= w->cap) return 0;
  size_t cap = w->cap ? w->cap : READ_CHUNK;
  while (cap < w->len + extra) cap *= 2;
  unsigned char *b = realloc(w->buf, cap);
  if (!b) return -1;
  w->buf = b;
  w->cap = cap;
  return 0;
}

static void take_record(rr_Pool *p, Worker *w, const Header *h, const unsigned char *data) {
  if (h->type == REC_PROGRESS) {
    int32_t answer = p->c.progress ? p->c.progress(p->c.user, (long)h->job, data, h->len) : 0;
    if (p->c.depth == 0 && w->fd >= 0) send_all(w->fd, &answer, sizeof answer);
    return;
  }
  if (h->type != REC_RESULT || w->inflight == 0) return;
  if (p->c.depth == 0) { /* kept until the process ends, with its status */
    free(w->result);
    w->result = h->len ? malloc(h->len) : NULL;
    if (h->len && !w->result) return;
    if (h->len) memcpy(w->result, data, h->len);
    w->result_len = h->len;
    w->have_result = 1;
    return;
  }
  long job = w->queue[0];
  memmove(w->queue, w->queue + 1, (size_t)(RR_POOL_MAX_DEPTH - 1) * sizeof w->queue[0]);
  w->inflight--;
  deliver(p, w, job, h->len ? data : NULL, h->len, 0, 0);
  w->started = now();
}

/* read what w has sent; records are taken as they complete */
static void drain(rr_Pool *p, Worker *w) {
  while (w->fd >= 0 && !w->eof) {
    if (reserve(w, READ_CHUNK) != 0) {
      w->eof = 1;
      break;
    }
    ssize_t k = recv(w->fd, w->buf + w->len, READ_CHUNK, MSG_DONTWAIT);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (k <= 0) {
      w->eof = 1;
      break;
    }
    w->len += (size_t)k;
    if (p->c.raw) continue;
    size_t at = 0;
    while (w->len - at >= sizeof(Header)) {
      Header h;
      memcpy(&h, w->buf + at, sizeof h);
      if (h.len > w->len - at - sizeof h) break;
      take_record(p, w, &h, w->buf + at + sizeof h);
      at += sizeof h + h.len;
    }
    memmove(w->buf, w->buf + at, w->len - at);
    w->len -= at;
  }
}

/* has w ended? reap or join it */
static void check_end(rr_Pool *p, Worker *w) {
  if (!w->alive) return;
  if (p->c.kind == RR_POOL_THREADS) {
    if (!w->eof) return;
    pthread_join(w->thread, NULL);
    w->has_thread = 0;
    ended(p, w, 0);
    return;
  }
  int st = 0;
  pid_t r = waitpid(w->pid, &st, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return;
  drain(p, w); /* what it wrote before it ended */
  ended(p, w, r == w->pid ? st : 0);
}

static void hand_out(rr_Pool *p) {
  if (p->stopping) return;
  for (int i = 0; i < p->c.workers && !p->drained; i++) {
    Worker *w = &p->w[i];
    if (p->c.depth == 0) {
      if (w->alive) continue;
      long job = p->c.next(p->c.user);
      if (job < 0) {
        p->drained = 1;
        break;
      }
      int e = start(p, w, job);
      if (e != 0) {
        rr_PoolOutcome o = {job, NULL, 0, 1, 0, e, 0, 0, 0.0};
        if (p->c.done) p->c.done(p->c.user, &o);
        continue;
      }
      w->queue[0] = job;
      w->inflight = 1;
      continue;
    }
    while (w->alive && !w->wr_closed && w->inflight < p->c.depth) {
      long job = p->c.next(p->c.user);
      if (job < 0) {
        p->drained = 1;
        break;
      }
      if (w->inflight == 0) w->started = now();
      w->queue[w->inflight++] = job;
      int64_t j = job;
      if (send_all(w->fd, &j, sizeof j) != 0) {
        shutdown(w->fd, SHUT_WR); /* gone: reaped, its jobs reported, below */
        w->wr_closed = 1;
      }
    }
  }
  /* nothing more to hand out: long-lived workers end after what they hold */
  if (p->drained && p->c.depth > 0)
    for (int i = 0; i < p->c.workers; i++)
      if (p->w[i].alive && !p->w[i].wr_closed) {
        shutdown(p->w[i].fd, SHUT_WR);
        p->w[i].wr_closed = 1;
      }
}

/* timeouts, and SIGKILL after the grace */
static void police(rr_Pool *p) {
  if (p->c.kind != RR_POOL_PROCESSES) return;
  double t = now(), grace = p->c.grace > 0 ? p->c.grace : 5.0;
  for (int i = 0; i < p->c.workers; i++) {
    Worker *w = &p->w[i];
    if (!w->alive) continue;
    if (!w->term_sent && p->c.timeout > 0 && w->inflight > 0 && t - w->started > p->c.timeout) {
      kill(w->pid, SIGTERM);
      w->term_sent = 1;
      w->term_time = t;
      w->timed_out = 1;
    } else if (w->term_sent == 1 && t - w->term_time > grace) {
      kill(w->pid, SIGKILL);
      w->term_sent = 2;
    }
  }
}

rr_Pool *rr_pool_create(const rr_PoolConfig *c, char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  rr_Pool *p = calloc(1, sizeof *p);
  int n = c->workers > 0 ? c->workers : 1;
  if (p) {
    p->c = *c;
    p->c.workers = n;
    if (p->c.depth > RR_POOL_MAX_DEPTH) p->c.depth = RR_POOL_MAX_DEPTH;
    if (p->c.depth < 0 || p->c.kind == RR_POOL_THREADS) p->c.depth = p->c.depth > 0 ? p->c.depth : 1;
    p->self = getpid();
    p->w = calloc((size_t)n, sizeof *p->w);
    p->pfd = calloc((size_t)n, sizeof *p->pfd);
    p->which = calloc((size_t)n, sizeof *p->which);
  }
  if (!p || !p->w || !p->pfd || !p->which) {
    if (err && errlen) snprintf(err, errlen, "out of memory for a pool of %d workers", n);
    rr_pool_destroy(p);
    return NULL;
  }
  for (int i = 0; i < n; i++) p->w[i].fd = -1;
  for (int i = 0; p->c.depth > 0 && i < n; i++) {
    int e = start(p, &p->w[i], -1);
    if (e != 0) {
      if (err && errlen) snprintf(err, errlen, "cannot start a worker: %s", strerror(e));
      rr_pool_destroy(p);
      return NULL;
    }
  }
  return p;
}

int rr_pool_step(rr_Pool *p, int timeout_ms) {
  hand_out(p);
  int n = 0;
  for (int i = 0; i < p->c.workers; i++)
    if (p->w[i].alive && p->w[i].fd >= 0 && !p->w[i].eof) {
      p->pfd[n].fd = p->w[i].fd;
      p->pfd[n].events = POLLIN;
      p->pfd[n].revents = 0;
      p->which[n++] = i;
    }
  int any = rr_pool_alive(p) > 0;
  if (any && poll(p->pfd, (nfds_t)n, n > 0 ? timeout_ms : (timeout_ms < 20 ? timeout_ms : 20)) > 0)
    for (int k = 0; k < n; k++)
      if (p->pfd[k].revents) drain(p, &p->w[p->which[k]]);
  for (int i = 0; i < p->c.workers; i++) check_end(p, &p->w[i]);
  police(p);
  hand_out(p);
  if (rr_pool_alive(p) > 0) return 1;
  return p->drained || p->stopping ? 0 : 1;
}

void rr_pool_run(rr_Pool *p, const volatile sig_atomic_t *interrupt) {
  for (;;) {
    if (interrupt && *interrupt && !p->stopping) rr_pool_stop(p, 1);
    if (rr_pool_step(p, 200) == 0) break;
  }
}

void rr_pool_stop(rr_Pool *p, int signal) {
  p->stopping = 1;
  double t = now();
  for (int i = 0; i < p->c.workers; i++) {
    Worker *w = &p->w[i];
    if (!w->alive) continue;
    if (!w->wr_closed) {
      shutdown(w->fd, SHUT_WR);
      w->wr_closed = 1;
    }
    if (signal && p->c.kind == RR_POOL_PROCESSES && !w->term_sent) {
      kill(w->pid, SIGTERM);
      w->term_sent = 1;
      w->term_time = t;
      w->stopped = 1;
    }
  }
}

int rr_pool_inflight(const rr_Pool *p) {
  int n = 0;
  for (int i = 0; i < p->c.workers; i++) n += p->w[i].alive ? p->w[i].inflight : 0;
  return n;
}

int rr_pool_alive(const rr_Pool *p) {
  int n = 0;
  for (int i = 0; i < p->c.workers; i++) n += p->w[i].alive;
  return n;
}

void rr_pool_destroy(rr_Pool *p) {
  if (!p) return;
  if (p->w) {
    rr_pool_stop(p, 0);
    p->c.done = NULL; /* the caller is done listening */
    p->c.died = NULL;
    p->c.progress = NULL;
    double t0 = now(), grace = p->c.grace > 0 ? p->c.grace : 5.0;
    const struct timespec pause = {0, 10000000L};
    for (;;) {
      for (int i = 0; i < p->c.workers; i++) {
        drain(p, &p->w[i]);
        check_end(p, &p->w[i]);
      }
      if (rr_pool_alive(p) == 0) break;
      if (p->c.kind == RR_POOL_PROCESSES && now() - t0 > grace)
        for (int i = 0; i < p->c.workers; i++)
          if (p->w[i].alive && p->w[i].term_sent < 2) {
            kill(p->w[i].pid, SIGKILL);
            p->w[i].term_sent = 2;
          }
      nanosleep(&pause, NULL);
    }
    for (int i = 0; i < p->c.workers; i++) {
      free(p->w[i].buf);
      free(p->w[i].result);
    }
  }
  free(p->w);
  free(p->pfd);
  free(p->which);
  free(p);
}
