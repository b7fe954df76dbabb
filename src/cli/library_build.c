/* library_build.c: `rootless library build SPEC.yaml --db FILE.db [--jobs J]`.
 *
 * One writer: this process owns the database and is the only one to write
 * it. Workers compute entries and send them back:
 *   threads    (the default for motion libraries: simulation only, one
 *              rr_LibraryWorker per thread, nothing shared but the spec)
 *   processes  (the default, and the only choice, for targets libraries:
 *              rr_plan runs Ipopt 3.11 with MUMPS, whose thread safety is
 *              not established; forked workers share nothing)
 *   MPI ranks  (under mpirun: ranks > 0 take tasks from rank 0 and send the
 *              entries back; see library_mpi.c)
 * Local workers of either kind speak the same protocol over two pipes: a
 * task is a grid index (a long; -1 or end of file: stop), a reply an
 * rr_Reply. The writer keeps two tasks in flight per worker of a motion
 * library, so a worker never waits for a commit (one for targets, whose
 * entries take seconds: a queued task would only unbalance the work).
 *
 * Resuming: the entries already stored are read first and skipped. Each
 * entry commits in its own transaction as its reply arrives, so a build
 * killed at any moment loses only the entries in flight, and the next run
 * computes exactly those. A lock on the database file itself
 * (library_lock.c) keeps a second build off it, whatever name it is given. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "cli/cli.h"
#include "cli/library_build.h"

/* tasks in flight per worker: 2 hides the commit behind the next entry of a
 * motion library (entries of milliseconds); a targets entry takes seconds,
 * and a second task queued behind a slow plan would only unbalance the work */
enum { DEPTH = 2, MAX_RESPAWNS = 64 };

typedef enum WorkerKind { W_THREAD = 0, W_PROCESS = 1 } WorkerKind;

typedef struct Slot {
  int rank;          /* 0: a local worker; > 0: an MPI rank */
  int task_fd;       /* local: the parent writes tasks here (-1: closed) */
  int result_fd;     /* local: and reads replies here */
  pid_t pid;         /* process workers */
  pthread_t thread;  /* thread workers */
  int alive, has_thread;
  int inflight;      /* tasks sent whose replies have not arrived */
  long queue[DEPTH]; /* those tasks, oldest first */
} Slot;

typedef struct Build {
  const rr_Problem *spec;
  rr_Library *lib;
  const char *db;
  WorkerKind kind;
  int jobs, nranks, quiet, depth, sync_full;
  long size, limit;
  long *todo, ntodo, next;
  long stored, failed, already, lost;
  int fatal, stopping, respawns;
  char fatal_msg[1024];
  Slot *slots;
  int nslots;
  rr_Reply *reply;   /* scratch for one reply */
  double t0, last_show;
  int tty, shown;
  int lock_fd;       /* library_lock.c's lock on the database, or -1 */
} Build;

/* --- pipes ------------------------------------------------------------------------------ */

static int write_full(int fd, const void *buf, size_t n) {
  const char *p = buf;
  while (n > 0) {
    ssize_t w = write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return -1;
    p += w;
    n -= (size_t)w;
  }
  return 0;
}

