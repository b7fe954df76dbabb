/* cmd_simulate.c: `rootless simulate PROBLEM.yaml [--set K=V]... [--out FILE.csv]` */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless simulate PROBLEM.yaml [--set KEY=VALUE]... [--out FILE.csv] [--quiet]\n\n"
          "Integrate the problem's gait from its initial state with CVODES and write the\n"
          "trajectory as CSV (to FILE.csv, or to standard output), one row per output step:\n"
          "  t, x, y, phi, q1..q{N-1}         head pose and joint angles (m, rad)\n"
          "  dx, dy, dphi, dq1..              their rates\n"
          "  ddx, ddy, ddphi                  head accelerations\n"
          "  th1, d2, th3 (+ d.., dd..)       RPR coordinates about nominal.base, rates, accelerations\n"
          "  comx, comy, dcomx, dcomy         centre of mass and its velocity\n"
          "  tau1..                           joint torques (N m)\n"
          "  ke                               kinetic energy (J)\n"
          "A summary (final pose, distance travelled, integrator statistics, wall time)\n"
          "goes to standard error.\n\n"
          "options:\n"
          "  --set KEY=VALUE   override a problem key by its dotted path (repeatable),\n"
          "                    e.g. --set robot.links=5 --set nominal.type=PPR\n"
          "  --out FILE.csv    write the trajectory here (atomically: whole or not at all)\n"
          "  --quiet           no progress line and no summary\n"
          "  --help            this text\n\n"
          "exit codes: 0 ok, 2 bad input, 3 numerical failure, 130 interrupted\n");
}

typedef struct Sampler {
  FILE *f;
  int nj;
  long rows;
  int failed;       /* a row was not finite: nothing more is written */
  char err[160];    /* which column, at what time */
  double first[3], last[3], com0[2], com1[2], path;
} Sampler;

static int sample(const rr_Observation *o, const double *y, void *user) {
  (void)y;
  Sampler *s = user;
  /* a write error shows again, and is reported, when the file is committed */
  if (rr_csv_row(s->f, o, s->nj, s->err, sizeof s->err) == RR_ERR_NONFINITE) {
    s->failed = 1;
    return 1;
  }
  if (s->rows == 0) {
    memcpy(s->first, o->pose, sizeof s->first);
    memcpy(s->com0, o->com, sizeof s->com0);
  } else {
    s->path += hypot(o->pose[0] - s->last[0], o->pose[1] - s->last[1]);
  }
  memcpy(s->last, o->pose, sizeof s->last);
  memcpy(s->com1, o->com, sizeof s->com1);
  s->rows++;
  return 0;
}

/* Significant digits of the quadratures (work, effort) worth printing. They
 * are integrated on the states' steps but not in CVODES' error test, so
 * they carry about the global error of a run, (steps x rtol) relative
 * (docs/cli.md): paper-8r's effort moved in its 4th digit with the output
 * step, 21743 steps at rtol 1e-8 give 3 digits. */
static int reliable_digits(long steps, double rtol) {
  double rel = (double)(steps > 1 ? steps : 1) * rtol;
  int d = (int)floor(-log10(rel));
  return d < 1 ? 1 : d > 6 ? 6 : d;
}

static int copy_to_stdout(FILE *f) {
  char buf[1 << 15];
  size_t k;
  errno = 0;
  rewind(f);
  while ((k = fread(buf, 1, sizeof buf, f)) > 0)
    if (fwrite(buf, 1, k, stdout) != k) return -1;
  return fflush(stdout);
}

static int on_opt(int val, const char *arg, void *user) {
  (void)val;
  *(const char **)user = arg; /* --out */
  return -1;
}

