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

/* --- signals (interrupt.c) ------------------------------------------------- */

/* Set by SIGINT / SIGTERM / SIGHUP; long work polls it and stops cleanly. */
extern volatile sig_atomic_t rr_cli_interrupted;
/* Install the handlers (main, once). A second signal removes the registered
 * temporaries and exits 130 at once. */
void rr_cli_signals_install(void);
/* Register a temporary file's name (the string must stay valid until
 * forgotten) to be unlinked on that hard exit; returns a slot for
 * rr_cli_temp_forget, or -1 when all slots are taken. */
int rr_cli_temp_register(const char *path);
void rr_cli_temp_forget(int slot);

/* --- one file for two roles (outputs.c) ------------------------------------- */

/* A file a command names: its option ("--out", or "" for a positional
 * argument), its path (NULL: not given, skipped) and whether it is written. */
typedef struct rr_CliFile {
  const char *option;
  const char *path;
  int output;
} rr_CliFile;

/* Refuse any output that is the same file as an input or as another output:
 * the same device and inode (so also through symbolic and hard links), or,
 * for outputs that do not exist yet, the same name in the same directory.
 * Character devices (/dev/null, a terminal) and "-" are exempt. Returns 0,
 * or RR_EXIT_INPUT after printing "rootless CMD: --out X is the same file
 * as PROBLEM.yaml ..."; nothing is touched either way. */
int rr_cli_distinct_files(const char *cmd, const rr_CliFile *files, int n);

/* Every subcommand: argv[0] is the command name. Returns the exit code. */
typedef int (*rr_CommandFn)(int argc, char **argv);
int rr_cmd_simulate(int argc, char **argv);
int rr_cmd_analyze(int argc, char **argv);
int rr_cmd_plan(int argc, char **argv);
int rr_cmd_library(int argc, char **argv);

/* `plan --library FILE.db` (cmd_library.c), checked to be for p's robot: a
 * targets library gives *warm, its reached entry nearest to p's target
 * (moved into the library's frame); a motion library gives *motions
 * (malloc'd, NULL when none; *nmotions), its entries that simulated, the
 * gait-cycle map's samples; *is_motion says which. 0, or the exit code
 * after printing why. */
struct rr_LibraryEntry;
int rr_cli_library_plan(const char *db, const rr_Problem *p, int quiet, struct rr_LibraryEntry *warm,
                        rr_MapMotion **motions, int *nmotions, int *is_motion);
int rr_cmd_bench(int argc, char **argv);

/* --- shared option handling (args.c) ---------------------------------------- */

/* Options every problem-reading command accepts. */
typedef struct rr_CommonArgs {
  const char *problem;    /* the PROBLEM.yaml positional argument */
  const char **sets;      /* --set KEY=VALUE, in order (argv storage) */
  int nsets;
  int quiet;              /* --quiet */
  const char *warned;     /* a key whose warnings the command gives itself (--target's phi) */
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
/* The one getopt loop every command's parsing goes through: options and
 * positional arguments in any order; on_opt gets each option (its val and
 * value), on_arg each positional; both return -1 to go on or an exit code
 * to return now; after "--" every argument is positional. A missing value
 * or an unknown option is reported here ("option '--x' needs a value",
 * "unknown option"), exit 2. */
typedef int (*rr_ArgFn)(const char *arg, void *user);
int rr_cli_getopt(const char *cmd, int argc, char **argv, const struct option *opts,
                  rr_OptionFn on_opt, rr_ArgFn on_arg, void *user);
void rr_cli_args_free(rr_CommonArgs *a);

/* Print "rootless CMD: message" to stderr (printf-style). */
void rr_cli_error(const char *cmd, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Load the problem named in args; prints the diagnostic and returns NULL on
 * failure with *exit_code set. Prints the problem's warnings (angles that
 * look like degrees: rr_problem_warnings) as "rootless CMD: warning: ...". */
rr_Problem *rr_cli_load_problem(const char *cmd, const rr_CommonArgs *args, int *exit_code);
/* rr_problem_load, reading the file bounded (64 MiB) and interruptibly
 * (rr_cli_interrupted: RR_ERR_INTERRUPTED). */
rr_Status rr_cli_problem_load(const char *path, const char *const *sets, int nsets,
                              rr_Problem **out, rr_ProblemError *perr);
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
  char *tmp;              /* temporary name in the same directory, while one exists */
  char *dir;              /* the directory of path (an unnamed temporary: O_TMPFILE) */
  int slot;               /* rr_cli_temp_register's slot for tmp, or -1 */
  int unnamed;            /* the temporary has no name until commit */
  int named;              /* tmp exists on disk (to unlink on abort) */
  int keep_mode;          /* replacing a file: its permission bits */
  unsigned mode;
} rr_AtomicFile;

