/* plot_profile.c: the performance profile of a benchmark run (Dolan and
 * More, "Benchmarking optimization software with performance profiles",
 * Math. Program. 91, 2002): for each solver s, rho_s(tau) is the fraction of
 * problems s solves (status `reached`) within a factor tau of the fastest
 * solver's wall time on that problem. One step curve per solver, tau on a
 * log2 axis from 1 to the largest ratio. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/plot.h"

enum { MAXSOLVERS = 32, MAXPROBLEMS = 4096, FIELD = 256 };

typedef struct Bench {
  char solvers[MAXSOLVERS][FIELD];
  int nsolvers, nproblems;
  char (*problems)[FIELD]; /* (MAXPROBLEMS) */
  double *time;            /* (MAXPROBLEMS x MAXSOLVERS) wall time, INFINITY: not solved */
} Bench;

/* split a CSV line into at most max fields (quoted fields with "" for a
 * quote, as RFC 4180); the count, or -1 for a field too long or unclosed */
static int split(const char *line, char fields[][FIELD], int max) {
  int n = 0;
  const char *c = line;
  for (;;) {
    if (n == max) return -1;
    size_t k = 0;
    int quoted = *c == '"';
    if (quoted) c++;
    while (*c && (quoted || *c != ',')) {
      if (quoted && *c == '"') {
        if (c[1] != '"') {
          quoted = 0, c++;
          continue;
        }
        c++;
      }
      if (k + 1 >= FIELD) return -1;
      fields[n][k++] = *c++;
    }
    if (quoted) return -1;
    fields[n++][k] = '\0';
    if (!*c) return n;
    c++;
  }
}

static int index_of(char names[][FIELD], int n, const char *name) {
  for (int i = 0; i < n; i++)
    if (!strcmp(names[i], name)) return i;
  return -1;
}

/* bench.csv (rootless bench) into b: 0, or an exit code with err */
static int read_bench(const char *path, Bench *b, char *err, int errlen) {
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, (size_t)errlen, "cannot read '%s': %s", path, strerror(errno));
    return RR_EXIT_INPUT;
  }
  char line[4096], fields[16][FIELD];
  int cp = -1, cs = -1, cst = -1, ct = -1, code = 0;
  long lineno = 0;
  while (!code && fgets(line, sizeof line, f)) {
    lineno++;
    if (rr_cli_interrupted) {
      snprintf(err, (size_t)errlen, "%s: interrupted while reading it", path);
      code = RR_EXIT_INTERRUPTED;
      break;
    }
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      snprintf(err, (size_t)errlen, "%s:%ld: a line longer than %zu bytes", path, lineno, sizeof line);
      code = RR_EXIT_INPUT;
      break;
    }
    while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = '\0';
    int n = split(line, fields, 16);
    if (n < 0 && lineno == 1) {
      snprintf(err, (size_t)errlen, "%s:1: not a bench.csv of rootless bench (its header is not)", path);
      code = RR_EXIT_INPUT;
    } else if (n < 0) {
      snprintf(err, (size_t)errlen, "%s:%ld: a field is too long or its quote is not closed", path,
               lineno);
      code = RR_EXIT_INPUT;
    } else if (lineno == 1) {
      cp = index_of(fields, n, "problem"), cs = index_of(fields, n, "solver");
      cst = index_of(fields, n, "status"), ct = index_of(fields, n, "wall_time_s");
      if (cp < 0 || cs < 0 || cst < 0 || ct < 0) {
        snprintf(err, (size_t)errlen, "%s:1: not a bench.csv of rootless bench (no problem, solver, "
                 "status and wall_time_s columns)", path);
        code = RR_EXIT_INPUT;
      }
    } else if (n <= cp || n <= cs || n <= cst || n <= ct) {
      snprintf(err, (size_t)errlen, "%s:%ld: %d fields, fewer than the header's", path, lineno, n);
      code = RR_EXIT_INPUT;
    } else {
      int s = index_of(b->solvers, b->nsolvers, fields[cs]);
      int q = index_of(b->problems, b->nproblems, fields[cp]);
      double t;
      if (s < 0 && b->nsolvers == MAXSOLVERS) {
        snprintf(err, (size_t)errlen, "%s:%ld: more than %d solvers", path, lineno, MAXSOLVERS);
        code = RR_EXIT_INPUT;
      } else if (q < 0 && b->nproblems == MAXPROBLEMS) {
        snprintf(err, (size_t)errlen, "%s:%ld: more than %d problems", path, lineno, MAXPROBLEMS);
        code = RR_EXIT_INPUT;
      } else if (rr_cli_parse_double(fields[ct], &t) != 0 || t < 0) {
        snprintf(err, (size_t)errlen, "%s:%ld: wall_time_s '%.40s' is not a time", path, lineno,
                 fields[ct]);
        code = RR_EXIT_INPUT;
      } else {
        if (s < 0) snprintf(b->solvers[s = b->nsolvers++], FIELD, "%s", fields[cs]);
        if (q < 0) {
          q = b->nproblems++;
          snprintf(b->problems[q], FIELD, "%s", fields[cp]);
          for (int k = 0; k < MAXSOLVERS; k++) b->time[q * MAXSOLVERS + k] = INFINITY;
        }
        /* a time of 0 would make every ratio infinite: a floor of 1 us */
        if (!strcmp(fields[cst], "reached")) b->time[q * MAXSOLVERS + s] = fmax(t, 1e-6);
      }
    }
  }
  fclose(f);
  if (!code && b->nproblems == 0) {
    snprintf(err, (size_t)errlen, "%s: no rows", path);
    code = RR_EXIT_INPUT;
  }
  return code;
}