int rr_cmd_simulate(int argc, char **argv) {
  static const struct option extra[] = {{"out", required_argument, NULL, 256},
                                        {NULL, 0, NULL, 0}};
  rr_CommonArgs a;
  const char *out = NULL;
  int code = rr_cli_parse("simulate", argc, argv, extra, on_opt, &out, usage, &a);
  if (code >= 0) {
    rr_cli_args_free(&a);
    return code;
  }
  const rr_CliFile files[] = {{"", a.problem, 0}, {"--out", out, 1}};
  if ((code = rr_cli_distinct_files("simulate", files, 2)) != 0) {
    rr_cli_args_free(&a);
    return code;
  }
  rr_Problem *p = rr_cli_load_problem("simulate", &a, &code);
  rr_cli_args_free(&a);
  if (!p) return code;

  char err[512];
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  if (!m) {
    rr_cli_error("simulate", "%s: %s", p->source, err);
    rr_problem_free(p);
    return RR_EXIT_INPUT;
  }
  rr_Gait g = rr_gait_constant(&p->gait, p->phase0);

  /* the output exists whole or not at all: a temporary beside --out, or a
   * scratch file copied to standard output at the end */
  rr_AtomicFile af = {0};
  FILE *f = NULL;
  if (out) {
    if (rr_atomic_open(&af, out, err, sizeof err) != 0) {
      rr_cli_error("simulate", "--out: %s", err);
      rr_model_destroy(m);
      rr_problem_free(p);
      return RR_EXIT_INPUT;
    }
    f = af.f;
  } else if (!(f = tmpfile())) {
    rr_cli_error("simulate", "cannot create a scratch file for the output");
    rr_model_destroy(m);
    rr_problem_free(p);
    return RR_EXIT_INTERNAL;
  }
  Sampler s = {.f = f, .nj = rr_model_njoints(m)};
  rr_csv_robot(f, p);
  rr_csv_header(f, s.nj);
  rr_Progress prog;
  rr_progress_start(&prog, "simulate", a.quiet);
  rr_RunResult res;
  rr_cli_run(p, m, &g, sample, &s, &prog, &res);

  if (res.status != RR_OK || s.failed) {
    if (s.failed)
      rr_cli_error("simulate", "%s: the trajectory is not finite: %s; no output written",
                   p->source, s.err);
    else if (res.status == RR_ERR_INTERRUPTED)
      rr_cli_error("simulate", "%s; no output written", res.message);
    else
      rr_cli_error("simulate", "%s: %s", p->source, res.message);
    if (out) rr_atomic_abort(&af);
    else fclose(f);
    code = s.failed ? RR_EXIT_NUMERIC : rr_cli_exit_code(res.status);
  } else {
    int bad = out ? rr_atomic_commit(&af, err, sizeof err) : copy_to_stdout(f);
    if (!out) fclose(f);
    if (bad) {
      if (out) rr_cli_error("simulate", "%s", err);
      else rr_cli_error("simulate", "writing standard output failed: %s",
                        errno == EBADF ? "it is closed" : strerror(errno));
      code = RR_EXIT_INPUT;
    }
  }
  if (res.status == RR_OK && !s.failed && !a.quiet && code == RR_EXIT_OK) {
    const rr_SimStats *st = &res.stats;
    const int dg = reliable_digits(st->steps, p->sim.rtol);
    fprintf(stderr,
            "rootless simulate: %s (%d links, %s, %s friction, %s drive, %s)\n"
            "  final pose    x = %.6f m, y = %.6f m, phi = %.6f rad at t = %g s\n"
            "  travelled     head %.6f m net (%.6f m along its path), centre of mass %.6f m\n"
            "  integrator    %ld steps, %ld RHS evaluations, %ld Jacobian evaluations, "
            "%ld factorizations, %ld error-test failures\n"
            "  work          drive %#.*g J, ground %#.*g J, effort %#.*g N^2 m^2 s\n"
            "                (%d significant digits: quadratures are not in the error test)\n"
            "  wall time     %.3f s\n"
            "  output        %s (%ld rows)\n",
            p->source, rr_model_nlinks(m), rr_nominal_name(rr_model_nominal(m)),
            rr_friction_name(rr_model_friction(m)->model), rr_drive_name(rr_model_drive(m)),
            p->sim.method == RR_METHOD_ADAMS ? "Adams" : "BDF", s.last[0], s.last[1], s.last[2],
            res.t_end, hypot(s.last[0] - s.first[0], s.last[1] - s.first[1]), s.path,
            hypot(s.com1[0] - s.com0[0], s.com1[1] - s.com0[1]), st->steps, st->rhs_evals,
            st->jac_evals, st->lin_setups, st->err_fails, dg, res.quad[RR_QUAD_DRIVE_WORK], dg,
            res.quad[RR_QUAD_FRICTION_WORK], dg, res.quad[RR_QUAD_EFFORT], dg, res.wall_time,
            out ? out : "standard output", s.rows);
  }
  rr_model_destroy(m);
  rr_problem_free(p);
  return code;
}
