/* cmd_library.c: `rootless library build|query|export|info`, and the warm
 * start of `rootless plan --library`. The build itself is library_build.c. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/library_build.h"
#include "rootless/library.h"
#include "rr_math.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless library build SPEC.yaml --db FILE.db [--jobs J] [...]\n"
          "       rootless library query --db FILE.db --target X,Y,PHI [--k K] [--reached]\n"
          "       rootless library query --db FILE.db --motion FORWARD,LATERAL,TURN [--k K]\n"
          "       rootless library export --db FILE.db (--csv FILE.csv | --spec FILE.yaml | both)\n"
          "       rootless library info --db FILE.db\n\n"
          "Gait libraries: tables of what gaits do (kind motion: the motion per gait cycle\n"
          "over a grid of gait parameters) or of plans to target poses (kind targets), kept\n"
          "in SQLite. `rootless library SUBCOMMAND --help` for each; README.md\n"
          "(`rootless library`) for the spec format, the schema and the metrics.\n\n"
          "exit codes: 0 ok, 1 internal error (a database write failed), 2 bad input\n"
          "(usage, a spec, a file that is not a library or one of another spec, an\n"
          "unusable output path), 3 build: entries left undone because their worker died,\n"
          "130 interrupted (build: run again to resume)\n");
}

/* --- shared bits ---------------------------------------------------------------------- */

/* "X,Y,PHI": three finite numbers (or `free` where allowed, as NaN) */
static int parse_triple(const char *s, int allow_free, double v[3]) {
  char buf[200], *save = NULL;
  if (strlen(s) >= sizeof buf) return -1;
  snprintf(buf, sizeof buf, "%s", s);
  int n = 0;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save), n++) {
    while (*t == ' ') t++;
    if (n >= 3) return -1;
    if (allow_free && !strcmp(t, "free")) v[n] = NAN;
    else if (rr_cli_parse_double(t, &v[n]) != 0) return -1;
  }
  return n == 3 ? 0 : -1;
}

static rr_Library *open_db(const char *cmd, const char *db, int *code) {
  char err[1200];
  rr_Library *lib = NULL;
  if (!db) {
    rr_cli_error(cmd, "--db FILE.db is required");
    *code = RR_EXIT_INPUT;
    return NULL;
  }
  rr_Status st = rr_library_open(db, &lib, err, (int)sizeof err);
  if (st != RR_OK) {
    rr_cli_error(cmd, "%s", err);
    *code = rr_cli_exit_code(st);
    return NULL;
  }
  *code = 0;
  return lib;
}

static void print_value(double v) {
  if (isnan(v)) printf(" %14s", "-");
  else printf(" %14.8g", v);
}

/* --- build ---------------------------------------------------------------------------- */

static int cmd_build(int argc, char **argv) {
  int rank = 0, size = 1;
  if (rr_mpi_start(NULL, NULL, &rank, &size) != 0) return RR_EXIT_INPUT;
  if (rank == 0) {
    int code = rr_library_build_main(argc, argv, 0, size);
    if (size > 1) rr_mpi_finish(code);
    return code;
  }
  /* a worker rank: the spec comes from rank 0, resolved */
  int code = 0;
  char *yaml = NULL;
  size_t len = 0;
  if (rr_mpi_share_spec(rank, &code, &yaml, &len) != 0) code = RR_EXIT_INTERNAL;
  rr_Problem *spec = NULL;
  rr_ProblemError pe;
  if (code == 0 && rr_problem_parse(yaml, len, "rank 0's spec", NULL, 0, &spec, &pe) != RR_OK) {
    rr_cli_error("library build", "rank %d: %s", rank, pe.message);
    code = RR_EXIT_INTERNAL;
  }
  free(yaml);
  if (code == 0) code = rr_mpi_serve(spec);
  rr_problem_free(spec);
  rr_mpi_finish(code == RR_EXIT_INTERNAL ? code : 0);
  return code;
}

/* --- query ----------------------------------------------------------------------------- */