/* Open a temporary file for path in its directory (unnamed where the file
 * system allows, else PATH.tmp.XXXXXX, locked while written), after
 * removing stale temporaries of earlier runs for the same path. Fails (with
 * a message naming the path and the reason) when the directory is missing
 * or not writable. A replaced file's permission bits are kept; a new file
 * gets the umask's. */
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
  int bar;                /* draw a bar of the fraction (set after start) */
  double log_every;       /* not on a terminal: a plain line this often (s); 0: silent */
} rr_Progress;

void rr_progress_start(rr_Progress *p, const char *label, int quiet);
/* Report the fraction done with a short detail; throttled to 5 Hz, drawn
 * only when stderr is a terminal and the work has run for a second (or as a
 * line every log_every s when it is not). The ETA is extrapolated from the
 * fraction. */
void rr_progress_update(rr_Progress *p, double fraction, const char *detail);
/* The same with the ETA given (s; negative: not known yet). */
void rr_progress_report(rr_Progress *p, double fraction, double eta, const char *detail);
void rr_progress_end(rr_Progress *p);

/* --- trajectories (rootless/trajectory.h, rootless/run.h) ----------------- */

#include "rootless/observe.h"
#include "rootless/run.h"
#include "rootless/sim.h"
#include "rootless/trajectory.h"

/* Write the robot as `#` comment lines (which CSV readers skip) before the
 * header row of a trajectory CSV, so plot and animate need nothing but the
 * file (read back by rr_trajectory_read, in the same file, trajectory_read.c):
 *   # robot.links: N / # robot.length: L1,...,LN / # nominal.type: RPR|PPR */
void rr_csv_robot(FILE *f, const rr_Problem *p);

/* rr_run of a problem's run (its simulation settings, initial pose) under
 * gait g on model m, stopped by SIGINT/SIGTERM (rr_cli_interrupted), with a
 * progress line when progress is not NULL. */
void rr_cli_run(const rr_Problem *p, const rr_Model *m, const rr_Gait *g, rr_SampleFn fn,
                void *user, rr_Progress *progress, rr_RunResult *res);

/* --- figures and animations (trajectory_read.c, body_geometry.c,
 *     figure_opts.c, gnuplot.c, animate_html.c) ----------------------------- */

/* A trajectory CSV read back into memory: the header's column names and every
 * row, all values finite, t strictly increasing. Any CSV with the columns
 * t, x, y, phi, q1..q{nj} is accepted; other columns are looked up by name. */
typedef struct rr_Trajectory {
  char *source;           /* file name, or a label for in-memory data (owned) */
  int ncols;
  char **names;           /* (ncols) column names (owned) */
  long nrows, cap;
  double *v;              /* (nrows x ncols) row-major values (owned) */
  int nj;                 /* number of joint columns q1..q{nj} (links - 1) */
  /* the robot, from the file's comment header (rr_csv_robot) when it has one */
  int nlinks;             /* 0: not in the file */
  double *length;         /* (nlinks) link lengths (m) (owned) */
  char nominal[8];        /* "RPR", "PPR", or "" when not in the file */
} rr_Trajectory;

/* Read a trajectory CSV. Returns 0, or RR_EXIT_INPUT with err saying what is
 * wrong ("FILE:LINE: ..."): unreadable file, no header, a missing t/x/y/phi/q1
 * column, a row of the wrong arity, a non-numeric or non-finite value, time
 * not increasing, no rows; RR_EXIT_INTERNAL when out of memory. */
int rr_trajectory_read(const char *path, rr_Trajectory *tr, char *err, int errlen);
/* An empty trajectory with the columns of rr_csv_header for nj joints, to fill
 * with rr_trajectory_append (e.g. from a planner's samples). 0 or RR_EXIT_INTERNAL. */
int rr_trajectory_init(rr_Trajectory *tr, const char *label, int nj);
/* Append one observation as a row (the columns and order of rr_csv_row): 0,
 * RR_EXIT_NUMERIC when a value is not finite, or RR_EXIT_INTERNAL. */
int rr_trajectory_append(rr_Trajectory *tr, const rr_Observation *o);
/* Column index of name, or -1. */
int rr_trajectory_col(const rr_Trajectory *tr, const char *name);
/* Check that every name in the NULL-terminated list is a column; otherwise
 * RR_EXIT_INPUT with err naming the first missing one. */
int rr_trajectory_require(const rr_Trajectory *tr, const char *const *names, char *err, int errlen);
void rr_trajectory_free(rr_Trajectory *tr);

/* Joint positions of the body (MODEL.md section 1): xy[0] = head tip p_0,
 * xy[i] = p_{i-1} - l_i e(phi_i) for i = 1..nj+1, phi_{i+1} = phi_i + q_i.
 * pose (3), q (nj), length (nj+1), xy ((nj+2) x 2), caller's storage. */
void rr_body_points(const double pose[3], const double *q, int nj, const double *length,
                    double *xy);
