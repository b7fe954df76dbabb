/* cmd_bench.c: `rootless bench [DIR or FILES...] [--solvers S,...] [--modes M,...]
 * [--effort-weight W] [--repeat K] [--jobs J] [--timeout S] [--out DIR]
 * [--set KEY=VALUE]...`: every problem with every solver in each race (reach,
 * effort; bench.h), each plan in a worker process; bench.csv and summary.md
 * in the output directory. */
#include <dirent.h>
#include <errno.h>
#include <getopt.h> /* struct option */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/bench.h"

#define DEFAULT_DIR "problems/bench"
#define DEFAULT_OUT "results/bench"
#define DEFAULT_SOLVERS \
  "ipopt,nlopt:cobyla,nlopt:bobyqa,nlopt:neldermead,nlopt:sbplx,nlopt:direct,nlopt:crs2,nlopt:isres"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless bench [DIR or PROBLEM.yaml...] [--solvers S1,S2,...] [--modes M1,M2]\n"
          "                      [--effort-weight W] [--repeat K] [--jobs J] [--timeout SECONDS]\n"
          "                      [--out DIR] [--set KEY=VALUE]... [--quiet]\n\n"
          "Plan every problem (the *.yaml files of each DIR, and each file given; default\n"
          DEFAULT_DIR ") with every solver in each race, each plan in a process of its own,\n"
          "and write DIR/bench.csv (one row per problem, solver and mode) and DIR/summary.md\n"
          "(per mode: success rates, medians, time ratios to Ipopt, where Ipopt loses).\n"
          "Races: reach (every solver stops at its first verified reach: plan.objective none,\n"
          "the baselines' reach-only cost) and effort (Ipopt minimizes the problem's\n"
          "objective, effort where it has none; the baselines minimize their cost with the\n"
          "objective weighted in, and the verified objectives are compared).\n\n"
          "A problem that does not load is reported by name and skipped; the rest still\n"
          "run. When none loads (a mistyped path, a --set that fails for every problem)\n"
          "nothing runs and nothing in DIR is touched. Each run's plan result and\n"
          "messages are kept in DIR/runs/. The run (bench.csv, summary.md and runs/) is\n"
          "built beside them and replaces the earlier one whole at the end: an\n"
          "interrupted or failed bench leaves the earlier run as it was.\n\n"
          "options:\n"
          "  --solvers LIST     comma-separated (default: all): ipopt, nlopt:cobyla, nlopt:bobyqa,\n"
          "                     nlopt:neldermead, nlopt:sbplx, nlopt:direct, nlopt:crs2, nlopt:isres\n"
          "  --modes LIST       comma-separated races (default reach,effort): reach, effort\n"
          "  --effort-weight W  the baselines' plan.nlopt.weight_objective in the effort race where\n"
          "                     the problem sets none (default %g)\n"
          "  --repeat K         run each plan K times (default 1): wall time is the median, and\n"
          "                     the repeats must agree on everything else\n"
          "  --jobs J           plans at a time, one process each (default 1)\n"
          "  --timeout SECONDS  stop a plan after this long and count it failed (default: none)\n"
          "  --out DIR          output directory, made if missing (default " DEFAULT_OUT ")\n"
          "  --set KEY=VALUE    override a key in every problem (repeatable)\n"
          "  --quiet            no progress and no per-run lines on standard error\n"
          "  --help             this text\n\n"
          "exit codes: 0 every problem ran, 1 a worker crashed, 2 bad usage or a problem that\n"
          "did not load (the others still ran; none loaded: nothing written), 130 interrupted\n"
          "(no output written)\n", RR_BENCH_EFFORT_WEIGHT);
}

typedef struct BenchArgs {
  const char *solvers, *modes, *out;
  const char **inputs;
  int ninputs;
  int repeat, jobs;
  double timeout;
} BenchArgs;

enum {
  OPT_SOLVERS = 256, OPT_REPEAT, OPT_JOBS, OPT_OUT, OPT_TIMEOUT, OPT_SET, OPT_QUIET, OPT_HELP,
  OPT_MODES, OPT_EFFORT_WEIGHT
};