static void query_usage(FILE *f) {
  fprintf(f,
          "usage: rootless library query --db FILE.db --target X,Y,PHI [--k K] [--reached]\n"
          "                              [--heading-scale RHO]\n"
          "       rootless library query --db FILE.db --motion FORWARD,LATERAL,TURN [--k K]\n"
          "                              [--heading-scale RHO]\n\n"
          "The K (default 5) entries nearest to a target pose (a targets library; a\n"
          "component may be `free`) or to a wanted motion per gait cycle (a motion\n"
          "library: forward and lateral displacement in m, turn in rad), by\n"
          "  d = sqrt(dx^2 + dy^2 + (RHO dphi)^2)\n"
          "with dphi wrapped to [-pi, pi] for poses, and RHO (m/rad) by default L/sqrt(12),\n"
          "L the robot's length. --reached: only entries whose plan reached its target.\n"
          "One line per entry on standard output, nearest first, after a header line.\n\n"
          "exit codes: 0 ok, 2 bad input (usage, a file that is not a library, a query\n"
          "of the wrong kind)\n");
}

typedef struct QueryArgs {
  const char *db, *target, *motion, *k, *rho;
  int reached;
} QueryArgs;

enum { OPT_DB = 256, OPT_TARGET, OPT_MOTION, OPT_K, OPT_RHO, OPT_REACHED, OPT_CSV, OPT_SPEC };

static int query_opt(int val, const char *arg, void *user) {
  QueryArgs *a = user;
  switch (val) {
    case OPT_DB: a->db = arg; break;
    case OPT_TARGET: a->target = arg; break;
    case OPT_MOTION: a->motion = arg; break;
    case OPT_K: a->k = arg; break;
    case OPT_RHO: a->rho = arg; break;
    case OPT_REACHED: a->reached = 1; break;
  }
  return -1;
}

static void print_targets(const rr_LibraryHit *h, int n) {
  printf("%4s %14s %8s %-11s %14s %14s %14s %14s %14s %14s %14s %14s %14s %14s %14s %14s %14s %14s %6s\n",
         "rank", "distance", "idx", "status", "x", "y", "phi", "reached_x", "reached_y",
         "reached_phi", "err_position", "err_heading", "objective", "energy", "amplitude",
         "frequency", "phase_lag", "offset", "nnodes");
  for (int i = 0; i < n; i++) {
    const rr_LibraryEntry *e = &h[i].entry;
    printf("%4d %14.8g %8ld %-11s", i + 1, h[i].distance, e->idx, rr_library_status_str(e->kind, e->status));
    const double v[14] = {e->target[0], e->target[1], e->target[2], e->plan.reached[0], e->plan.reached[1],
                          e->plan.reached[2], e->plan.err_position, e->plan.err_heading, e->plan.objective,
                          e->plan.energy, e->gait.amplitude, e->gait.frequency, e->gait.phase_lag,
                          e->gait.offset};
    for (int c = 0; c < 14; c++) print_value(v[c]);
    printf(" %6d\n", e->plan.nnodes);
  }
}

static void print_motion(const rr_LibraryHit *h, int n) {
  printf("%4s %14s %8s %14s %14s %14s %14s %14s %14s %14s %14s %14s %14s\n", "rank", "distance",
         "idx", "forward", "lateral", "turn", "speed", "cot", "spread", "amplitude", "frequency",
         "phase_lag", "offset");
  for (int i = 0; i < n; i++) {
    const rr_LibraryEntry *e = &h[i].entry;
    printf("%4d %14.8g %8ld", i + 1, h[i].distance, e->idx);
    const double v[10] = {e->motion.forward, e->motion.lateral, e->motion.turn, e->motion.speed,
                          e->motion.cot, e->motion.spread, e->gait.amplitude, e->gait.frequency,
                          e->gait.phase_lag, e->gait.offset};
    for (int c = 0; c < 10; c++) print_value(v[c]);
    putchar('\n');
  }
}