/* 0: all n bytes; 1: end of file before the first byte; -1: error or a short read */
static int read_full(int fd, void *buf, size_t n) {
  char *p = buf;
  size_t got = 0;
  while (got < n) {
    ssize_t r = read(fd, p + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;
    if (r == 0) return got == 0 ? 1 : -1;
    got += (size_t)r;
  }
  return 0;
}

/* --- workers ------------------------------------------------------------------------------ */

void rr_library_reply(rr_LibraryWorker *w, const char *werr, long idx, rr_Reply *r) {
  if (!w) {
    memset(r, 0, sizeof *r);
    r->idx = idx;
    r->code = RR_REPLY_ERROR;
    snprintf(r->err, sizeof r->err, "cannot make a worker: %s", werr);
    return;
  }
  r->idx = idx;
  r->err[0] = '\0';
  rr_Status st = rr_library_compute(w, idx, &rr_cli_interrupted, &r->e, r->err, (int)sizeof r->err);
  r->status = (int)st;
  r->code = st == RR_OK ? RR_REPLY_ENTRY : st == RR_ERR_INTERRUPTED ? RR_REPLY_INTERRUPTED : RR_REPLY_ERROR;
  if (r->code == RR_REPLY_ERROR && !r->err[0])
    snprintf(r->err, sizeof r->err, "entry %ld: %s", idx, rr_status_str(st));
}

/* a worker's life: tasks in, replies out, until the task pipe ends */
static void worker_loop(const rr_Problem *spec, int tfd, int rfd) {
  char err[512] = "";
  rr_LibraryWorker *w = rr_library_worker_create(spec, err, (int)sizeof err);
  rr_Reply *r = calloc(1, sizeof *r); /* every byte defined: it goes through a pipe or MPI whole */
  long idx;
  while (r && read_full(tfd, &idx, sizeof idx) == 0 && idx >= 0) {
    rr_library_reply(w, err, idx, r);
    if (write_full(rfd, r, sizeof *r) != 0) break;
  }
  free(r);
  rr_library_worker_destroy(w);
}

typedef struct ThreadArg {
  const rr_Problem *spec;
  int tfd, rfd;
} ThreadArg;

static void *thread_main(void *arg) {
  ThreadArg a = *(ThreadArg *)arg;
  free(arg);
  worker_loop(a.spec, a.tfd, a.rfd);
  close(a.tfd);
  close(a.rfd);
  return NULL;
}

/* Start local worker s (its pipes and its thread or process). */
static int start_worker(Build *b, Slot *s, char *err, size_t errlen) {
  int tp[2], rp[2];
  memset(s, 0, sizeof *s);
  s->task_fd = s->result_fd = -1;
  if (pipe(tp) != 0) goto fail;
  if (pipe(rp) != 0) {
    close(tp[0]);
    close(tp[1]);
    goto fail;
  }
  if (b->kind == W_THREAD) {
    ThreadArg *a = malloc(sizeof *a);
    if (a) *a = (ThreadArg){b->spec, tp[0], rp[1]};
    if (!a || pthread_create(&s->thread, NULL, thread_main, a) != 0) {
      free(a);
      close(tp[0]), close(tp[1]), close(rp[0]), close(rp[1]);
      goto fail;
    }
    s->has_thread = 1;
  } else {
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
      close(tp[0]), close(tp[1]), close(rp[0]), close(rp[1]);
      goto fail;
    }
    if (pid == 0) {
#ifdef __linux__
      prctl(PR_SET_PDEATHSIG, SIGKILL); /* no orphan keeps computing after a kill -9 */
#endif
      if (getppid() == 1) _exit(1);
      close(tp[1]);
      close(rp[0]);
      if (b->lock_fd >= 0) close(b->lock_fd); /* the lock stays the parent's alone */
      for (int i = 0; i < b->nslots; i++) {
        if (b->slots[i].task_fd >= 0) close(b->slots[i].task_fd);
        if (b->slots[i].result_fd >= 0) close(b->slots[i].result_fd);
      }
      /* never touch the parent's database connection: compute and go */
      worker_loop(b->spec, tp[0], rp[1]);
      _exit(0);
    }
    s->pid = pid;
    close(tp[0]);
    close(rp[1]);
    s->task_fd = tp[1];
    s->result_fd = rp[0];
    s->alive = 1;
    return 0;
  }
  s->task_fd = tp[1];
  s->result_fd = rp[0];
  s->alive = 1;
  return 0;
fail:
  snprintf(err, errlen, "cannot start a worker: %s", strerror(errno));
  return -1;
}

static void close_tasks(Slot *s) {
  if (s->rank == 0 && s->task_fd >= 0) {
    close(s->task_fd);
    s->task_fd = -1;
  }
}