static int int_arg(const char *opt, const char *s, int lo, int hi, int *out) {
  double v;
  if (rr_cli_parse_double(s, &v) != 0 || v != (int)v || v < lo || v > hi) {
    rr_cli_error("bench", "%s: expected an integer in [%d, %d], got '%s'", opt, lo, hi, s);
    return -1;
  }
  *out = (int)v;
  return 0;
}

/* the parse's state: what argv sets (rr_cli_getopt's user) */
typedef struct Parse {
  BenchArgs *a;
  rr_Bench *b;
} Parse;

static int on_opt(int c, const char *arg, void *user) {
  BenchArgs *a = ((Parse *)user)->a;
  rr_Bench *b = ((Parse *)user)->b;
  switch (c) {
    case OPT_SOLVERS: a->solvers = arg; return -1;
    case OPT_OUT: a->out = arg; return -1;
    case OPT_SET: b->sets[b->nsets++] = arg; return -1;
    case OPT_QUIET: b->quiet = 1; return -1;
    case OPT_MODES: a->modes = arg; return -1;
    case OPT_EFFORT_WEIGHT:
      if (rr_cli_parse_double(arg, &b->effort_weight) != 0 || !(b->effort_weight > 0) ||
          !isfinite(b->effort_weight)) {
        rr_cli_error("bench", "--effort-weight: expected a number > 0, got '%s'", arg);
        return RR_EXIT_INPUT;
      }
      return -1;
    case OPT_HELP: usage(stdout); return RR_EXIT_OK;
    case OPT_REPEAT: return int_arg("--repeat", arg, 1, 64, &a->repeat) ? RR_EXIT_INPUT : -1;
    case OPT_JOBS: return int_arg("--jobs", arg, 1, 256, &a->jobs) ? RR_EXIT_INPUT : -1;
    case OPT_TIMEOUT:
      if (rr_cli_parse_double(arg, &a->timeout) != 0 || a->timeout < 0) {
        rr_cli_error("bench", "--timeout: expected seconds >= 0, got '%s'", arg);
        return RR_EXIT_INPUT;
      }
      return -1;
    default: return RR_EXIT_INPUT; /* not reached: getopt knows only ours */
  }
}

static int on_arg(const char *arg, void *user) {
  BenchArgs *a = ((Parse *)user)->a;
  a->inputs[a->ninputs++] = arg;
  return -1;
}

/* parse argv into a and b (sets, quiet); -1 to go on, else the exit code */
static int parse(int argc, char **argv, BenchArgs *a, rr_Bench *b) {
  static const struct option opts[] = {
      {"solvers", required_argument, NULL, OPT_SOLVERS}, {"repeat", required_argument, NULL, OPT_REPEAT},
      {"jobs", required_argument, NULL, OPT_JOBS},       {"out", required_argument, NULL, OPT_OUT},
      {"timeout", required_argument, NULL, OPT_TIMEOUT}, {"set", required_argument, NULL, OPT_SET},
      {"quiet", no_argument, NULL, OPT_QUIET},           {"help", no_argument, NULL, OPT_HELP},
      {"modes", required_argument, NULL, OPT_MODES},
      {"effort-weight", required_argument, NULL, OPT_EFFORT_WEIGHT},
      {NULL, 0, NULL, 0}};
  a->solvers = DEFAULT_SOLVERS;
  a->modes = "reach,effort";
  a->out = DEFAULT_OUT;
  b->effort_weight = RR_BENCH_EFFORT_WEIGHT;
  a->repeat = a->jobs = 1;
  Parse k = {a, b};
  return rr_cli_getopt("bench", argc, argv, opts, on_opt, on_arg, &k);
}

/* Each comma-separated item of list, in place, to fn with its position k
 * (from 1); a list of cap characters or more is refused ("OPT: the list is
 * too long"). 0, or -1 at the first item fn refuses (fn says why). */