int rr_plot_profile(FILE *f, const Plot *p, char *err, int errlen) {
  if (p->ninputs != 1) {
    snprintf(err, (size_t)errlen, "--kind profile draws one bench.csv, not %d", p->ninputs);
    return RR_EXIT_INPUT;
  }
  Bench b = {.nsolvers = 0};
  b.problems = malloc(MAXPROBLEMS * sizeof *b.problems);
  b.time = malloc((size_t)MAXPROBLEMS * MAXSOLVERS * sizeof *b.time);
  double *ratio = malloc(MAXPROBLEMS * sizeof *ratio);
  int code = b.problems && b.time && ratio ? read_bench(p->inputs[0], &b, err, errlen) : RR_EXIT_INTERNAL;
  if (code == RR_EXIT_INTERNAL) snprintf(err, (size_t)errlen, "out of memory");
  double tau_max = 2;
  for (int s = 0; !code && s < b.nsolvers; s++) {
    /* r_ps = t_ps / min_s t_ps, sorted: rho_s steps up at each */
    int n = 0;
    for (int q = 0; q < b.nproblems; q++) {
      double best = INFINITY, t = b.time[q * MAXSOLVERS + s];
      for (int k = 0; k < b.nsolvers; k++) best = fmin(best, b.time[q * MAXSOLVERS + k]);
      if (isfinite(t)) ratio[n++] = t / best;
    }
    for (int i = 1; i < n; i++) /* insertion sort: a few hundred problems */
      for (int j = i; j > 0 && ratio[j] < ratio[j - 1]; j--) {
        double x = ratio[j];
        ratio[j] = ratio[j - 1], ratio[j - 1] = x;
      }
    fprintf(f, "$R%d << EOD\n1 0\n", s);
    for (int i = 0; i < n; i++) {
      fprintf(f, "%.10g %.10g\n", ratio[i], (double)(i + 1) / b.nproblems);
      tau_max = fmax(tau_max, 1.25 * ratio[i]);
    }
    /* the last step holds on past the right edge of the axis */
    if (n > 0) fprintf(f, "1e9 %.10g\n", (double)n / b.nproblems);
    fputs("EOD\n", f);
  }
  if (!code) {
    rr_plot_title(f, "set title", p, "Performance profile (wall time)");
    fprintf(f, "set logscale x 2\nset xrange [1:%.6g]\nset yrange [0:1.05]\n"
               "set xlabel 'τ: within this factor of the fastest'\n"
               "set ylabel 'fraction of the %d problems solved'\nset key outside right top\nplot ",
            tau_max, b.nproblems);
    for (int s = 0; s < b.nsolvers; s++) {
      /* each curve runs on flat to the right edge: a solver's last step holds */
      fprintf(f, "%s$R%d using 1:2 with steps lw 2 lc rgb '%s' title ", s ? ", " : "", s,
              rr_plot_colour(s));
      rr_gp_string(f, b.solvers[s]);
      fputs(" noenhanced", f);
    }
    fputc('\n', f);
  }
  free(b.problems);
  free(b.time);
  free(ratio);
  return code;
}
