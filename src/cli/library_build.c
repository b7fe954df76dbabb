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
 * Local workers of either kind are the worker pool's (pool.c): a task is a
 * grid index, a reply an rr_Reply. The writer keeps two tasks in flight per
 * worker of a motion library, so a worker never waits for a commit (one for
 * targets, whose entries take seconds: a queued task would only unbalance
 * the work). A worker process that dies is replaced (64 times at most); it
 * dies with the build (PR_SET_PDEATHSIG).
 *
 * Resuming: the entries already stored are read first and skipped. Each
 * entry commits in its own transaction as its reply arrives, so a build
 * killed at any moment loses only the entries in flight, and the next run
 * computes exactly those. A lock on the database file itself
 * (library_lock.c) keeps a second build off it, whatever name it is given. */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/library_build.h"
#include "pool.h"

/* tasks in flight per worker: 2 hides the commit behind the next entry of a
 * motion library (entries of milliseconds); a targets entry takes seconds,
 * and a second task queued behind a slow plan would only unbalance the work */
enum { DEPTH = 2, MAX_RESPAWNS = 64 };

typedef struct Rank {
  int rank;          /* an MPI rank > 0 */
  int inflight;      /* tasks sent whose replies have not arrived */
} Rank;

typedef struct Build {
  const rr_Problem *spec;
  rr_Library *lib;
  const char *db;
  rr_PoolKind kind;
  int jobs, nranks, quiet, depth, sync_full;
  long size, limit;
  long *todo, ntodo, next;
  long stored, failed, already, lost;
  int fatal, stopping;
  char fatal_msg[1024];
  rr_Pool *pool;     /* the local workers */
  Rank *ranks;       /* the remote ones */
  int nremote;
  rr_Reply *reply;   /* scratch for one reply */
  double t0;
  rr_Progress pg;
  int lock_fd;       /* library_lock.c's lock on the database, or -1 */
} Build;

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

/* a worker's state: its rr_LibraryWorker (or why there is none) and a reply */
typedef struct WorkerState {
  rr_LibraryWorker *w;
  char err[400];
  rr_Reply r; /* every byte defined: it goes through a socket or MPI whole */
} WorkerState;

static void *worker_begin(void *ctx) {
  WorkerState *s = calloc(1, sizeof *s);
  if (s) s->w = rr_library_worker_create(((const Build *)ctx)->spec, s->err, (int)sizeof s->err);
  return s;
}

static void worker_end(void *state) {
  WorkerState *s = state;
  if (s) rr_library_worker_destroy(s->w);
  free(s);
}

/* in a forked worker: the lock stays the parent's alone */
static void worker_after_fork(void *ctx) {
  const Build *b = ctx;
  if (b->lock_fd >= 0) close(b->lock_fd);
}

/* never touches the parent's database connection: compute and reply */
static void worker_job(void *state, long idx, rr_PoolChannel *ch) {
  WorkerState *s = state;
  if (!s) return; /* no memory: a reply of nothing, an error below */
  rr_library_reply(s->w, s->err, idx, &s->r);
  rr_pool_result(ch, &s->r, sizeof s->r);
}

/* --- progress ------------------------------------------------------------------------------ */

static void show(Build *b) {
  double el = rr_cli_now() - b->t0;
  long done = b->already + b->stored, total = b->size;
  double frac = total > 0 ? (double)done / (double)total : 1.0;
  double rate = el > 0 ? b->stored / el : 0.0;
  long left = b->ntodo - b->stored - b->lost; /* of this run's, not yet stored */
  char detail[128];
  snprintf(detail, sizeof detail, "%ld/%ld entries, %.2f entries/s", done, total, rate);
  rr_progress_report(&b->pg, frac, rate > 0 ? ceil(left / rate) : -1.0, detail);
}

/* --- the writer ------------------------------------------------------------------------------ */

static void set_fatal(Build *b, const char *msg) {
  if (b->fatal) return;
  b->fatal = 1;
  snprintf(b->fatal_msg, sizeof b->fatal_msg, "%s", msg);
}