typedef int (*ItemFn)(char *item, int k, const char *list, rr_Bench *b);
static int each_item(const char *opt, const char *list, size_t cap, ItemFn fn, rr_Bench *b) {
  char buf[1024];
  if (strlen(list) >= cap || strlen(list) >= sizeof buf) {
    rr_cli_error("bench", "%s: the list is too long", opt);
    return -1;
  }
  snprintf(buf, sizeof buf, "%s", list);
  int k = 1;
  for (char *next = buf, *t; next; k++) {
    t = next;
    next = strchr(t, ',');
    if (next) *next++ = '\0';
    if (fn(t, k, list, b) != 0) return -1;
  }
  return 0;
}

/* one --solvers item into b->solvers, spaces around it dropped, checked by
 * the planner's own option check; an empty name (ipopt,,nlopt:cobyla or a
 * trailing comma) or one given twice is an error, not silently dropped */
static int add_solver(char *t, int k, const char *list, rr_Bench *b) {
  char err[512];
  while (*t == ' ') t++;
  for (size_t n = strlen(t); n > 0 && t[n - 1] == ' '; n--) t[n - 1] = '\0';
  if (!*t) {
    rr_cli_error("bench", "--solvers: solver %d of '%s' is empty", k, list);
    return -1;
  }
  rr_PlanOptions o = rr_default_plan_options();
  if (strlen(t) >= sizeof o.solver || b->nsolvers == RR_BENCH_MAX_SOLVERS) {
    rr_cli_error("bench", "--solvers: '%.40s' is too long, or too many solvers", t);
    return -1;
  }
  snprintf(o.solver, sizeof o.solver, "%s", t);
  if (rr_plan_options_check(&o, NULL, err, sizeof err) != RR_OK) {
    rr_cli_error("bench", "--solvers: %s", err);
    return -1;
  }
  for (int s = 0; s < b->nsolvers; s++)
    if (!strcmp(b->solvers[s], t)) {
      rr_cli_error("bench", "--solvers: '%s' given twice", t);
      return -1;
    }
  snprintf(b->solvers[b->nsolvers++], sizeof b->solvers[0], "%s", t);
  return 0;
}

/* one --modes item into b->modes: known, not given twice, not empty */
static int add_mode(char *t, int k, const char *list, rr_Bench *b) {
  int m = rr_bench_mode_parse(t);
  if (m < 0) {
    rr_cli_error("bench", "--modes: mode %d of '%s' is '%s'; expected reach or effort", k, list, t);
    return -1;
  }
  for (int i = 0; i < b->nmodes; i++)
    if (b->modes[i] == (rr_BenchMode)m) {
      rr_cli_error("bench", "--modes: '%s' given twice", t);
      return -1;
    }
  b->modes[b->nmodes++] = (rr_BenchMode)m;
  return 0;
}

/* --- the problem set ------------------------------------------------------------ */

static int ends_with(const char *s, const char *tail) {
  size_t n = strlen(s), k = strlen(tail);
  return n > k && !strcmp(s + n - k, tail);
}

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static char *join(const char *dir, const char *name) {
  size_t n = strlen(dir) + strlen(name) + 2;
  char *s = malloc(n);
  if (s) snprintf(s, n, "%s%s%s", dir, ends_with(dir, "/") ? "" : "/", name);
  return s;
}

static int add_path(char ***paths, int *n, int *cap, char *path) {
  if (!path) return -1;
  if (*n == *cap) {
    int c = *cap ? 2 * *cap : 32;
    char **p = realloc(*paths, (size_t)c * sizeof(char *));
    if (!p) {
      free(path);
      return -1;
    }
    *paths = p;
    *cap = c;
  }
  (*paths)[(*n)++] = path;
  return 0;
}