static int cmd_query(int argc, char **argv) {
  static const struct option extra[] = {{"db", required_argument, NULL, OPT_DB},
                                        {"target", required_argument, NULL, OPT_TARGET},
                                        {"motion", required_argument, NULL, OPT_MOTION},
                                        {"k", required_argument, NULL, OPT_K},
                                        {"heading-scale", required_argument, NULL, OPT_RHO},
                                        {"reached", no_argument, NULL, OPT_REACHED},
                                        {NULL, 0, NULL, 0}};
  QueryArgs q;
  memset(&q, 0, sizeof q);
  rr_CommonArgs a;
  int code = rr_cli_parse("library query", argc, argv, extra, query_opt, &q, query_usage, &a);
  const char *positional = a.problem;
  rr_cli_args_free(&a);
  if (code >= 0) return code;
  if (positional) {
    rr_cli_error("library query", "unexpected argument '%s' (see rootless library query --help)", positional);
    return RR_EXIT_INPUT;
  }
  if (!!q.target == !!q.motion) {
    rr_cli_error("library query", "give exactly one of --target X,Y,PHI and --motion FORWARD,LATERAL,TURN");
    return RR_EXIT_INPUT;
  }
  double v[3], k = 5, rho = 0;
  if (parse_triple(q.target ? q.target : q.motion, q.target != NULL, v) != 0) {
    rr_cli_error("library query", "%s: expected three finite numbers separated by commas%s, got '%s'",
                 q.target ? "--target" : "--motion", q.target ? " (or `free`)" : "",
                 q.target ? q.target : q.motion);
    return RR_EXIT_INPUT;
  }
  if (q.k && (rr_cli_parse_double(q.k, &k) != 0 || k != floor(k) || k < 1 || k > 100000)) {
    rr_cli_error("library query", "--k: expected an integer in [1, 100000], got '%s'", q.k);
    return RR_EXIT_INPUT;
  }
  if (q.rho && (rr_cli_parse_double(q.rho, &rho) != 0 || !(rho > 0))) {
    rr_cli_error("library query", "--heading-scale: expected a number > 0 (m/rad), got '%s'", q.rho);
    return RR_EXIT_INPUT;
  }
  rr_Library *lib = open_db("library query", q.db, &code);
  if (!lib) return code;
  rr_LibraryHit *hits = malloc((size_t)k * sizeof *hits);
  int n = 0;
  rr_Status st = RR_ERR_MEMORY;
  if (hits) {
    if (q.motion && q.reached) {
      rr_cli_error("library query", "--reached is for targets libraries");
      st = RR_ERR_INPUT;
    } else {
      st = q.target ? rr_library_nearest_target(lib, v, rho, q.reached, (int)k, hits, &n)
                    : rr_library_nearest_motion(lib, v, rho, (int)k, hits, &n);
      if (st != RR_OK) rr_cli_error("library query", "%s", rr_library_error(lib));
    }
  }
  if (st == RR_OK) {
    if (q.target) print_targets(hits, n);
    else print_motion(hits, n);
  }
  free(hits);
  rr_library_close(lib);
  return st == RR_OK ? RR_EXIT_OK : rr_cli_exit_code(st);
}

/* --- export ------------------------------------------------------------------------------ */

static void export_usage(FILE *f) {
  fprintf(f,
          "usage: rootless library export --db FILE.db (--csv FILE.csv | --spec FILE.yaml | both)\n\n"
          "At least one of --csv and --spec is required.\n"
          "--csv: every entry, a header row and one row per entry in grid order, every\n"
          "column of the library's table (README.md, `rootless library`); an empty cell for a\n"
          "missing value. --spec: the resolved spec the library was built for (build with\n"
          "it to resume a build elsewhere). `-` is standard output. Files are written whole\n"
          "or not at all.\n\n"
          "exit codes: 0 ok, 2 bad input (usage, a file that is not a library, an unusable\n"
          "output path or standard output)\n");
}

typedef struct ExportArgs {
  const char *db, *csv, *spec;
} ExportArgs;

static int export_opt(int val, const char *arg, void *user) {
  ExportArgs *a = user;
  if (val == OPT_DB) a->db = arg;
  if (val == OPT_CSV) a->csv = arg;
  if (val == OPT_SPEC) a->spec = arg;
  return -1;
}

