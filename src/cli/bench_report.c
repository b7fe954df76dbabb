/* bench_report.c: bench.csv and the Markdown summary of a bench.
 *
 * A problem, a solver and a mode (the race: bench.h) make one cell: the
 * first repeat's row, with the wall time the median over the repeats (which
 * must agree on everything but time; a disagreement is flagged as
 * nondeterminism). A cell is correct when it reached a reachable target, or
 * did not report reaching an unreachable one. Ratios to Ipopt are medians
 * of per-problem ratios over the problems both reached, in the same mode.
 * Every string from a file name is quoted for CSV (RFC 4180) and escaped
 * for Markdown. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "cli/bench.h"

typedef struct Cell {
  const rr_BenchRun *r; /* the first repeat; NULL: not run */
  double wall;          /* median over the repeats (s) */
  int nondeterministic;
} Cell;

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the median of v (n, reordered); NAN when n == 0 */
static double median(double *v, int n) {
  if (n == 0) return NAN;
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int same_outcome(const rr_BenchRun *a, const rr_BenchRun *b) {
  return !strcmp(a->status, b->status) && a->iterations == b->iterations &&
         a->rhs_evaluations == b->rhs_evaluations;
}

static Cell cell(const rr_Bench *b, int p, int s, rr_BenchMode m) {
  Cell c = {NULL, NAN, 0};
  double t[64];
  int n = 0;
  for (int i = 0; i < b->nruns; i++) {
    const rr_BenchRun *r = &b->runs[i];
    if (r->problem != p || r->solver != s || r->mode != m || r->state != RR_RUN_DONE) continue;
    if (!c.r) c.r = r;
    else if (!same_outcome(c.r, r)) c.nondeterministic = 1;
    if (n < 64) t[n++] = r->wall_time;
  }
  c.wall = median(t, n);
  return c;
}

static int reached(const Cell *c) { return c->r && !strcmp(c->r->status, "reached"); }
/* a row whose gait a verification run judged: a failed one has no pose,
 * error or objective (nothing verified) */
static int verified(const Cell *c) {
  return c->r && c->r->have_row && strcmp(c->r->status, "failed") != 0;
}

static int correct(const rr_Bench *b, int p, const Cell *c) {
  if (!c->r) return 0;
  return b->problems[p].expect == RR_EXPECT_UNREACHABLE ? !reached(c) : reached(c);
}

/* --- bench.csv ---------------------------------------------------------------------- */

/* RFC 4180: a field holding a comma, a quote or a line break is quoted, its
 * quotes doubled (a problem stem is a file name: anything but '/') */
static void csv_text(FILE *f, const char *s) {
  if (!strpbrk(s, ",\"\r\n")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void csv_number(FILE *f, const char *fmt, double v, int have) {
  fputc(',', f);
  if (have && isfinite(v)) fprintf(f, fmt, v);
}

int rr_bench_write_csv(const rr_Bench *b, const char *path, char *err, int errlen) {
  rr_AtomicFile af;
  if (rr_atomic_open(&af, path, err, errlen) != 0) return -1;
  FILE *f = af.f;
  fprintf(f, "problem,solver,mode,status,position_error,heading_error,objective,wall_time_s,"
             "iterations,simulations,rhs_evaluations\n");
  for (int p = 0; p < b->nproblems; p++)
    for (int m = 0; m < b->nmodes; m++)
      for (int s = 0; s < b->nsolvers; s++) {
        Cell c = cell(b, p, s, b->modes[m]);
        if (!c.r) continue;
        int h = c.r->have_row;
        int v = verified(&c);
        csv_text(f, b->problems[p].name);
        fputc(',', f);
        csv_text(f, b->solvers[s]);
        fprintf(f, ",%s,", rr_bench_mode_str(b->modes[m]));
        csv_text(f, c.r->status);
        csv_number(f, "%.6e", c.r->position_error, v);
        csv_number(f, "%.6e", c.r->heading_error, v);
        csv_number(f, "%.6e", c.r->objective, v);
        csv_number(f, "%.4f", c.wall, 1);
        csv_number(f, "%.0f", (double)c.r->iterations, h);
        csv_number(f, "%.6g", c.r->simulations, h);
        csv_number(f, "%.0f", (double)c.r->rhs_evaluations, h);
        fputc('\n', f);
      }
  if (rr_atomic_commit(&af, err, errlen) != 0) {
    rr_atomic_abort(&af);
    return -1;
  }
  return 0;
}

/* Markdown text from a file name or a command line: ASCII punctuation that
 * Markdown reads (a '|' ends a table cell, '`' a code span) escaped with a
 * backslash, line breaks as spaces */
static void md(FILE *f, const char *s) {
  for (; *s; s++) {
    if (*s == '\n' || *s == '\r') fputc(' ', f);
    else {
      if (strchr("\\`*_[]<>|#!~", *s)) fputc('\\', f);
      fputc(*s, f);
    }
  }
}

/* --- the summary -------------------------------------------------------------------- */

static void machine(FILE *f) {
  struct utsname u;
  char cpu[256] = "unknown CPU", line[512];
  FILE *ci = fopen("/proc/cpuinfo", "r");
  while (ci && fgets(line, sizeof line, ci))
    if (!strncmp(line, "model name", 10) && strchr(line, ':')) {
      snprintf(cpu, sizeof cpu, "%s", strchr(line, ':') + 2);
      cpu[strcspn(cpu, "\n")] = '\0';
      break;
    }
  if (ci) fclose(ci);
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (uname(&u) == 0) fprintf(f, "- machine: %s %s %s, %s, %ld cores\n", u.sysname, u.release, u.machine, cpu, cores);
  else fprintf(f, "- machine: %s, %ld cores\n", cpu, cores);
  /* other work on the machine inflates every time: say how busy it was */
  FILE *la = fopen("/proc/loadavg", "r");
  double l1, l5, l15;
  if (la && fscanf(la, "%lf %lf %lf", &l1, &l5, &l15) == 3)
    fprintf(f, "- load average at the end (this bench's jobs included): %.2f, %.2f, %.2f (1, 5, 15 min)\n",
            l1, l5, l15);
  if (la) fclose(la);
}

static void header(const rr_Bench *b, FILE *f) {
  char when[64] = "";
  time_t now = time(NULL);
  struct tm tm;
  if (gmtime_r(&now, &tm)) strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", &tm);
  int ok = 0;
  for (int p = 0; p < b->nproblems; p++) ok += b->problems[p].ok;
  fprintf(f, "# rootless bench\n\n- command: ");
  md(f, b->command);
  fputc('\n', f);
  machine(f);
  fprintf(f, "- date: %s; %d problems x %d solvers x %d mode%s x %d repeat%s, %d job%s at a time, "
             "%.0f s in all\n",
          when, ok, b->nsolvers, b->nmodes, b->nmodes > 1 ? "s" : "", b->repeat,
          b->repeat > 1 ? "s" : "", b->jobs, b->jobs > 1 ? "s" : "", b->elapsed);
  fprintf(f, "- times are each plan's own wall time (`wall_time_s` of its result), the median "
             "of the repeats\n");
  for (int p = 0; p < b->nproblems; p++)
    if (!b->problems[p].ok) {
      fprintf(f, "- skipped: ");
      md(f, b->problems[p].path);
      fprintf(f, " (it did not load; see the bench's messages)\n");
    }
  fputc('\n', f);
}

static int ipopt_index(const rr_Bench *b) {
  for (int s = 0; s < b->nsolvers; s++)
    if (!strcmp(b->solvers[s], "ipopt")) return s;
  return -1;
}

typedef struct SolverStats {
  int reachable, reached, unreachable, unreached_ok, nondeterministic;
  double med_wall, med_sims, med_rhs;
  int both;                 /* problems this and Ipopt reached */
  double r_sims, r_rhs, r_wall; /* median ratios to Ipopt there */
  int faster, fewer_rhs;    /* of those, where this beat Ipopt */
} SolverStats;

static SolverStats solver_stats(const rr_Bench *b, int s, int ip, rr_BenchMode m) {
  SolverStats st;
  memset(&st, 0, sizeof st);
  const int np = b->nproblems;
  double *w = malloc((size_t)(6 * np + 6) * sizeof(double));
  if (!w) return st;
  double *sm = w + np + 1, *rh = sm + np + 1, *q1 = rh + np + 1, *q2 = q1 + np + 1, *q3 = q2 + np + 1;
  int n = 0, nb = 0;
  for (int p = 0; p < np; p++) {
    Cell c = cell(b, p, s, m);
    if (!c.r) continue;
    st.nondeterministic += c.nondeterministic;
    if (b->problems[p].expect == RR_EXPECT_UNREACHABLE) {
      st.unreachable++;
      st.unreached_ok += !reached(&c);
    } else {
      st.reachable++;
      st.reached += reached(&c);
    }
    w[n] = c.wall;
    sm[n] = c.r->simulations;
    rh[n++] = (double)c.r->rhs_evaluations;
    Cell ci = ip >= 0 ? cell(b, p, ip, m) : c;
    if (ip < 0 || s == ip || !reached(&c) || !reached(&ci)) continue;
    if (b->problems[p].expect == RR_EXPECT_UNREACHABLE) continue;
    q1[nb] = c.r->simulations / ci.r->simulations;
    q2[nb] = (double)c.r->rhs_evaluations / (double)ci.r->rhs_evaluations;
    q3[nb++] = c.wall / ci.wall;
    st.faster += c.wall < ci.wall;
    st.fewer_rhs += c.r->rhs_evaluations < ci.r->rhs_evaluations;
  }
  st.med_wall = median(w, n);
  st.med_sims = median(sm, n);
  st.med_rhs = median(rh, n);
  st.both = nb;
  st.r_sims = median(q1, nb);
  st.r_rhs = median(q2, nb);
  st.r_wall = median(q3, nb);
  free(w);
  return st;
}

static void per_solver(const rr_Bench *b, FILE *f, rr_BenchMode m) {
  int ip = ipopt_index(b);
  fprintf(f, "### Per solver\n\n"
             "Success: reachable problems reached (verified). Unreachable: `expect: unreachable` "
             "problems not reported reached. Medians over every problem the solver ran.%s\n\n",
          ip >= 0 ? " Ratios to Ipopt: medians of the per-problem ratios (this solver / Ipopt) "
                    "on the reachable problems both reached; below 1 the baseline needed less."
                  : "");
  fprintf(f, "| solver | success | unreachable | median wall time (s) | median simulations | "
             "median RHS evaluations |%s\n|---|---|---|---|---|---|%s\n",
          ip >= 0 ? " both reached | simulations / Ipopt | RHS / Ipopt | time / Ipopt | faster than Ipopt |" : "",
          ip >= 0 ? "---|---|---|---|---|" : "");
  for (int s = 0; s < b->nsolvers; s++) {
    SolverStats st = solver_stats(b, s, ip, m);
    fprintf(f, "| %s | %d/%d (%.0f%%) | %d/%d | %.3g | %.4g | %.4g |", b->solvers[s], st.reached,
            st.reachable, st.reachable ? 100.0 * st.reached / st.reachable : 0.0, st.unreached_ok,
            st.unreachable, st.med_wall, st.med_sims, st.med_rhs);
    if (ip >= 0 && s == ip) fprintf(f, " - | 1 | 1 | 1 | - |");
    else if (ip >= 0 && st.both == 0) fprintf(f, " 0 | - | - | - | - |");
    else if (ip >= 0)
      fprintf(f, " %d | %.3g | %.3g | %.3g | %d of %d |", st.both, st.r_sims, st.r_rhs, st.r_wall,
              st.faster, st.both);
    fputc('\n', f);
    if (st.nondeterministic)
      fprintf(f, "\n**%s: %d problems gave different results across repeats.**\n\n", b->solvers[s],
              st.nondeterministic);
  }
  fputc('\n', f);
}

static const char *gait_name(const rr_BenchProblem *p) {
  return p->mode == RR_PLAN_SCHEDULE ? "schedule" : "constant";
}

/* the problem's name cell: escaped for Markdown */
static void name_cell(FILE *f, const rr_BenchProblem *bp) {
  fputs("| ", f);
  md(f, bp->name);
  fputs(" |", f);
}

static void per_problem(const rr_Bench *b, FILE *f, rr_BenchMode m) {
  fprintf(f, "### Per problem\n\nEach cell: status, wall time (s), simulations; the verified "
             "position error (m) when not reached.\n\n| problem | N | gait (variables) | expect |");
  for (int s = 0; s < b->nsolvers; s++) fprintf(f, " %s |", b->solvers[s]);
  fprintf(f, "\n|---|---|---|---|");
  for (int s = 0; s < b->nsolvers; s++) fprintf(f, "---|");
  fputc('\n', f);
  for (int p = 0; p < b->nproblems; p++) {
    const rr_BenchProblem *bp = &b->problems[p];
    if (!bp->ok) continue;
    name_cell(f, bp);
    fprintf(f, " %d | %s (%d) | %s |", bp->links, gait_name(bp), bp->nparams,
            bp->expect == RR_EXPECT_UNREACHABLE ? "unreachable" : "reachable");
    for (int s = 0; s < b->nsolvers; s++) {
      Cell c = cell(b, p, s, m);
      if (!c.r) fprintf(f, " - |");
      else if (reached(&c)) fprintf(f, " %s%.3g s, %.4g |", correct(b, p, &c) ? "reached " : "**reached** ", c.wall, c.r->simulations);
      else if (verified(&c))
        fprintf(f, " %s %.3g s, %.4g, %.2g m |", c.r->status, c.wall, c.r->simulations,
                c.r->position_error);
      else if (c.r->have_row) /* failed: nothing verified */
        fprintf(f, " failed %.3g s, %.4g |", c.wall, c.r->simulations);
      else {
        fprintf(f, " failed: ");
        md(f, c.r->note);
        fprintf(f, " |");
      }
    }
    fputc('\n', f);
  }
  fputc('\n', f);
}

/* Ipopt's time against each baseline's, problem by problem, and the aims of
 * issue 14: on how many problems Ipopt beat every baseline that reached,
 * and the median of Ipopt's time over the fastest baseline's */
static void time_ratios(const rr_Bench *b, FILE *f, rr_BenchMode m) {
  int ip = ipopt_index(b);
  if (ip < 0 || b->nsolvers < 2) return;
  fprintf(f, "### Time ratios to Ipopt, per problem\n\nEach cell: the baseline's wall time over "
             "Ipopt's (above 1: Ipopt was faster), where both reached; `-` where either did not. "
             "Last column: Ipopt's time over the fastest baseline that reached.\n\n"
             "| problem | Ipopt (s) |");
  for (int s = 0; s < b->nsolvers; s++)
    if (s != ip) fprintf(f, " %s |", b->solvers[s]);
  fprintf(f, " Ipopt / fastest baseline |\n|---|---|");
  for (int s = 0; s < b->nsolvers; s++) fprintf(f, "---|");
  fputc('\n', f);
  double *best = malloc((size_t)(b->nproblems + 1) * sizeof(double));
  if (!best) return;
  int nbest = 0, wins = 0;
  for (int p = 0; p < b->nproblems; p++) {
    const rr_BenchProblem *bp = &b->problems[p];
    if (!bp->ok || bp->expect == RR_EXPECT_UNREACHABLE) continue;
    Cell ci = cell(b, p, ip, m);
    name_cell(f, bp);
    if (reached(&ci)) fprintf(f, " %.3g |", ci.wall);
    else fprintf(f, " %s |", ci.r ? ci.r->status : "-");
    double fastest = HUGE_VAL;
    for (int s = 0; s < b->nsolvers; s++) {
      if (s == ip) continue;
      Cell c = cell(b, p, s, m);
      if (reached(&c)) fastest = fmin(fastest, c.wall);
      if (reached(&c) && reached(&ci)) fprintf(f, " %.3g |", c.wall / ci.wall);
      else fprintf(f, " - |");
    }
    if (reached(&ci) && isfinite(fastest)) {
      best[nbest++] = ci.wall / fastest;
      wins += ci.wall < fastest;
      fprintf(f, " %.3g |\n", ci.wall / fastest);
    } else {
      fprintf(f, " - |\n");
    }
  }
  if (nbest)
    fprintf(f, "\nIpopt faster than every baseline that reached on %d of the %d reachable problems "
               "Ipopt and a baseline reached; median Ipopt / fastest baseline %.3g.\n\n",
            wins, nbest, median(best, nbest));
  else fprintf(f, "\nNo reachable problem that Ipopt and a baseline both reached.\n\n");
  free(best);
}

/* is the baseline's verified objective below Ipopt's (beyond rounding)? */
static int lower_objective(const Cell *c, const Cell *ci) {
  return c->r->objective < ci->r->objective - 1e-9 * fmax(1.0, fabs(ci->r->objective));
}

/* where a baseline reached what Ipopt did not, beat it on time or RHS, or
 * (effort) found a gait with a lower verified objective */
static void ipopt_losses(const rr_Bench *b, FILE *f, rr_BenchMode m) {
  int ip = ipopt_index(b), any = 0;
  if (ip < 0) return;
  fprintf(f, "### Where Ipopt loses\n\n");
  for (int p = 0; p < b->nproblems; p++) {
    if (!b->problems[p].ok || b->problems[p].expect == RR_EXPECT_UNREACHABLE) continue;
    Cell ci = cell(b, p, ip, m);
    for (int s = 0; s < b->nsolvers; s++) {
      Cell c = cell(b, p, s, m);
      if (s == ip || !reached(&c)) continue;
      int obj = m == RR_BENCH_EFFORT && reached(&ci) && lower_objective(&c, &ci);
      if (!reached(&ci)) {
        fprintf(f, "- ");
        md(f, b->problems[p].name);
        fprintf(f, ": %s reached it, Ipopt did not (%s)\n", b->solvers[s], ci.r ? ci.r->status : "not run");
        any = 1;
      } else if (obj || c.wall < ci.wall || c.r->rhs_evaluations < ci.r->rhs_evaluations) {
        fprintf(f, "- ");
        md(f, b->problems[p].name);
        fprintf(f, ": %s took %.3g s and %ld RHS evaluations, Ipopt %.3g s and %ld", b->solvers[s],
                c.wall, c.r->rhs_evaluations, ci.wall, ci.r->rhs_evaluations);
        if (m == RR_BENCH_EFFORT)
          fprintf(f, "; objective %.4g against Ipopt's %.4g%s", c.r->objective, ci.r->objective,
                  obj ? " (lower)" : "");
        fputc('\n', f);
        any = 1;
      }
    }
  }
  if (!any) fprintf(f, "Nowhere: on every problem a baseline reached, Ipopt reached it too, in "
                       "less time and with fewer RHS evaluations%s.\n",
                    m == RR_BENCH_EFFORT ? ", and with an objective at or below the baseline's" : "");
  fputc('\n', f);
}

/* the verified objective of each reached plan (effort mode, or a problem
 * with an objective in reach mode: there none is minimized) */
static void objectives(const rr_Bench *b, FILE *f, rr_BenchMode m) {
  if (m != RR_BENCH_EFFORT) return;
  int ip = ipopt_index(b);
  fprintf(f, "### Objectives\n\nThe verified objective of each reached plan (effort where the "
             "problem has none); in parentheses its ratio to Ipopt's (above 1: Ipopt's gait is "
             "cheaper).\n\n| problem |");
  for (int s = 0; s < b->nsolvers; s++) fprintf(f, " %s |", b->solvers[s]);
  fprintf(f, "\n|---|");
  for (int s = 0; s < b->nsolvers; s++) fprintf(f, "---|");
  fputc('\n', f);
  for (int p = 0; p < b->nproblems; p++) {
    const rr_BenchProblem *bp = &b->problems[p];
    if (!bp->ok || bp->expect == RR_EXPECT_UNREACHABLE) continue;
    Cell ci = ip >= 0 ? cell(b, p, ip, m) : (Cell){NULL, NAN, 0};
    name_cell(f, bp);
    for (int s = 0; s < b->nsolvers; s++) {
      Cell c = cell(b, p, s, m);
      if (!reached(&c)) fprintf(f, " - |");
      else if (s != ip && reached(&ci) && ci.r->objective > 0)
        fprintf(f, " %.4g (%.3g) |", c.r->objective, c.r->objective / ci.r->objective);
      else fprintf(f, " %.4g |", c.r->objective);
    }
    fputc('\n', f);
  }
  fputc('\n', f);
}

static void problems_list(const rr_Bench *b, FILE *f) {
  fprintf(f, "## The problems\n\n");
  for (int p = 0; p < b->nproblems; p++)
    if (b->problems[p].ok) {
      fprintf(f, "- ");
      md(f, b->problems[p].path);
      fprintf(f, ": ");
      md(f, b->problems[p].description[0] ? b->problems[p].description : "(no description)");
      fputc('\n', f);
    }
  fputc('\n', f);
}

static const char *race_title(rr_BenchMode m) {
  return m == RR_BENCH_REACH
             ? "## Reach: every solver stops at its first verified reach\n\n"
               "Ipopt with `plan.objective: none`; the baselines on the reach-only cost "
               "(`plan.nlopt.weight_objective` 0), stopping once both errors are within a "
               "tenth of the tolerance.\n\n"
             : "## Effort: the objective minimized while reaching\n\n"
               "Ipopt minimizes the problem's objective (effort where it has none); the "
               "baselines minimize the squared terminal error plus the objective weighted by "
               "`plan.nlopt.weight_objective` (the bench's --effort-weight where the problem "
               "sets none), run to their own stopping rules. Their verified objectives are "
               "compared with Ipopt's below.\n\n";
}

int rr_bench_write_summary(const rr_Bench *b, const char *path, char *err, int errlen) {
  rr_AtomicFile af;
  if (rr_atomic_open(&af, path, err, errlen) != 0) return -1;
  header(b, af.f);
  for (int i = 0; i < b->nmodes; i++) {
    rr_BenchMode m = b->modes[i];
    fputs(race_title(m), af.f);
    if (m == RR_BENCH_EFFORT) fprintf(af.f, "Effort weight: %g.\n\n", b->effort_weight);
    per_solver(b, af.f, m);
    per_problem(b, af.f, m);
    time_ratios(b, af.f, m);
    objectives(b, af.f, m);
    ipopt_losses(b, af.f, m);
  }
  problems_list(b, af.f);
  if (rr_atomic_commit(&af, err, errlen) != 0) {
    rr_atomic_abort(&af);
    return -1;
  }
  return 0;
}