/* The body of row r of a trajectory into xy ((nj+2) x 2). */
void rr_trajectory_body(const rr_Trajectory *tr, long r, const double *length, double *xy);

/* A target pose to draw: the head pose (x, y, phi) and its tolerances
 * (position in m, heading in rad; 0 = not drawn). */
typedef struct rr_FigureTarget {
  int set;
  double pose[3];
  double position_tol, heading_tol;
} rr_FigureTarget;

/* Options plot and animate share: where link lengths and the target come from. */
typedef struct rr_FigureOpts {
  const char *problem;    /* --problem PROBLEM.yaml: link lengths from robot.length */
  const char **sets;      /* --set KEY=VALUE applied to it (argv storage) */
  int nsets;
  const char *length;     /* --length L or L1,L2,...: link lengths (m) */
  const char *target;     /* --target X,Y,PHI */
  const char *tolerance;  /* --tolerance POS[,HEADING] */
  const char *plan;       /* --plan RESULT.json: target from a plan result */
} rr_FigureOpts;

/* Resolve the link lengths of tr's robot (tr->nj + 1 links) from --problem
 * (with --set) or --length, else from the file's robot header, into *length
 * (malloc'd, caller frees). Without any, *length is NULL and 0 is returned
 * when !required; otherwise an exit code after printing the reason as
 * "rootless CMD: ...". */
int rr_figure_lengths(const char *cmd, const rr_FigureOpts *o, const rr_Trajectory *tr,
                      int required, double **length);
/* Resolve the target from --plan, --target and --tolerance (later ones win).
 * Returns 0, or an exit code after printing the reason. */
int rr_figure_target(const char *cmd, const rr_FigureOpts *o, rr_FigureTarget *t);
/* A JSON file (a plan result) read with the input cap (read_bounded.h) and
 * parsed by libfyaml into *doc (fy_document_destroy it). 0, or the exit code
 * with err saying why ("PATH: larger than 64 MiB ..."). */
struct fy_document;
int rr_figure_read_json(const char *path, struct fy_document **doc, char *err, int errlen);
/* Append the getopt_long entries of the shared options (--problem --set
 * --length --target --tolerance --plan, values 300..305) to opts at index n;
 * returns the new count. rr_figure_opt stores one; 1 when it was one of them. */
int rr_figure_add_options(struct option *opts, int n);
int rr_figure_opt(rr_FigureOpts *o, int val, const char *arg);

/* The figure formats plot writes, by the output's extension. */
typedef enum rr_FigureFormat { RR_FIGURE_SVG, RR_FIGURE_PNG, RR_FIGURE_PDF } rr_FigureFormat;

/* Run gnuplot (ROOTLESS_GNUPLOT, else `gnuplot` on PATH) on the script in
 * `script` (rewound and read as its standard input), copying its standard
 * output into out (out_name names it in messages), which must then hold a
 * whole figure of fmt (an SVG ending in </svg>, a PNG ending in its IEND
 * chunk, a PDF ending in %%EOF). Returns 0; RR_EXIT_INTERNAL with err saying
 * why when gnuplot cannot be started (the message says how to install it),
 * reports an error (its message quoted) or exits 0 without a whole figure;
 * RR_EXIT_INPUT when writing out fails (err with the reason: a full disk);
 * RR_EXIT_INTERRUPTED after SIGINT/SIGTERM/SIGHUP, gnuplot ended. gnuplot
 * never outlives the process (PR_SET_PDEATHSIG). */
int rr_gnuplot_run(FILE *script, FILE *out, const char *out_name, rr_FigureFormat fmt, char *err,
                   int errlen);
/* Write text to a gnuplot script as an inert single-quoted string (no
 * backquote, macro or new command can come of it: gnuplot_text.c). Every
 * string of a user or a file reaches a script through this. */
void rr_gp_string(FILE *f, const char *text);

/* Write a self-contained HTML page (inline script and data, no network) that
 * plays the trajectory on a canvas: play/pause, time slider, speed, head path
 * trail, and the target (NULL or !set: none). length (nj+1) link lengths (m).
 * title may be NULL. The page reads ?t=T (show time T, paused), ?speed=S,
 * ?play=0|1 and ?w=W&h=H (a fixed canvas size in CSS pixels), and keeps a machine-readable state in <pre id="probe"> (time,
 * frame, and the world-to-canvas map: px = ox + scale x, py = oy - scale y in
 * CSS pixels from the canvas's top-left at canvas_left, canvas_top), which is
 * how tests/cli/test_animate_cli.sh checks it. Returns 0, or -1 when writing
 * fails (errno set). */
int rr_animate_write(FILE *f, const rr_Trajectory *tr, const double *length,
                     const rr_FigureTarget *target, const char *title);

int rr_cmd_plot(int argc, char **argv);
int rr_cmd_animate(int argc, char **argv);

#endif