static int write_out(rr_Library *lib, const char *path, int spec) {
  char err[512];
  if (!strcmp(path, "-")) {
    /* a failed write to standard output is main's to report, with its cause */
    rr_Status st = spec ? rr_library_write_spec(lib, stdout) : rr_library_export_csv(lib, stdout);
    if (st == RR_OK || ferror(stdout)) return 0;
    rr_cli_error("library export", "%s", rr_library_error(lib));
    return rr_cli_exit_code(st);
  }
  rr_AtomicFile af;
  if (rr_atomic_open(&af, path, err, sizeof err) != 0) {
    rr_cli_error("library export", "%s: %s", spec ? "--spec" : "--csv", err);
    return RR_EXIT_INPUT;
  }
  rr_Status st = spec ? rr_library_write_spec(lib, af.f) : rr_library_export_csv(lib, af.f);
  if (st != RR_OK || rr_atomic_commit(&af, err, sizeof err) != 0) {
    rr_cli_error("library export", "%s: %s", path, st != RR_OK ? rr_library_error(lib) : err);
    rr_atomic_abort(&af);
    return st == RR_OK ? RR_EXIT_INPUT : rr_cli_exit_code(st);
  }
  return 0;
}

static int cmd_export(int argc, char **argv) {
  static const struct option extra[] = {{"db", required_argument, NULL, OPT_DB},
                                        {"csv", required_argument, NULL, OPT_CSV},
                                        {"spec", required_argument, NULL, OPT_SPEC},
                                        {NULL, 0, NULL, 0}};
  ExportArgs x;
  memset(&x, 0, sizeof x);
  rr_CommonArgs a;
  int code = rr_cli_parse("library export", argc, argv, extra, export_opt, &x, export_usage, &a);
  const char *positional = a.problem;
  rr_cli_args_free(&a);
  if (code >= 0) return code;
  if (positional) {
    rr_cli_error("library export", "unexpected argument '%s'", positional);
    return RR_EXIT_INPUT;
  }
  if (!x.csv && !x.spec) {
    rr_cli_error("library export", "give --csv FILE.csv and/or --spec FILE.yaml");
    return RR_EXIT_INPUT;
  }
  const rr_CliFile files[] = {{"--db", x.db, 0}, {"--csv", x.csv, 1}, {"--spec", x.spec, 1}};
  if ((code = rr_cli_distinct_files("library export", files, 3)) != 0) return code;
  rr_Library *lib = open_db("library export", x.db, &code);
  if (!lib) return code;
  if (x.csv) code = write_out(lib, x.csv, 0);
  if (!code && x.spec) code = write_out(lib, x.spec, 1);
  rr_library_close(lib);
  return code;
}

/* --- info ------------------------------------------------------------------------------------ */

static void info_usage(FILE *f) {
  fprintf(f, "usage: rootless library info --db FILE.db\n\n"
             "What a library is: its kind, grid, robot, how many entries it holds by status,\n"
             "and its spec and robot hashes. Every row is checked first: a database whose rows\n"
             "are not what its schema and grid say is refused.\n\n"
             "exit codes: 0 ok, 2 bad input (usage, a file that is not a library)\n");
}

static int info_opt(int val, const char *arg, void *user) {
  if (val == OPT_DB) *(const char **)user = arg;
  return -1;
}