/* the *.yaml files of a directory, sorted, appended to paths */
static int list_dir(const char *dir, char ***paths, int *n, int *cap) {
  DIR *d = opendir(dir);
  if (!d) {
    rr_cli_error("bench", "%s: cannot read the directory: %s", dir, strerror(errno));
    return RR_EXIT_INPUT;
  }
  int first = *n;
  for (struct dirent *e = readdir(d); e; e = readdir(d))
    if (e->d_name[0] != '.' && ends_with(e->d_name, ".yaml") &&
        add_path(paths, n, cap, join(dir, e->d_name)) != 0) {
      closedir(d);
      return RR_EXIT_INTERNAL;
    }
  closedir(d);
  if (*n > first) qsort(*paths + first, (size_t)(*n - first), sizeof(char *), cmp_str);
  if (*n == first) rr_cli_error("bench", "%s: no *.yaml problem files", dir);
  return *n == first ? RR_EXIT_INPUT : 0;
}

static int collect(const BenchArgs *a, char ***paths, int *n) {
  int cap = 0, code = 0;
  const char *def = DEFAULT_DIR;
  const char *const *in = a->ninputs ? a->inputs : &def;
  for (int i = 0; i < (a->ninputs ? a->ninputs : 1) && code != RR_EXIT_INTERNAL; i++) {
    struct stat sb;
    if (stat(in[i], &sb) == 0 && S_ISDIR(sb.st_mode)) {
      int c = list_dir(in[i], paths, n, &cap);
      code = c ? c : code;
    } else if (add_path(paths, n, &cap, strdup(in[i])) != 0) {
      code = RR_EXIT_INTERNAL;
    }
  }
  return code;
}

static char *stem_of(const char *path) {
  const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
  char *s = strdup(base);
  if (s && ends_with(s, ".yaml")) s[strlen(s) - 5] = '\0';
  return s;
}