/* One reply, from a local worker or a rank. */
static void handle(Build *b, const rr_Reply *r) {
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

static long next_task(void *user) {
  Build *b = user;
  return !b->stopping && b->next < b->ntodo ? b->todo[b->next++] : -1;
}

/* a local worker's reply, or a task its worker took with it */
static void local_done(void *user, const rr_PoolOutcome *o) {
  Build *b = user;
  if (o->data && o->len == sizeof *b->reply) {
    memcpy(b->reply, o->data, sizeof *b->reply);
    handle(b, b->reply);
  } else if (o->ended) {
    b->lost++; /* left for the next run (not retried now: it may be what killed it) */
  } else {
    char msg[128];
    snprintf(msg, sizeof msg, "entry %ld: its worker sent no reply (out of memory?)", o->job);
    set_fatal(b, msg);
  }
}

static const char *death_text(int status, char *buf, size_t n) {
  if (WIFSIGNALED(status)) snprintf(buf, n, "killed by signal %d", WTERMSIG(status));
  else if (WIFEXITED(status)) snprintf(buf, n, "exited with code %d", WEXITSTATUS(status));
  else snprintf(buf, n, "ended");
  return buf;
}

static void local_died(void *user, pid_t pid, int wstatus, long first, int n, int respawned) {
  Build *b = user;
  (void)respawned;
  if (b->stopping || b->quiet) return;
  char how[64];
  rr_progress_end(&b->pg);
  fprintf(stderr,
          "rootless library build: a worker (pid %ld) %s; %d entr%s (from %ld) left for the next run\n",
          (long)pid, death_text(wstatus, how, sizeof how), n, n == 1 ? "y" : "ies", first);
}

static int start_pool(Build *b, int nlocal, char *err, size_t errlen) {
  rr_PoolConfig c;
  memset(&c, 0, sizeof c);
  c.kind = b->kind;
  c.workers = nlocal;
  c.depth = b->depth;
  c.max_respawns = MAX_RESPAWNS;
  c.ctx = b; /* the workers read b->spec alone */
  c.after_fork = worker_after_fork;
  c.begin = worker_begin;
  c.end = worker_end;
  c.job = worker_job;
  c.user = b;
  c.next = next_task;
  c.done = local_done;
  c.died = local_died;
  b->pool = rr_pool_create(&c, err, errlen);
  return b->pool ? 0 : -1;
}

static int ranks_busy(const Build *b) {
  for (int i = 0; i < b->nremote; i++)
    if (b->ranks[i].inflight > 0) return 1;
  return 0;
}

static void dispatch_ranks(Build *b) {
  for (int i = 0; i < b->nremote; i++) {
    Rank *r = &b->ranks[i];
    while (r->inflight < b->depth && b->next < b->ntodo) {
      if (rr_mpi_send_task(r->rank, b->todo[b->next]) != 0) {
        set_fatal(b, "MPI: cannot send a task");
        return;
      }
      r->inflight++;
      b->next++;
    }
  }
}

/* Stop handing out work; ask every worker to end after what it holds (and
 * the local processes to stop now, after an interrupt). */
static void stop_all(Build *b) {
  b->stopping = 1;
  if (b->pool) rr_pool_stop(b->pool, rr_cli_interrupted && b->kind == RR_POOL_PROCESSES);
}

static void poll_ranks(Build *b) {
  int from = 0, got;
  while ((got = rr_mpi_poll_reply(b->reply, &from)) == 1) {
    for (int i = 0; i < b->nremote; i++)
      if (b->ranks[i].rank == from && b->ranks[i].inflight > 0) b->ranks[i].inflight--;
    handle(b, b->reply);
  }
  if (got < 0) set_fatal(b, "MPI: cannot receive a reply");
}

static void run(Build *b) {
  double stop_time = 0;
  for (;;) {
    if ((rr_cli_interrupted || b->fatal) && !b->stopping) {
      stop_all(b);
      stop_time = rr_cli_now();
    }
    if (!b->stopping) dispatch_ranks(b);
    if (b->pool) rr_pool_step(b->pool, b->nranks > 1 ? 2 : 200);
    if (b->nranks > 1) poll_ranks(b);
    int busy = (b->pool && rr_pool_inflight(b->pool) > 0) || ranks_busy(b);
    if (!busy && (b->stopping || b->next >= b->ntodo)) break;
    if ((!b->pool || rr_pool_alive(b->pool) == 0) && b->nremote == 0) {
      set_fatal(b, "every worker died");
      break;
    }
    /* remote ranks of an interrupted run may be gone: do not wait for ever */
    if (b->stopping && b->nranks > 1 && rr_cli_now() - stop_time > 5.0) break;
    show(b);
  }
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
  b->kind = (*spec)->library.kind == RR_LIBRARY_TARGETS ? RR_POOL_PROCESSES : RR_POOL_THREADS;
  b->depth = (*spec)->library.kind == RR_LIBRARY_TARGETS ? 1 : DEPTH;
  if (ba->workers) {
    if (!strcmp(ba->workers, "processes") || !strcmp(ba->workers, "process")) {
      b->kind = RR_POOL_PROCESSES;
    } else if (!strcmp(ba->workers, "threads") || !strcmp(ba->workers, "thread")) {
      if ((*spec)->library.kind == RR_LIBRARY_TARGETS) {
        rr_cli_error("library build",
                     "--workers threads: a targets library plans with Ipopt 3.11 and MUMPS, which "
                     "are not known to be thread-safe; it uses worker processes");
        return RR_EXIT_INPUT;
      }
      b->kind = RR_POOL_THREADS;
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
  b.ranks = calloc((size_t)nranks, sizeof *b.ranks);
  if (!b.ranks) {
    code = RR_EXIT_INTERNAL;
    goto out;
  }
  /* worker processes are forked with the database closed, so that none holds
   * a copy of the connection (the lock file stays held) */
  if (b.kind == RR_POOL_PROCESSES && nlocal > 0) {
    rr_library_close(b.lib);
    b.lib = NULL;
  }
  signal(SIGPIPE, SIG_IGN);
  if (nlocal > 0 && start_pool(&b, nlocal, err, sizeof err) != 0) {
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
  for (int r = 1; r < nranks; r++) {
    b.ranks[b.nremote].rank = r;
    b.ranks[b.nremote++].inflight = 0;
  }
  const char *wk = b.kind == RR_POOL_THREADS ? "threads" : "processes";
  if (rr_library_run_begin(b.lib, b.jobs, nranks, wk, &run_id) != RR_OK) {
    rr_cli_error("library build", "%s", rr_library_error(b.lib));
    code = RR_EXIT_INPUT;
    goto stop;
  }
  if (!b.quiet)
    fprintf(stderr,
            "rootless library build: %s (%s, %ld entries): %ld stored, %ld to compute with %d %s",
            b.db, rr_library_kind_str(spec->library.kind), b.size, b.already, b.ntodo, nlocal,
            nlocal == 1 ? (b.kind == RR_POOL_THREADS ? "thread" : "process") : wk);
  if (!b.quiet && nranks > 1) fprintf(stderr, " and %d MPI rank%s", nranks - 1, nranks > 2 ? "s" : "");
  if (!b.quiet && !b.sync_full) fprintf(stderr, " (sync normal)");
  if (!b.quiet) fputc('\n', stderr);
  b.t0 = rr_cli_now();
  rr_progress_start(&b.pg, "rootless library build:", b.quiet);
  b.pg.bar = 1;
  b.pg.log_every = 10.0; /* not on a terminal: a line every 10 s */
  run(&b);
stop:
  rr_pool_destroy(b.pool); /* each worker ends after what it holds, and is reaped */
  b.pool = NULL;
  rr_progress_end(&b.pg);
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
  free(b.ranks);
  free(b.todo);
  free(b.reply);
  free(done);
  rr_library_close(b.lib);
  rr_library_unlock(ba.db, b.lock_fd, created);
  rr_problem_free(spec);
  rr_cli_args_free(&a);
  return code;
}