/* Wait for a local worker to end (its task pipe closed). */
static void reap(Build *b, Slot *s, int *status) {
  close_tasks(s);
  if (s->result_fd >= 0) close(s->result_fd);
  s->result_fd = -1;
  if (b->kind == W_THREAD && s->has_thread) {
    pthread_join(s->thread, NULL);
    s->has_thread = 0;
  } else if (b->kind == W_PROCESS && s->pid > 0) {
    int st = 0;
    while (waitpid(s->pid, &st, 0) < 0 && errno == EINTR) {
    }
    if (status) *status = st;
    s->pid = 0;
  }
  s->alive = 0;
}

/* --- progress ------------------------------------------------------------------------------ */

static void show(Build *b, int last) {
  if (b->quiet) return;
  double now = rr_cli_now(), el = now - b->t0;
  if (!last && now - b->last_show < (b->tty ? 0.2 : 10.0)) return;
  b->last_show = now;
  long done = b->already + b->stored, total = b->size;
  double frac = total > 0 ? (double)done / (double)total : 1.0;
  double rate = el > 0 ? b->stored / el : 0.0;
  long left = b->ntodo - b->stored - b->lost; /* of this run's, not yet stored */
  double eta = rate > 0 ? left / rate : 0.0;
  char eta_s[32];
  if (rate > 0) snprintf(eta_s, sizeof eta_s, "%.0f s", ceil(eta));
  else snprintf(eta_s, sizeof eta_s, "?");
  if (b->tty) {
    char bar[31];
    int fill = (int)(frac * 30.0);
    for (int i = 0; i < 30; i++) bar[i] = i < fill ? '#' : '.';
    bar[30] = '\0';
    fprintf(stderr, "\r[%s] %5.1f%%  %ld/%ld  %.2f entries/s  ETA %s\033[K", bar, 100.0 * frac, done,
            total, rate, eta_s);
    b->shown = 1;
    if (last) {
      fputc('\n', stderr);
      b->shown = 0;
    }
  } else if (!last) {
    fprintf(stderr, "rootless library build: %ld/%ld entries (%.1f%%), %.2f entries/s, ETA %s\n",
            done, total, 100.0 * frac, rate, eta_s);
  }
}

/* --- the writer ------------------------------------------------------------------------------ */

static void set_fatal(Build *b, const char *msg) {
  if (b->fatal) return;
  b->fatal = 1;
  snprintf(b->fatal_msg, sizeof b->fatal_msg, "%s", msg);
}

/* One reply from slot s. */
static void handle(Build *b, Slot *s, const rr_Reply *r) {
  if (s->inflight > 0) {
    memmove(s->queue, s->queue + 1, (size_t)(DEPTH - 1) * sizeof s->queue[0]);
    s->inflight--;
  }
  if (r->code == RR_REPLY_INTERRUPTED) return; /* left for the next run */
  if (r->code == RR_REPLY_ERROR) {
    char msg[700];
    snprintf(msg, sizeof msg, "entry %ld: %s", r->idx, r->err);
    set_fatal(b, msg);
    return;
  }
  if (rr_library_put(b->lib, &r->e) != RR_OK) {
    set_fatal(b, rr_library_error(b->lib));
    return;
  }
  b->stored++;
  if ((r->e.kind == RR_LIBRARY_MOTION && r->e.status != RR_MOTION_OK) ||
      (r->e.kind == RR_LIBRARY_TARGETS && r->e.status != RR_PLAN_REACHED))
    b->failed++;
}

static const char *death_text(int status, char *buf, size_t n) {
  if (WIFSIGNALED(status)) snprintf(buf, n, "killed by signal %d", WTERMSIG(status));
  else if (WIFEXITED(status)) snprintf(buf, n, "exited with code %d", WEXITSTATUS(status));
  else snprintf(buf, n, "ended");
  return buf;
}

/* A local worker ended without being told to: its tasks in flight are left
 * for the next run (not retried now, in case they are what killed it), and
 * a process is replaced. */