/* why bp is skipped, kept until every problem has been tried (see report_skips) */
static void skip(rr_BenchProblem *bp, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void skip(rr_BenchProblem *bp, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  free(bp->error);
  bp->error = strdup(msg);
}

/* load and check one problem for every solver; 0 when it can run */
static int check_problem(rr_Bench *b, rr_BenchProblem *bp) {
  rr_Problem *p = NULL;
  rr_ProblemError perr;
  if (rr_cli_problem_load(bp->path, b->sets, b->nsets, &p, &perr) != RR_OK) {
    skip(bp, "%s", perr.message);
    return -1;
  }
  char err[512];
  for (int s = 0; s < b->nsolvers; s++) {
    rr_PlanOptions o = p->plan;
    snprintf(o.solver, sizeof o.solver, "%s", b->solvers[s]);
    if (rr_plan_options_check(&o, &p->target, err, sizeof err) != RR_OK) {
      skip(bp, "%s: %s", bp->path, err);
      rr_problem_free(p);
      return -1;
    }
  }
  bp->description = strdup(p->description);
  bp->expect = p->expect;
  bp->mode = p->plan.mode;
  bp->objective = p->plan.objective;
  bp->links = p->links;
  const int K = rr_plan_nodes(&p->plan);
  bp->nparams = 4 * K + (p->plan.objective == RR_OBJECTIVE_TIME);
  rr_problem_free(p);
  return bp->description ? 0 : -1;
}

/* every problem, loaded and checked; returns how many failed (or -1) */
static int load_problems(rr_Bench *b, char **paths, int n) {
  b->problems = calloc((size_t)n, sizeof(rr_BenchProblem));
  if (!b->problems) return -1;
  b->nproblems = n;
  int bad = 0;
  for (int i = 0; i < n; i++) {
    rr_BenchProblem *bp = &b->problems[i];
    bp->path = paths[i];
    paths[i] = NULL;
    bp->name = stem_of(bp->path);
    if (!bp->name) return -1;
    for (int j = 0; j < i && bp->ok == 0; j++)
      if (!strcmp(b->problems[j].name, bp->name)) {
        skip(bp, "another problem is named %s (%s)", bp->name, b->problems[j].path);
        bp->ok = -1;
      }
    if (bp->ok == 0) bp->ok = check_problem(b, bp) == 0;
    else bp->ok = 0;
    bad += !bp->ok;
    if (bp->ok) bp->ordinal = ++b->nrunnable;
  }
  return bad;
}

/* Say why each skipped problem was skipped. An override that fails the same
 * way for every problem ("--set plan.bogus=1: plan.bogus: unknown key") is
 * bad usage, not a bad problem set: it is reported once. Returns 0, or -1
 * when nothing can run (then nothing is to be written). */
static int report_skips(const rr_Bench *b) {
  const char *first = b->nproblems > 0 ? b->problems[0].error : NULL;
  int same = b->nrunnable == 0 && first && !strncmp(first, "--set ", 6);
  for (int i = 1; same && i < b->nproblems; i++)
    same = b->problems[i].error && !strcmp(b->problems[i].error, first);
  if (same) {
    rr_cli_error("bench", "%s (the same for every problem; nothing run, nothing written)", first);
    return -1;
  }
  for (int i = 0; i < b->nproblems; i++)
    if (!b->problems[i].ok)
      rr_cli_error("bench", "skipping %s: %s", b->problems[i].name,
                   b->problems[i].error ? b->problems[i].error : "out of memory");
  if (b->nrunnable == 0) {
    rr_cli_error("bench", "no problem loaded: nothing run, and nothing written to %s", b->out);
    return -1;
  }
  return 0;
}

static int make_runs(rr_Bench *b) {
  b->runs = calloc((size_t)(b->nproblems * b->nmodes * b->nsolvers * b->repeat) + 1,
                   sizeof(rr_BenchRun));
  if (!b->runs) return -1;
  for (int p = 0; p < b->nproblems; p++)
    for (int m = 0; b->problems[p].ok && m < b->nmodes; m++)
      for (int s = 0; s < b->nsolvers; s++)
        for (int k = 0; k < b->repeat; k++) {
          rr_BenchRun *r = &b->runs[b->nruns++];
          r->problem = p;
          r->mode = b->modes[m];
          r->solver = s;
          r->rep = k;
        }
  return 0;
}

/* --- the output directory and the program ------------------------------------- */

static int find_self(rr_Bench *b) {
  ssize_t n = readlink("/proc/self/exe", b->self, sizeof b->self - 1);
  if (n <= 0) {
    rr_cli_error("bench", "cannot find this program (/proc/self/exe): %s", strerror(errno));
    return -1;
  }
  b->self[n] = '\0';
  return 0;
}

static void command_line(rr_Bench *b, int argc, char **argv) {
  size_t at = (size_t)snprintf(b->command, sizeof b->command, "rootless");
  for (int i = 0; i < argc && at < sizeof b->command; i++)
    at += (size_t)snprintf(b->command + at, sizeof b->command - at, " %s", argv[i]);
}

/* --- the command ------------------------------------------------------------------ */

static void bench_free(rr_Bench *b) {
  for (int p = 0; p < b->nproblems; p++) {
    free(b->problems[p].path);
    free(b->problems[p].name);
    free(b->problems[p].description);
    free(b->problems[p].error);
  }
  free(b->problems);
  free(b->runs);
  free(b->sets);
}

/* a line per solver on stderr, and the exit code the runs call for */
static int conclude(const rr_Bench *b, int skipped) {
  int code = skipped ? RR_EXIT_INPUT : RR_EXIT_OK;
  for (int i = 0; i < b->nruns; i++) {
    const rr_BenchRun *r = &b->runs[i];
    if (r->exit_code == RR_EXIT_INPUT) code = RR_EXIT_INPUT;
    else if (!r->have_row && !r->term_sent && code == RR_EXIT_OK) code = RR_EXIT_INTERNAL;
  }
  if (skipped)
    rr_cli_error("bench", "%d problem file%s did not load and %s skipped", skipped,
                 skipped > 1 ? "s" : "", skipped > 1 ? "were" : "was");
  return code;
}

static int run_bench(rr_Bench *b, const BenchArgs *a, int argc, char **argv) {
  char **paths = NULL;
  int n = 0, code = collect(a, &paths, &n);
  if (code == RR_EXIT_INTERNAL || n == 0) {
    for (int i = 0; i < n; i++) free(paths[i]);
    free(paths);
    return code ? code : RR_EXIT_INPUT;
  }
  /* the problems are inputs; bench.csv and summary.md (in --out) outputs */
  rr_CliFile *files = calloc((size_t)n + 2, sizeof *files);
  char csv[4200], md[4200];
  snprintf(csv, sizeof csv, "%s/bench.csv", b->out);
  snprintf(md, sizeof md, "%s/summary.md", b->out);
  for (int i = 0; files && i < n; i++) files[i] = (rr_CliFile){"", paths[i], 0};
  if (files) files[n] = (rr_CliFile){"--out", csv, 1}, files[n + 1] = (rr_CliFile){"--out", md, 1};
  int clash = files ? rr_cli_distinct_files("bench", files, n + 2) : RR_EXIT_INTERNAL;
  free(files);
  if (clash) {
    for (int i = 0; i < n; i++) free(paths[i]);
    free(paths);
    return clash;
  }
  int skipped = load_problems(b, paths, n);
  for (int i = 0; i < n; i++) free(paths[i]);
  free(paths);
  if (skipped < 0 || make_runs(b) != 0) return RR_EXIT_INTERNAL;
  /* nothing loaded (a mistyped path, a bad --set): the output directory,
   * which may hold a committed bench, is left as it is */
  if (report_skips(b) != 0) return RR_EXIT_INPUT;
  if (code == RR_EXIT_INPUT) skipped++; /* a directory that could not be read */
  if (find_self(b) != 0 || rr_bench_rundir_begin(b) != 0) return RR_EXIT_INPUT;
  command_line(b, argc, argv);
  double t0 = rr_cli_now();
  if (rr_bench_execute(b) == RR_EXIT_INTERRUPTED) {
    rr_cli_error("bench", "interrupted; nothing written: the earlier run in %s, if any, is as it was",
                 b->out);
    return RR_EXIT_INTERRUPTED;
  }
  b->elapsed = rr_cli_now() - t0;
  char path[4400], err[512];
  snprintf(path, sizeof path, "%s/bench.csv", b->work);
  int bad = rr_bench_write_csv(b, path, err, sizeof err);
  if (!bad) {
    snprintf(path, sizeof path, "%s/summary.md", b->work);
    bad = rr_bench_write_summary(b, path, err, sizeof err);
  }
  if (!bad) bad = rr_bench_rundir_commit(b, err, sizeof err);
  if (bad) {
    rr_cli_error("bench", "--out: %s", err);
    return RR_EXIT_INPUT;
  }
  if (!b->quiet)
    fprintf(stderr, "rootless bench: %d runs in %.1f s; %s/bench.csv and %s/summary.md written\n",
            b->nruns, b->elapsed, b->out, b->out);
  return conclude(b, skipped);
}

int rr_cmd_bench(int argc, char **argv) {
  if (argc > 1 && !strcmp(argv[1], "--worker")) return rr_bench_worker(argc - 1, argv + 1);
  rr_Bench b;
  memset(&b, 0, sizeof b);
  BenchArgs a;
  memset(&a, 0, sizeof a);
  b.sets = calloc((size_t)argc + 1, sizeof(char *));
  a.inputs = calloc((size_t)argc + 1, sizeof(char *));
  int code = b.sets && a.inputs ? parse(argc, argv, &a, &b) : RR_EXIT_INTERNAL;
  if (code < 0 && (each_item("--solvers", a.solvers, 1024, add_solver, &b) != 0 ||
                   each_item("--modes", a.modes, 256, add_mode, &b) != 0))
    code = RR_EXIT_INPUT;
  if (code < 0) {
    b.repeat = a.repeat;
    b.jobs = a.jobs;
    b.timeout = a.timeout;
    b.out = a.out;
    code = run_bench(&b, &a, argc, argv);
  }
  free(a.inputs);
  rr_bench_rundir_discard(&b); /* an unfinished run directory */
  bench_free(&b);
  return code;
}