static int cmd_info(int argc, char **argv) {
  static const struct option extra[] = {{"db", required_argument, NULL, OPT_DB}, {NULL, 0, NULL, 0}};
  const char *db = NULL;
  rr_CommonArgs a;
  int code = rr_cli_parse("library info", argc, argv, extra, info_opt, &db, info_usage, &a);
  rr_cli_args_free(&a);
  if (code >= 0) return code;
  /* info vouches for the file: every row is checked (types, grid), not only the header */
  char err[1200];
  rr_Status vst = db ? rr_library_validate(db, err, (int)sizeof err) : RR_OK;
  if (vst != RR_OK) {
    rr_cli_error("library info", "%s", err);
    return rr_cli_exit_code(vst);
  }
  rr_Library *lib = open_db("library info", db, &code);
  if (!lib) return code;
  const rr_Problem *s = rr_library_spec(lib);
  rr_LibraryKind k = rr_library_kind(lib);
  long n = 0, by[4] = {0};
  if (rr_library_count(lib, &n, by) != RR_OK) {
    rr_cli_error("library info", "%s", rr_library_error(lib));
    rr_library_close(lib);
    return RR_EXIT_INPUT;
  }
  static const char *names[RR_NAXES] = {"amplitude", "frequency", "phase_lag", "offset", "x", "y", "phi"};
  char *hash = rr_library_meta(lib, "spec_hash"), *robot = rr_library_meta(lib, "robot_hash");
  char *created = rr_library_meta(lib, "created");
  double mass = 0;
  for (int i = 0; i < s->links; i++) mass += s->mass[i];
  printf("library     %s\nkind        %s\nspec        %s\nrobot       %d links, %.6g m, %.6g kg\n", db,
         rr_library_kind_str(k), s->name[0] ? s->name : "(unnamed)", s->links,
         rr_library_default_heading_scale(s) * sqrt(12.0), mass);
  printf("grid        %ld entries\n", rr_library_size(s));
  for (int ax = k == RR_LIBRARY_MOTION ? 0 : RR_AXIS_X; ax < (k == RR_LIBRARY_MOTION ? RR_AXIS_X : RR_NAXES); ax++) {
    int c = rr_library_axis_count(s, ax);
    printf("  %-10s %d value%s", names[ax], c, c == 1 ? ": " : "s from ");
    double v0 = rr_library_axis_value(s, ax, 0), v1 = rr_library_axis_value(s, ax, c - 1);
    if (isnan(v0)) printf("free\n");
    else if (c == 1) printf("%.8g\n", v0);
    else printf("%.8g to %.8g\n", v0, v1);
  }
  printf("stored      %ld of %ld", n, rr_library_size(s));
  if (k == RR_LIBRARY_MOTION) printf(" (ok %ld, failed %ld)\n", by[0], by[1]);
  else printf(" (reached %ld, not_reached %ld, infeasible %ld, failed %ld)\n", by[0], by[1], by[2], by[3]);
  printf("spec_hash   %s\nrobot_hash  %s\ncreated     %s\n", hash ? hash : "?", robot ? robot : "?",
         created ? created : "?");
  free(hash);
  free(robot);
  free(created);
  rr_library_close(lib);
  return RR_EXIT_OK;
}

/* --- plan --library ------------------------------------------------------------------------------ */

#define RR_CLI_WARM_NEIGHBOURS 4 /* reached entries a warm start is interpolated over */

/* A targets library's warm start for p: 0, or the exit code after printing why. */
static int warm_entry(rr_Library *lib, const char *db, const rr_Problem *p, int quiet,
                      rr_LibraryEntry *out) {
  const rr_Problem *s = rr_library_spec(lib);
  int code = RR_EXIT_INPUT;
  /* the target relative to this problem's initial pose, placed at the
   * library's: the ground is the same everywhere, so only that matters */
  const double *h = p->head, *hl = s->head, *t = p->target.pose;
  double q[3];
  if (!isnan(t[0]) && !isnan(t[1])) {
    double dx = t[0] - h[0], dy = t[1] - h[1], a = hl[2] - h[2];
    q[0] = hl[0] + cos(a) * dx - sin(a) * dy;
    q[1] = hl[1] + sin(a) * dx + cos(a) * dy;
  } else if (fabs(remainder(hl[2] - h[2], 2.0 * RR_PI)) < 1e-12) {
    q[0] = isnan(t[0]) ? NAN : t[0] - h[0] + hl[0];
    q[1] = isnan(t[1]) ? NAN : t[1] - h[1] + hl[1];
  } else {
    rr_cli_error("plan", "--library: a target with a free x or y cannot be turned into the library's "
                         "frame (its initial heading differs from this problem's)");
    goto done;
  }
  q[2] = isnan(t[2]) ? NAN : t[2] - h[2] + hl[2];
  /* the gait interpolated over the reached neighbours (library_interp.c) */
  int n = 0;
  if (rr_library_interpolate_target(lib, q, 0.0, RR_CLI_WARM_NEIGHBOURS, out, &n) != RR_OK) {
    rr_cli_error("plan", "--library: %s", rr_library_error(lib));
    goto done;
  }
  if (n == 0) {
    rr_cli_error("plan", "--library: %s holds no entry whose plan reached its target", db);
    goto done;
  }
  if (!quiet) {
    char c[3][32];
    for (int i = 0; i < 3; i++)
      if (isnan(out->target[i])) snprintf(c[i], sizeof c[i], "free");
      else snprintf(c[i], sizeof c[i], "%.6g", out->target[i]);
    fprintf(stderr,
            "rootless plan: warm start from %s: nearest entry %ld, target (%s, %s, %s) in the "
            "library's frame; the gait interpolated over %d reached entr%s; %d node%s, horizon %.4g s\n",
            db, out->idx, c[0], c[1], c[2], n, n == 1 ? "y" : "ies", out->plan.nnodes,
            out->plan.nnodes == 1 ? "" : "s", out->plan.horizon);
  }
  code = 0;
done:
  return code;
}