static void died(Build *b, Slot *s) {
  int status = 0;
  long first = s->inflight > 0 ? s->queue[0] : -1, pid = (long)s->pid;
  int lost = s->inflight;
  reap(b, s, &status);
  b->lost += lost;
  if (b->stopping) return;
  char how[64];
  if (!b->quiet) {
    if (b->shown) fputc('\n', stderr);
    b->shown = 0;
    fprintf(stderr,
            "rootless library build: a worker (pid %ld) %s; %d entr%s (from %ld) left for the next run\n",
            pid, death_text(status, how, sizeof how), lost, lost == 1 ? "y" : "ies", first);
  }
  char err[256];
  if (b->kind == W_PROCESS && b->respawns < MAX_RESPAWNS && start_worker(b, s, err, sizeof err) == 0)
    b->respawns++;
}

static int slot_busy(const Build *b) {
  for (int i = 0; i < b->nslots; i++)
    if (b->slots[i].alive && b->slots[i].inflight > 0) return 1;
  return 0;
}

static int any_alive(const Build *b) {
  for (int i = 0; i < b->nslots; i++)
    if (b->slots[i].alive) return 1;
  return 0;
}

static void dispatch(Build *b) {
  for (int i = 0; i < b->nslots; i++) {
    Slot *s = &b->slots[i];
    while (s->alive && s->inflight < b->depth && b->next < b->ntodo) {
      long idx = b->todo[b->next];
      int ok = s->rank == 0 ? write_full(s->task_fd, &idx, sizeof idx) == 0
                            : rr_mpi_send_task(s->rank, idx) == 0;
      if (!ok) {
        if (s->rank > 0) set_fatal(b, "MPI: cannot send a task");
        else died(b, s);
        break;
      }
      s->queue[s->inflight++] = idx;
      b->next++;
    }
  }
}

/* Stop handing out work; ask every worker to end after what it holds. */
static void stop_all(Build *b) {
  b->stopping = 1;
  for (int i = 0; i < b->nslots; i++) {
    Slot *s = &b->slots[i];
    if (!s->alive) continue;
    if (s->rank == 0) {
      close_tasks(s);
      if (rr_cli_interrupted && b->kind == W_PROCESS && s->pid > 0) kill(s->pid, SIGTERM);
    }
  }
}

static void read_local(Build *b, Slot *s) {
  int rc = read_full(s->result_fd, b->reply, sizeof *b->reply);
  if (rc != 0) {
    died(b, s);
    return;
  }
  handle(b, s, b->reply);
}

static void run(Build *b) {
  struct pollfd *pfd = calloc((size_t)b->nslots + 1, sizeof *pfd);
  int *which = calloc((size_t)b->nslots + 1, sizeof *which);
  double stop_time = 0;
  if (!pfd || !which) {
    set_fatal(b, "out of memory");
    free(pfd);
    free(which);
    return;
  }
  for (;;) {
    if ((rr_cli_interrupted || b->fatal) && !b->stopping) {
      stop_all(b);
      stop_time = rr_cli_now();
    }
    if (!b->stopping) dispatch(b);
    if (!slot_busy(b) && (b->stopping || b->next >= b->ntodo)) break;
    if (!any_alive(b)) {
      set_fatal(b, "every worker died");
      break;
    }
    /* remote ranks of an interrupted run may be gone: do not wait for ever */
    if (b->stopping && b->nranks > 1 && rr_cli_now() - stop_time > 5.0) break;
    int n = 0;
    for (int i = 0; i < b->nslots; i++)
      if (b->slots[i].alive && b->slots[i].rank == 0) {
        pfd[n].fd = b->slots[i].result_fd;
        pfd[n].events = POLLIN;
        which[n++] = i;
      }
    int rc = poll(pfd, (nfds_t)n, b->nranks > 1 ? 2 : 200);
    for (int k = 0; rc > 0 && k < n; k++)
      if (pfd[k].revents & (POLLIN | POLLHUP | POLLERR)) read_local(b, &b->slots[which[k]]);
    if (b->nranks > 1) {
      int from = 0, got;
      while ((got = rr_mpi_poll_reply(b->reply, &from)) == 1) {
        Slot *s = NULL;
        for (int i = 0; i < b->nslots; i++)
          if (b->slots[i].rank == from) s = &b->slots[i];
        if (s) handle(b, s, b->reply);
      }
      if (got < 0) set_fatal(b, "MPI: cannot receive a reply");
    }
    show(b, 0);
  }
  free(pfd);
  free(which);
}

