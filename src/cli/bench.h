/* bench.h: what `rootless bench`'s files share (cmd_bench.c: arguments,
 * problems and the run list; bench_spawn.c: worker processes; bench_worker.c:
 * one plan in a worker; bench_report.c: bench.csv and summary.md). */
#ifndef ROOTLESS_CLI_BENCH_H
#define ROOTLESS_CLI_BENCH_H

#include <sys/types.h>

#include "cli/cli.h"

#define RR_BENCH_MAX_SOLVERS 16

/* One problem file of the set. */
typedef struct rr_BenchProblem {
  char *path;             /* as found (owned) */
  char *name;             /* the file name without directory and .yaml (owned) */
  char *description;      /* the problem's description: (owned) */
  rr_Expect expect;
  rr_PlanMode mode;
  rr_Objective objective;
  int links;
  int nparams;            /* gait variables (4 per node, and T when free) */
  int ok;                 /* loaded and checked; skipped otherwise */
  char *error;            /* why it was skipped (owned; NULL when ok) */
  int ordinal;            /* 1-based among the problems that run */
} rr_BenchProblem;

/* One plan: a problem with a solver, one of --repeat runs. */
typedef enum rr_BenchState { RR_RUN_PENDING = 0, RR_RUN_RUNNING, RR_RUN_DONE } rr_BenchState;
typedef struct rr_BenchRun {
  int problem, solver, rep;
  rr_BenchState state;
  double started;         /* monotonic clock (s) */
  int term_sent;          /* stopped: by the timeout or an interrupt */
  /* the outcome */
  int have_row;           /* the worker reported a plan result */
  char status[16];        /* reached, not_reached, infeasible, failed, stopped */
  double position_error, heading_error, objective, wall_time;
  long iterations;
  double simulations;
  long rhs_evaluations;
  char solver_status[64];
  int exit_code;          /* the worker's; -1 when killed by a signal */
  char note[160];         /* why there is no row, or what went wrong */
} rr_BenchRun;

typedef struct rr_Bench {
  rr_BenchProblem *problems;
  int nproblems;
  int nrunnable;          /* problems that loaded */
  char solvers[RR_BENCH_MAX_SOLVERS][32];
  int nsolvers;
  int repeat, jobs;
  double timeout;         /* s per run; 0: none */
  const char *out;        /* output directory */
  char work[4200];        /* the run directory being built beside it (cmd_bench.c) */
  const char **sets;      /* --set overrides for every problem (argv storage) */
  int nsets;
  int quiet;
  rr_BenchRun *runs;      /* problem-major, then solver, then repeat */
  int nruns;
  char self[4096];        /* this program, to run as the workers */
  char command[2048];     /* the command line, for the summary */
  double elapsed;         /* s, the whole bench */
} rr_Bench;

/* The run directory (bench_rundir.c): make OUT and the temporary run
 * directory b->work inside it (0, or -1 with a message on stderr); move the
 * finished run into OUT whole (0, or -1 with err set); remove b->work. */
int rr_bench_rundir_begin(rr_Bench *b);
int rr_bench_rundir_commit(rr_Bench *b, char *err, int errlen);
void rr_bench_rundir_discard(rr_Bench *b);

/* File-name form of a solver ("nlopt:cobyla" -> "nlopt-cobyla"). */
void rr_bench_solver_stem(const char *solver, char *out, size_t len);

/* Run every run of b->runs, b->jobs at a time, each in a worker process
 * (`rootless bench --worker`), with progress on a terminal. Returns 0, or
 * RR_EXIT_INTERRUPTED after SIGINT/SIGTERM (the workers are stopped). */
int rr_bench_execute(rr_Bench *b);

/* The worker: `rootless bench --worker PROBLEM.yaml --solver S [--json FILE]
 * [--set KEY=VALUE]...`: plan once and print one tab-separated row on
 * standard output. Exit 0 after any plan outcome, 2 for bad input. */
int rr_bench_worker(int argc, char **argv);
/* Parse a worker's row into r; 0 on success. */
int rr_bench_parse_row(const char *line, rr_BenchRun *r);

/* bench.csv (one row per problem and solver; wall time the median of the
 * repeats) and the Markdown summary. 0, or -1 with err set. */
int rr_bench_write_csv(const rr_Bench *b, const char *path, char *err, int errlen);
int rr_bench_write_summary(const rr_Bench *b, const char *path, char *err, int errlen);

#endif