/* A motion library's entries that simulated (status ok), as the gait-cycle
 * map's samples: *out malloc'd (NULL when there are none), *n of them.
 * 0, or the exit code after printing why. */
static int map_motions(rr_Library *lib, const char *db, int quiet, rr_MapMotion **out, int *n) {
  const long size = rr_library_size(rr_library_spec(lib));
  long stored = 0;
  unsigned char *done = malloc((size_t)(size > 0 ? size : 1));
  rr_MapMotion *m = NULL;
  rr_Status st = done ? rr_library_count(lib, &stored, NULL) : RR_ERR_MEMORY;
  if (st == RR_OK) st = rr_library_done(lib, done);
  if (st == RR_OK && stored > 0 && !(m = malloc((size_t)stored * sizeof *m))) st = RR_ERR_MEMORY;
  int k = 0;
  for (long i = 0; i < size && st == RR_OK; i++) {
    if (rr_cli_interrupted) st = RR_ERR_INTERRUPTED;
    rr_LibraryEntry e;
    if (st != RR_OK || !done[i] || (st = rr_library_get(lib, i, &e)) != RR_OK) continue;
    if (e.status != RR_MOTION_OK || k >= stored) continue;
    m[k++] = (rr_MapMotion){e.gait, {e.motion.forward, e.motion.lateral, e.motion.turn}, e.motion.transient};
  }
  free(done);
  if (st != RR_OK) {
    free(m);
    if (st == RR_ERR_INTERRUPTED) rr_cli_error("plan", "interrupted");
    else rr_cli_error("plan", "--library: %s: %s", db, st == RR_ERR_MEMORY ? "out of memory" : rr_library_error(lib));
    return rr_cli_exit_code(st);
  }
  if (!quiet && k == 0)
    fprintf(stderr, "rootless plan: %s holds no gait that simulated (status ok) of its %ld stored; "
            "a gait-cycle map, if needed, is simulated\n", db, stored);
  else if (!quiet)
    fprintf(stderr, "rootless plan: the gait-cycle map from %s: %d gaits that simulated (of %ld stored)\n",
            db, k, stored);
  *out = k > 0 ? m : NULL;
  *n = k;
  if (k == 0) free(m);
  return 0;
}

int rr_cli_library_plan(const char *db, const rr_Problem *p, int quiet, struct rr_LibraryEntry *warm,
                        rr_MapMotion **motions, int *nmotions, int *is_motion) {
  *motions = NULL;
  *nmotions = 0;
  *is_motion = 0;
  int code = 0;
  rr_Library *lib = open_db("plan", db, &code);
  if (!lib) return code;
  char why[600];
  if (!rr_library_same_robot(lib, p, why, (int)sizeof why)) {
    rr_cli_error("plan", "--library: %s is a library of another robot (%s)", db, why);
    code = RR_EXIT_INPUT;
  } else if (rr_library_kind(lib) == RR_LIBRARY_MOTION) {
    *is_motion = 1;
    code = map_motions(lib, db, quiet, motions, nmotions);
  } else {
    code = warm_entry(lib, db, p, quiet, warm);
  }
  rr_library_close(lib);
  return code;
}

/* --- dispatch ------------------------------------------------------------------------------------- */

int rr_cmd_library(int argc, char **argv) {
  static const struct {
    const char *name;
    int (*fn)(int, char **);
  } subs[] = {{"build", cmd_build}, {"query", cmd_query}, {"export", cmd_export}, {"info", cmd_info}};
  if (argc < 2) {
    usage(stderr);
    return RR_EXIT_INPUT;
  }
  if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    usage(stdout);
    return RR_EXIT_OK;
  }
  for (size_t i = 0; i < sizeof subs / sizeof subs[0]; i++)
    if (!strcmp(argv[1], subs[i].name)) return subs[i].fn(argc - 1, argv + 1);
  rr_cli_error("library", "unknown subcommand '%s' (build, query, export or info)", argv[1]);
  return RR_EXIT_INPUT;
}