/* --- the command ---------------------------------------------------------------------------- */

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless library build SPEC.yaml --db FILE.db [--jobs J]\n"
          "                              [--workers threads|processes] [--limit N]\n"
          "                              [--sync full|normal]\n"
          "                              [--set KEY=VALUE]... [--quiet]\n"
          "       mpirun -np K rootless library build SPEC.yaml --db FILE.db [...]\n\n"
          "Compute every grid entry of the library spec (a problem file with a library:\n"
          "section) that FILE.db does not hold yet, and store each as it finishes, in its own\n"
          "transaction. A build stopped at any moment (Ctrl-C, kill -9, power loss) is\n"
          "resumed by running it again. FILE.db is created if absent; a database made for\n"
          "another robot or spec is refused.\n\n"
          "options:\n"
          "  --db FILE.db            the library (SQLite)\n"
          "  --jobs J                local workers (default 1; 0: one per core)\n"
          "  --workers KIND          threads (default for motion) or processes (default,\n"
          "                          and the only choice, for targets: Ipopt/MUMPS)\n"
          "  --limit N               compute at most N entries in this run\n"
          "  --sync full|normal      full (default): every stored entry survives a power\n"
          "                          loss; normal: faster commits, a power loss may undo the\n"
          "                          last entries (never corrupt or repeat one; the next run\n"
          "                          computes them); kill -9 loses nothing either way\n"
          "  --set KEY=VALUE         override a spec key (repeatable)\n"
          "  --quiet                 no progress and no summary\n\n"
          "Under mpirun (%s in this build) rank 0 writes the database and runs its --jobs\n"
          "workers; every other rank computes the entries rank 0 sends it. As root, mpirun\n"
          "needs --allow-run-as-root.\n\n"
          "exit codes: 0 every entry stored (failed or unreached plans are entries too),\n"
          "1 internal error, 2 bad input or a database of another spec, 3 entries left\n"
          "undone because their worker died, 130 interrupted (resume by running again)\n",
          rr_mpi_available() ? "available" : "not available");
}

typedef struct BuildArgs {
  const char *db, *workers, *jobs, *limit, *sync;
} BuildArgs;

enum { OPT_DB = 256, OPT_JOBS, OPT_WORKERS, OPT_LIMIT, OPT_SYNC };

static int on_opt(int val, const char *arg, void *user) {
  BuildArgs *a = user;
  switch (val) {
    case OPT_DB: a->db = arg; break;
    case OPT_JOBS: a->jobs = arg; break;
    case OPT_WORKERS: a->workers = arg; break;
    case OPT_LIMIT: a->limit = arg; break;
    case OPT_SYNC: a->sync = arg; break;
  }
  return -1;
}

static int parse_count(const char *s, long lo, long hi, long *out) {
  double v;
  if (rr_cli_parse_double(s, &v) != 0 || v != floor(v) || v < lo || v > hi) return -1;
  *out = (long)v;
  return 0;
}

