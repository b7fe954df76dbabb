/* cli.h: what the command-line program's files share. */
#ifndef ROOTLESS_CLI_H
#define ROOTLESS_CLI_H

#include <signal.h>
#include <stdio.h>

#include "rootless/problem.h"

/* Exit codes, documented in README.md and `rootless --help`. */
enum {
  RR_EXIT_OK = 0,
  RR_EXIT_INTERNAL = 1,   /* a bug or out of memory */
  RR_EXIT_INPUT = 2,      /* bad input: usage, problem file, unusable output path */
  RR_EXIT_NUMERIC = 3,    /* numerical failure, target not reached */
  RR_EXIT_INTERRUPTED = 130
};

/* Set by SIGINT / SIGTERM; long work polls it and stops cleanly. */
extern volatile sig_atomic_t rr_cli_interrupted;

/* Every subcommand: argv[0] is the command name. Returns the exit code. */
typedef int (*rr_CommandFn)(int argc, char **argv);
int rr_cmd_simulate(int argc, char **argv);
int rr_cmd_analyze(int argc, char **argv);

/* --- shared option handling (args.c) ---------------------------------------- */

/* Options every problem-reading command accepts. */
typedef struct rr_CommonArgs {
  const char *problem;    /* the PROBLEM.yaml positional argument */
  const char **sets;      /* --set KEY=VALUE, in order (argv storage) */
  int nsets;
  int quiet;              /* --quiet */
} rr_CommonArgs;

/* Parse a subcommand's arguments: one positional PROBLEM.yaml and the
 * common options --set KEY=VALUE, --quiet, --help, plus the command's own
 * (extra, NULL-terminated, `val` >= 256; on_opt receives each). Returns -1
 * to go on, or the exit code to return now (0 after --help). a->sets must
 * be freed with rr_cli_args_free. */
struct option;
typedef int (*rr_OptionFn)(int val, const char *arg, void *user);
int rr_cli_parse(const char *cmd, int argc, char **argv, const struct option *extra,
                 rr_OptionFn on_opt, void *user, void (*usage)(FILE *), rr_CommonArgs *a);
void rr_cli_args_free(rr_CommonArgs *a);

/* Print "rootless CMD: message" to stderr (printf-style). */
void rr_cli_error(const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Load the problem named in args; prints the diagnostic and returns NULL on
 * failure with *exit_code set. */
rr_Problem *rr_cli_load_problem(const char *cmd, const rr_CommonArgs *args, int *exit_code);
/* Exit code for a library status. */
int rr_cli_exit_code(rr_Status st);
/* Parse a finite double from a whole string; 0 on success. */
int rr_cli_parse_double(const char *s, double *out);
/* Seconds on a monotonic clock. */
double rr_cli_now(void);

/* --- output files that appear whole or not at all (atomic_file.c) --------- */

typedef struct rr_AtomicFile {
  FILE *f;
  char *path;             /* final name */
  char *tmp;              /* temporary name in the same directory */
} rr_AtomicFile;

/* Open a temporary file beside path. Fails (with a message naming the path
 * and the reason) when the directory is missing or not writable. */
int rr_atomic_open(rr_AtomicFile *af, const char *path, char *err, int errlen);
/* Flush, sync and rename over path. Returns 0 on success. */
int rr_atomic_commit(rr_AtomicFile *af, char *err, int errlen);
/* Close and remove the temporary file (safe to call after commit). */
void rr_atomic_abort(rr_AtomicFile *af);

/* --- progress on a terminal (progress.c) -------------------------------------- */

typedef struct rr_Progress {
  const char *label;
  double start, last;     /* wall clock (s) */
  int tty, shown;
  int quiet;
} rr_Progress;

void rr_progress_start(rr_Progress *p, const char *label, int quiet);
/* Report the fraction done with a short detail; throttled to 5 Hz, drawn
 * only when stderr is a terminal and the work has run for a second. */
void rr_progress_update(rr_Progress *p, double fraction, const char *detail);
void rr_progress_end(rr_Progress *p);

/* --- trajectories (trajectory_csv.c) ------------------------------------------- */

#include "rootless/observe.h"
#include "rootless/sim.h"

/* Write the header row of a trajectory CSV for a robot with nj joints. */
void rr_csv_header(FILE *f, int nj);
/* Write one row. */
void rr_csv_row(FILE *f, const rr_Observation *o, int nj);

/* Simulate a problem from its initial state and call back at every output
 * time (the initial time included) with the observation and the integrator
 * state y. The callback returns nonzero to stop. */
typedef int (*rr_SampleFn)(const rr_Observation *o, const double *y, void *user);
typedef struct rr_RunResult {
  rr_Status status;
  char message[1024];
  rr_SimStats stats;
  double wall_time;       /* s */
  double t_end;           /* the time reached */
  double quad[RR_NQUAD];
} rr_RunResult;
void rr_cli_run(const rr_Problem *p, const rr_Model *m, const rr_Gait *g, rr_SampleFn fn,
                void *user, rr_Progress *progress, rr_RunResult *res);

#endif
