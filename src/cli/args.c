/* args.c: what every subcommand shares: messages, problem loading, clocks. */
#include <errno.h>
#include <getopt.h>
#include <string.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <time.h>

#include "cli/cli.h"
#include "read_bounded.h"

void rr_cli_error(const char *cmd, const char *fmt, ...) {
  va_list ap;
  fprintf(stderr, "rootless %s: ", cmd);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

/* The one mapping from library statuses to the exit codes of `rootless
 * --help` (the library has none: what a status means to a shell is the
 * program's business). */
int rr_cli_exit_code(rr_Status st) {
  switch (st) {
    case RR_OK: return RR_EXIT_OK;
    case RR_ERR_INPUT:
    case RR_ERR_IO: return RR_EXIT_INPUT;
    case RR_ERR_MEMORY: return RR_EXIT_INTERNAL;
    case RR_ERR_INTERRUPTED: return RR_EXIT_INTERRUPTED;
    case RR_ERR_SINGULAR:
    case RR_ERR_INTEGRATOR:
    case RR_ERR_NONFINITE:
    case RR_ERR_SOLVER: return RR_EXIT_NUMERIC;
  }
  return RR_EXIT_INTERNAL; /* not a status: a bug */
}

rr_Status rr_cli_problem_load(const char *path, const char *const *sets, int nsets,
                              rr_Problem **out, rr_ProblemError *perr) {
  char *text = NULL, why[256];
  size_t len = 0;
  rr_Status st = rr__read_bounded(path, RR_READ_CAP, &rr_cli_interrupted, &text, &len, why, sizeof why);
  if (st != RR_OK) {
    *out = NULL;
    memset(perr, 0, sizeof *perr);
    snprintf(perr->message, sizeof perr->message, "%.200s: %.250s", path, why);
    return st;
  }
  st = rr_problem_parse(text, len, path, sets, nsets, out, perr);
  free(text);
  return st;
}

typedef struct Warn {
  const char *cmd, *skip;
} Warn;

static void print_warning(void *user, const char *msg) {
  const Warn *w = user;
  size_t n = w->skip ? strlen(w->skip) : 0;
  if (n && strncmp(msg, w->skip, n) == 0 && msg[n] == ':') return;
  fprintf(stderr, "rootless %s: warning: %s\n", w->cmd, msg);
}

rr_Problem *rr_cli_load_problem(const char *cmd, const rr_CommonArgs *args, int *exit_code) {
  rr_Problem *p = NULL;
  rr_ProblemError perr;
  if (!args->problem) {
    rr_cli_error(cmd, "no problem file given (usage: rootless %s PROBLEM.yaml ...)", cmd);
    *exit_code = RR_EXIT_INPUT;
    return NULL;
  }
  rr_Status st = rr_cli_problem_load(args->problem, args->sets, args->nsets, &p, &perr);
  if (st != RR_OK) {
    fprintf(stderr, "rootless %s: %s\n", cmd, perr.message);
    *exit_code = rr_cli_exit_code(st);
    return NULL;
  }
  Warn w = {cmd, args->warned};
  rr_problem_warnings(p, print_warning, &w);
  *exit_code = RR_EXIT_OK;
  return p;
}

int rr_cli_parse_double(const char *s, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

double rr_cli_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rr_cli_getopt(const char *cmd, int argc, char **argv, const struct option *opts,
                  rr_OptionFn on_opt, rr_ArgFn on_arg, void *user) {
  optind = 1;
  opterr = 0;
  for (;;) {
    int at = optind;
    int c = getopt_long(argc, argv, "+:", opts, NULL);
    int code = -1;
    if (c == -1 && at < argc && optind == at + 1 && !strcmp(argv[at], "--")) {
      /* "--" ends the options: all after it is positional (getopt, asked
       * again, would hand the first of them back over and over) */
      while (optind < argc && code < 0) code = on_arg(argv[optind++], user);
      return code;
    }
    if (c == -1) {
      if (optind >= argc) return -1;
      /* a positional argument, with options allowed after it */
      code = on_arg(argv[optind++], user);
    } else if (c == ':') {
      rr_cli_error(cmd, "option '%s' needs a value (see rootless %s --help)", argv[optind - 1], cmd);
      code = RR_EXIT_INPUT;
    } else if (c == '?') {
      rr_cli_error(cmd, "unknown option '%s' (see rootless %s --help)", argv[optind - 1], cmd);
      code = RR_EXIT_INPUT;
    } else {
      code = on_opt(c, optarg, user);
    }
    if (code >= 0) return code;
  }
}

/* rr_cli_parse's options, then the command's own */
typedef struct Common {
  const char *cmd;
  rr_CommonArgs *a;
  rr_OptionFn on_opt;
  void *user;
  void (*usage)(FILE *);
} Common;

static int common_opt(int c, const char *arg, void *user) {
  Common *k = user;
  switch (c) {
    case 's': k->a->sets[k->a->nsets++] = arg; return -1;
    case 'q': k->a->quiet = 1; return -1;
    case 'h': k->usage(stdout); return RR_EXIT_OK;
    default: return k->on_opt ? k->on_opt(c, arg, k->user) : RR_EXIT_INPUT;
  }
}

static int common_arg(const char *arg, void *user) {
  Common *k = user;
  if (k->a->problem) {
    rr_cli_error(k->cmd, "more than one problem file ('%s' and '%s')", k->a->problem, arg);
    return RR_EXIT_INPUT;
  }
  k->a->problem = arg;
  return -1;
}

int rr_cli_parse(const char *cmd, int argc, char **argv, const struct option *extra,
                 rr_OptionFn on_opt, void *user, void (*usage)(FILE *), rr_CommonArgs *a) {
  struct option opts[32];
  int no = 0;
  opts[no++] = (struct option){"set", required_argument, NULL, 's'};
  opts[no++] = (struct option){"quiet", no_argument, NULL, 'q'};
  opts[no++] = (struct option){"help", no_argument, NULL, 'h'};
  for (int i = 0; extra && extra[i].name && no < 31; i++) opts[no++] = extra[i];
  opts[no] = (struct option){NULL, 0, NULL, 0};
  memset(a, 0, sizeof *a);
  a->sets = calloc((size_t)argc + 1, sizeof(char *));
  if (!a->sets) return RR_EXIT_INTERNAL;
  Common k = {cmd, a, on_opt, user, usage};
  return rr_cli_getopt(cmd, argc, argv, opts, common_opt, common_arg, &k);
}

void rr_cli_args_free(rr_CommonArgs *a) {
  free(a->sets);
  a->sets = NULL;
}