/* options and spec; 0 to go on, else the exit code */
static int setup(Build *b, BuildArgs *ba, rr_CommonArgs *a, int argc, char **argv, rr_Problem **spec) {
  static const struct option extra[] = {{"db", required_argument, NULL, OPT_DB},
                                        {"jobs", required_argument, NULL, OPT_JOBS},
                                        {"workers", required_argument, NULL, OPT_WORKERS},
                                        {"limit", required_argument, NULL, OPT_LIMIT},
                                        {"sync", required_argument, NULL, OPT_SYNC},
                                        {NULL, 0, NULL, 0}};
  int code = rr_cli_parse("library build", argc, argv, extra, on_opt, ba, usage, a);
  if (code >= 0) return code == 0 ? -1 : code; /* -1: --help, exit 0 */
  if (!a->problem) {
    rr_cli_error("library build", "no spec given (usage: rootless library build SPEC.yaml --db FILE.db)");
    return RR_EXIT_INPUT;
  }
  if (!ba->db) {
    rr_cli_error("library build", "--db FILE.db is required");
    return RR_EXIT_INPUT;
  }
  const rr_CliFile files[] = {{"", a->problem, 0}, {"--db", ba->db, 1}};
  if ((code = rr_cli_distinct_files("library build", files, 2)) != 0) return code;
  long jobs = 1;
  if (ba->jobs && parse_count(ba->jobs, 0, 1024, &jobs) != 0) {
    rr_cli_error("library build", "--jobs: expected an integer in [0, 1024], got '%s'", ba->jobs);
    return RR_EXIT_INPUT;
  }
  if (jobs == 0) jobs = sysconf(_SC_NPROCESSORS_ONLN) > 0 ? sysconf(_SC_NPROCESSORS_ONLN) : 1;
  b->jobs = (int)jobs;
  b->limit = -1;
  if (ba->limit && parse_count(ba->limit, 0, RR_LIBRARY_MAX_ENTRIES, &b->limit) != 0) {
    rr_cli_error("library build", "--limit: expected an integer >= 0, got '%s'", ba->limit);
    return RR_EXIT_INPUT;
  }
  b->sync_full = 1;
  if (ba->sync && strcmp(ba->sync, "full") != 0 && strcmp(ba->sync, "normal") != 0) {
    rr_cli_error("library build", "--sync: expected full or normal, got '%s'", ba->sync);
    return RR_EXIT_INPUT;
  }
  if (ba->sync) b->sync_full = !strcmp(ba->sync, "full");
  *spec = rr_cli_load_problem("library build", a, &code);
  if (!*spec) return code;
  if ((*spec)->library.kind == RR_LIBRARY_NONE) {
    rr_cli_error("library build",
                 "%s: not a library spec: it needs a library: section with kind motion or targets "
                 "(see README.md, `rootless library`)",
                 (*spec)->source);
    return RR_EXIT_INPUT;
  }
  b->kind = (*spec)->library.kind == RR_LIBRARY_TARGETS ? W_PROCESS : W_THREAD;
  b->depth = (*spec)->library.kind == RR_LIBRARY_TARGETS ? 1 : DEPTH;
  if (ba->workers) {
    if (!strcmp(ba->workers, "processes") || !strcmp(ba->workers, "process")) {
      b->kind = W_PROCESS;
    } else if (!strcmp(ba->workers, "threads") || !strcmp(ba->workers, "thread")) {
      if ((*spec)->library.kind == RR_LIBRARY_TARGETS) {
        rr_cli_error("library build",
                     "--workers threads: a targets library plans with Ipopt 3.11 and MUMPS, which "
                     "are not known to be thread-safe; it uses worker processes");
        return RR_EXIT_INPUT;
      }
      b->kind = W_THREAD;
    } else {
      rr_cli_error("library build", "--workers: expected threads or processes, got '%s'", ba->workers);
      return RR_EXIT_INPUT;
    }
  }
  return 0;
}

int rr_library_build_main(int argc, char **argv, int rank, int nranks) {
  (void)rank;
  Build b;
  BuildArgs ba;
  rr_CommonArgs a;
  memset(&b, 0, sizeof b);
  memset(&ba, 0, sizeof ba);
  rr_Problem *spec = NULL;
  char err[1024];
  int created = 0, shared = 0;
  b.lock_fd = -1;
  long run_id = 0;
  unsigned char *done = NULL;
  int code = setup(&b, &ba, &a, argc, argv, &spec);
  if (code != 0) {
    code = code < 0 ? RR_EXIT_OK : code;
    goto out;
  }
  b.spec = spec;
  b.db = ba.db;
  b.quiet = a.quiet;
  b.nranks = nranks;
  b.tty = isatty(fileno(stderr));
  code = rr_library_lock(b.db, &b.lock_fd, &created);
  if (code != 0) goto out;
  rr_Status st = rr_library_create(b.db, spec, &b.lib, err, (int)sizeof err);
  if (st != RR_OK) {
    rr_cli_error("library build", "%s", err);
    code = rr_cli_exit_code(st);
    goto out;
  }
  if (rr_library_set_sync(b.lib, b.sync_full) != RR_OK) {
    rr_cli_error("library build", "%s", rr_library_error(b.lib));
    code = RR_EXIT_INPUT;
    goto out;
  }
  /* what is left to do */
  b.size = rr_library_size(spec);
  done = malloc((size_t)b.size);
  b.todo = malloc((size_t)b.size * sizeof(long));
  b.reply = malloc(sizeof *b.reply);
  if (!done || !b.todo || !b.reply) {
    rr_cli_error("library build", "out of memory for a grid of %ld entries", b.size);
    code = RR_EXIT_INTERNAL;
    goto out;
  }
  if (rr_library_done(b.lib, done) != RR_OK) {
    rr_cli_error("library build", "%s", rr_library_error(b.lib));
    code = RR_EXIT_INPUT;
    goto out;
  }
  for (long i = 0; i < b.size; i++) {
    if (done[i]) b.already++;
    else if (b.limit < 0 || b.ntodo < b.limit) b.todo[b.ntodo++] = i;
  }
  /* the go-ahead to the other ranks, with the spec as resolved here */
  if (nranks > 1) {
    size_t len = 0;
    char *yaml = NULL;
    FILE *tf = tmpfile();
    if (tf && rr_problem_write_yaml(spec, tf) == RR_OK && fflush(tf) == 0) {
      long n = ftell(tf);
      yaml = n >= 0 ? malloc((size_t)n + 1) : NULL;
      rewind(tf);
      if (yaml && fread(yaml, 1, (size_t)n, tf) == (size_t)n) len = (size_t)n;
      else free(yaml), yaml = NULL;
    }
    if (tf) fclose(tf);
    int ok = yaml ? 0 : RR_EXIT_INTERNAL;
    rr_mpi_share_spec(0, &ok, &yaml, &len);
    shared = 1;
    free(yaml);
    if (ok != 0) {
      rr_cli_error("library build", "cannot send the spec to the other ranks");
      code = ok;
      goto out;
    }
  }
  /* the workers: jobs local ones, then one slot per remote rank */
  int nlocal = b.ntodo > 0 ? (b.jobs < b.ntodo ? b.jobs : (int)b.ntodo) : 0;
  b.slots = calloc((size_t)nlocal + (size_t)nranks, sizeof *b.slots);
  if (!b.slots) {
    code = RR_EXIT_INTERNAL;
    goto out;
  }
  signal(SIGPIPE, SIG_IGN);
  /* worker processes are forked with the database closed, so that none holds
   * a copy of the connection (the lock file stays held) */
  if (b.kind == W_PROCESS && nlocal > 0) {
    rr_library_close(b.lib);
    b.lib = NULL;
  }
  for (int i = 0; i < nlocal; i++, b.nslots++)
    if (start_worker(&b, &b.slots[i], err, sizeof err) != 0) {
      rr_cli_error("library build", "%s", err);
      code = RR_EXIT_INTERNAL;
      goto stop;
    }
  if (!b.lib) {
    st = rr_library_create(b.db, spec, &b.lib, err, (int)sizeof err);
    if (st == RR_OK && rr_library_set_sync(b.lib, b.sync_full) != RR_OK) st = RR_ERR_IO;
    if (st != RR_OK) {
      rr_cli_error("library build", "%s", b.lib ? rr_library_error(b.lib) : err);
      code = rr_cli_exit_code(st);
      goto stop;
    }
  }
  for (int r = 1; r < nranks; r++, b.nslots++) {
    b.slots[b.nslots].rank = r;
    b.slots[b.nslots].alive = 1;
    b.slots[b.nslots].task_fd = b.slots[b.nslots].result_fd = -1;
  }
  const char *wk = b.kind == W_THREAD ? "threads" : "processes";
  if (rr_library_run_begin(b.lib, b.jobs, nranks, wk, &run_id) != RR_OK) {
    rr_cli_error("library build", "%s", rr_library_error(b.lib));
    code = RR_EXIT_INPUT;
    goto stop;
  }
  if (!b.quiet)
    fprintf(stderr,
            "rootless library build: %s (%s, %ld entries): %ld stored, %ld to compute with %d %s",
            b.db, rr_library_kind_str(spec->library.kind), b.size, b.already, b.ntodo, nlocal,
            nlocal == 1 ? (b.kind == W_THREAD ? "thread" : "process") : wk);
  if (!b.quiet && nranks > 1) fprintf(stderr, " and %d MPI rank%s", nranks - 1, nranks > 2 ? "s" : "");
  if (!b.quiet && !b.sync_full) fprintf(stderr, " (sync normal)");
  if (!b.quiet) fputc('\n', stderr);
  b.t0 = b.last_show = rr_cli_now();
  run(&b);
  if (b.tty) show(&b, 1); /* the bar as it ends */
stop:
  for (int i = 0; i < b.nslots; i++)
    if (b.slots[i].rank == 0 && (b.slots[i].alive || b.slots[i].has_thread || b.slots[i].pid > 0))
      reap(&b, &b.slots[i], NULL);
  if (b.shown) fputc('\n', stderr);
  b.shown = 0;
  if (code == 0) {
    double el = rr_cli_now() - b.t0;
    long left = b.size - b.already - b.stored;
    const char *outcome = rr_cli_interrupted ? "interrupted" : b.fatal ? "failed" : left ? "partial" : "complete";
    if (run_id > 0) rr_library_run_end(b.lib, run_id, b.stored, outcome);
    if (!b.quiet)
      fprintf(stderr,
              "rootless library build: %s: %ld of %ld entries stored; %ld computed now in %.2f s "
              "(%.2f entries/s), %ld of them %s; %ld left\n",
              b.db, b.already + b.stored, b.size, b.stored, el, el > 0 ? b.stored / el : 0.0,
              b.failed, spec->library.kind == RR_LIBRARY_MOTION ? "failed" : "not reached", left);
    if (b.fatal) {
      rr_cli_error("library build", "%s", b.fatal_msg);
      code = RR_EXIT_INTERNAL;
    } else if (rr_cli_interrupted) {
      rr_cli_error("library build", "interrupted; every stored entry is kept: run the same command to resume");
      code = RR_EXIT_INTERRUPTED;
    } else if (b.lost > 0) {
      rr_cli_error("library build", "%ld entr%s left undone because a worker died; run again to retry",
                   b.lost, b.lost == 1 ? "y" : "ies");
      code = RR_EXIT_NUMERIC;
    }
  }
out:
  if (nranks > 1) {
    if (!shared) {
      int c = code ? code : RR_EXIT_INTERNAL;
      char *none = NULL;
      size_t zero = 0;
      rr_mpi_share_spec(0, &c, &none, &zero);
    } else {
      for (int r = 1; r < nranks; r++) rr_mpi_send_task(r, -1);
    }
  }
  free(b.slots);
  free(b.todo);
  free(b.reply);
  free(done);
  rr_library_close(b.lib);
  rr_library_unlock(ba.db, b.lock_fd, created);
  rr_problem_free(spec);
  rr_cli_args_free(&a);
  return code;
}
