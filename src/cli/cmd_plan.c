/* cmd_plan.c: `rootless plan PROBLEM.yaml [--target X,Y,PHI] [--out RESULT.json]
 * [--trajectory FILE.csv] [--warm-start RESULT.json]`: find the gait that
 * takes the head to a target pose, verify it, and report. */
#include <errno.h>
#include <getopt.h>
#include <libfyaml.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "result_impl.h"
#include "rootless/library.h"
#include "rootless/result.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless plan PROBLEM.yaml [--set KEY=VALUE]... [--target X,Y,PHI]\n"
          "                     [--out RESULT.json] [--trajectory FILE.csv]\n"
          "                     [--animate FILE.html] [--warm-start RESULT.json | --library FILE.db]\n"
          "                     [--solver S] [--quiet]\n\n"
          "Find serpenoid gait parameters that take the robot from its initial pose to the\n"
          "target pose (target.pose in the problem, or --target) by direct multiple shooting\n"
          "with CVODES sensitivities and Ipopt (plan.solver). The returned gait is then\n"
          "simulated once more from the start at plan.verify_rtol, and only that verified\n"
          "pose decides the status: reached, not_reached or infeasible.\n\n"
          "options:\n"
          "  --target X,Y,PHI        target pose (m, m, rad); a component may be `free`\n"
          "  --out RESULT.json       the result (default: standard output)\n"
          "  --trajectory FILE.csv   the verified motion, in `rootless simulate`'s columns\n"
          "  --animate FILE.html     the verified motion as a self-contained animation\n"
          "  --warm-start FILE.json  start from a previous result's gait\n"
          "  --library FILE.db       a library of this robot (rootless library): of kind\n"
          "                          targets, start from the gait of its nearest reached\n"
          "                          entry; of kind motion, its gaits inside plan.bounds are\n"
          "                          the gait-cycle map (plan.guess), no short runs simulated\n"
          "  --solver S              ipopt (the default), or a derivative-free baseline on\n"
          "                          single shooting: nlopt:cobyla, nlopt:bobyqa,\n"
          "                          nlopt:neldermead, nlopt:sbplx, nlopt:direct, nlopt:crs2,\n"
          "                          nlopt:isres (the same as --set plan.solver=S)\n"
          "  --set KEY=VALUE         override a problem key (repeatable)\n"
          "  --quiet                 no progress and no summary on standard error\n"
          "  --help                  this text\n\n"
          "exit codes: 0 reached, 2 bad input, 3 not reached / infeasible / numerical\n"
          "failure, 130 interrupted (the best start that had finished, if any, is\n"
          "written marked \"partial\": true)\n");
}

typedef struct PlanArgs {
  const char *out, *trajectory, *warm, *target, *animate, *library, *solver;
  char target_set[256], solver_set[96];
} PlanArgs;

enum { OPT_OUT = 256, OPT_TRAJ, OPT_WARM, OPT_TARGET, OPT_ANIMATE, OPT_LIBRARY, OPT_SOLVER };

static int on_opt(int val, const char *arg, void *user) {
  PlanArgs *a = user;
  switch (val) {
    case OPT_OUT: a->out = arg; break;
    case OPT_TRAJ: a->trajectory = arg; break;
    case OPT_WARM: a->warm = arg; break;
    case OPT_TARGET: a->target = arg; break;
    case OPT_ANIMATE: a->animate = arg; break;
    case OPT_LIBRARY: a->library = arg; break;
    case OPT_SOLVER: a->solver = arg; break;
  }
  return -1;
}

/* --target X,Y,PHI -> the override target.pose=[X,Y,PHI] */
static int target_override(const char *spec, char *out, size_t len) {
  char buf[200], warn[128], *save = NULL;
  double v;
  if (strlen(spec) >= sizeof buf) return -1;
  snprintf(buf, sizeof buf, "%s", spec);
  int n = 0;
  size_t at = (size_t)snprintf(out, len, "target.pose=[");
  for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save), n++) {
    while (*tok == ' ') tok++;
    if (strcmp(tok, "free") != 0) { /* a number: parsed (and so v set) before it is looked at */
      if (rr_cli_parse_double(tok, &v) != 0) return -1;
      if (n == 2 && rr_angle_suspicious("--target PHI", v, warn, sizeof warn))
        fprintf(stderr, "rootless plan: warning: %s\n", warn);
    }
    at += (size_t)snprintf(out + at, at < len ? len - at : 0, "%s%s", n ? "," : "", tok);
  }
  snprintf(out + at, at < len ? len - at : 0, "]");
  return n == 3 ? 0 : -1;
}

static int progress(const rr_PlanProgress *p, void *user) {
  const int *quiet = user;
  if (!*quiet)
    fprintf(stderr, "  start %d/%d  iter %3d  objective %12.6e  infeasibility %9.3e  %6.1f s\n",
            p->start + 1, p->starts, p->iteration, p->objective, p->infeasibility, p->elapsed);
  return 0;
}

static int write_result(const rr_PlanResult *r, const rr_Problem *p, int partial, const char *out) {
  char err[512] = "writing the result failed";
  if (!out) {
    errno = 0;
    if (rr_result_write_json(r, p, partial, stdout) == RR_OK && fflush(stdout) == 0 &&
        !ferror(stdout))
      return 0;
    rr_cli_error("plan", "writing standard output failed%s%s", errno ? ": " : "",
                 errno ? strerror(errno) : "");
    return -1;
  }
  rr_AtomicFile af;
  if (rr_atomic_open(&af, out, err, sizeof err) != 0) {
    rr_cli_error("plan", "--out: %s", err);
    return -1;
  }
  if (rr_result_write_json(r, p, partial, af.f) != RR_OK || rr_atomic_commit(&af, err, sizeof err) != 0) {
    rr_cli_error("plan", "--out: %s", err);
    rr_atomic_abort(&af);
    return -1;
  }
  return 0;
}

typedef struct Rows {
  FILE *f;               /* the CSV, or NULL */
  rr_Trajectory *tr;     /* the samples for an animation, or NULL */
  int nj;
  int failed;            /* an exit code: a row not finite (3) or out of memory (1) */
  char err[160];
} Rows;

static int row(const rr_Observation *o, const double *y, void *user) {
  (void)y;
  Rows *w = user;
  if (rr_csv_check(o, w->nj, w->err, sizeof w->err)) {
    w->failed = RR_EXIT_NUMERIC; /* neither file ever holds inf or NaN */
    return 1;
  }
  if (w->f) rr_csv_row(w->f, o, w->nj, NULL, 0);
  if (w->tr && rr_trajectory_append(w->tr, o) != 0) {
    w->failed = RR_EXIT_INTERNAL;
    snprintf(w->err, sizeof w->err, "out of memory");
  }
  return w->failed;
}

/* The verified gait's motion: the plan's verification run (rr_replay)
 * repeated with samples, as a trajectory CSV in simulate's columns and/or
 * an animation.
 * Returns 0 or the exit code: RR_EXIT_INPUT when a file cannot be written
 * (a missing directory, a full device), RR_EXIT_NUMERIC when the replay
 * itself fails, RR_EXIT_INTERNAL when out of memory. */
static int replay(const rr_Problem *p, const rr_PlanProblem *prob, const rr_Model *m,
                  const rr_PlanResult *r, const char *csv, const char *html) {
  char err[512];
  rr_AtomicFile af = {0}, ah = {0};
  rr_Trajectory tr;
  int have_tr = 0, code = 0;
  if (csv && rr_atomic_open(&af, csv, err, sizeof err) != 0) {
    rr_cli_error("plan", "--trajectory: %s", err);
    return RR_EXIT_INPUT;
  }
  if (html && (rr_atomic_open(&ah, html, err, sizeof err) != 0 ||
               rr_trajectory_init(&tr, p->name[0] ? p->name : p->source, rr_model_njoints(m)) != 0)) {
    rr_cli_error("plan", "--animate: %s", ah.f ? "out of memory" : err);
    if (csv) rr_atomic_abort(&af);
    if (ah.f) rr_atomic_abort(&ah);
    return ah.f ? RR_EXIT_INTERNAL : RR_EXIT_INPUT;
  }
  have_tr = html != NULL;
  /* the verification run itself (rr_plan_replay_options), sampled at the
   * problem's output step */
  rr_ReplayOptions ro = rr_plan_replay_options(prob, &p->plan);
  ro.sample_step = p->sim.output_step;
  rr_Gait g = rr_plan_result_gait(r);
  Rows w = {csv ? af.f : NULL, have_tr ? &tr : NULL, rr_model_njoints(m), 0, ""};
  if (csv) {
    rr_csv_robot(af.f, p); /* the file alone then draws the robot (plot, animate) */
    rr_csv_header(af.f, w.nj);
  }
  rr_ReplayResult v;
  rr_Status st = rr_replay(m, &g, r->horizon, p->head, p->nominal_rates, &ro, row, &w,
                           &rr_cli_interrupted, &v, err, sizeof err);
  if (st != RR_OK || w.failed) {
    if (w.failed == RR_EXIT_NUMERIC)
      rr_cli_error("plan", "replaying the gait: the trajectory is not finite: %s; no %s written",
                   w.err, csv && html ? "trajectory or animation" : csv ? "trajectory" : "animation");
    else
      rr_cli_error("plan", "replaying the gait: %s", w.failed ? w.err : err);
    code = w.failed ? w.failed : rr_cli_exit_code(st);
  }
  if (!code && csv && rr_atomic_commit(&af, err, sizeof err) != 0) {
    rr_cli_error("plan", "--trajectory: %s", err);
    code = RR_EXIT_INPUT;
  }
  if (!code && html) {
    /* the target as the plan saw it; a free position component shows no target */
    rr_FigureTarget t = {!isnan(p->target.pose[0]) && !isnan(p->target.pose[1]),
                         {p->target.pose[0], p->target.pose[1], p->target.pose[2]},
                         p->target.tol_position, p->target.tol_heading};
    errno = 0;
    if (rr_animate_write(ah.f, &tr, p->length, &t, p->name[0] ? p->name : p->source) != 0)
      snprintf(err, sizeof err, "writing '%s' failed: %s", html, strerror(errno ? errno : EIO));
    else if (rr_atomic_commit(&ah, err, sizeof err) == 0)
      err[0] = '\0';
    if (err[0]) {
      rr_cli_error("plan", "--animate: %s", err);
      code = RR_EXIT_INPUT;
    }
  }
  if (csv && code) rr_atomic_abort(&af);
  if (html && code) rr_atomic_abort(&ah);
  if (have_tr) rr_trajectory_free(&tr);
  return code;
}

/* Is the warm start's robot this problem's? The result file records the
 * problem it was planned for ("problem"); its robot (robot, friction and
 * drive, as rr_library_robot_hash and --library compare them) must be
 * this one's: a gait of another robot is no guess for this one. A result
 * without that record (written by another tool) is taken as it is.
 * Returns 0 or RR_EXIT_INPUT with the mismatch named. */
static int warm_same_robot(const char *path, const rr_Problem *p) {
  struct fy_parse_cfg cfg = {.flags = FYPCF_QUIET};
  struct fy_document *doc = fy_document_build_from_file(&cfg, path);
  struct fy_node *n = doc ? fy_node_by_path(fy_document_root(doc), "/problem", (size_t)-1,
                                            FYNWF_DONT_FOLLOW)
                          : NULL;
  char *text = n && fy_node_is_mapping(n) ? fy_emit_node_to_string(n, FYECF_MODE_FLOW_ONELINE)
                                          : NULL;
  rr_Problem *w = NULL;
  rr_ProblemError pe;
  int code = 0;
  if (text && rr_problem_parse(text, strlen(text), path, NULL, 0, &w, &pe) != RR_OK) {
    rr_cli_error("plan", "--warm-start: %s: its \"problem\" is not a problem this version "
                 "reads (%s), so its robot cannot be checked", path, pe.message);
    code = RR_EXIT_INPUT;
  }
  char hw[17], hp[17];
  if (w && rr_library_robot_hash(w, hw) == RR_OK && rr_library_robot_hash(p, hp) == RR_OK &&
      strcmp(hw, hp) != 0) {
    if (w->model.nlinks != p->model.nlinks)
      rr_cli_error("plan", "--warm-start: %s is a plan for a robot of %d links, this problem's "
                   "has %d (robot.links)", path, w->model.nlinks, p->model.nlinks);
    else if (w->model.drive != p->model.drive)
      rr_cli_error("plan", "--warm-start: %s is a plan for a robot with another drive.type",
                   path);
    else
      rr_cli_error("plan", "--warm-start: %s is a plan for another robot (its robot, friction "
                   "or drive differ from this problem's)", path);
    code = RR_EXIT_INPUT;
  }
  rr_problem_free(w);
  free(text);
  if (doc) fy_document_destroy(doc);
  return code;
}

static void component(char *buf, size_t len, double v) {
  if (isnan(v)) snprintf(buf, len, "free");
  else snprintf(buf, len, "%.6g", v);
}

static void summary(const rr_PlanResult *r, const rr_Problem *p) {
  char c[3][32];
  for (int i = 0; i < 3; i++) component(c[i], sizeof c[i], p->target.pose[i]);
  /* failed: no verification run ended, so there is no pose, error or
   * objective to show (only the verified ones are) */
  const int verified = r->status != RR_PLAN_FAILED;
  fprintf(stderr,
          "rootless plan: %s -> %s (%s)\n"
          "  target        (%s, %s, %s) %s, tolerance %.3g m, %.3g rad\n",
          p->source, rr_plan_status_str(r->status), r->message, c[0], c[1], c[2],
          p->target.point == RR_TARGET_COM ? "of the centre of mass" : "of the head",
          p->target.tol_position, p->target.tol_heading);
  if (verified)
    fprintf(stderr,
            "  reached       x = %.6f m, y = %.6f m, phi = %.6f rad (verified at rtol %.0e)\n"
            "  error         %.3e m, %.3e rad\n",
            r->reached[0], r->reached[1], r->reached[2], p->plan.verify_rtol, r->err_position,
            r->err_heading);
  else
    fprintf(stderr, "  reached       none verified (no verification run of the gait ended)\n");
  if (r->nnodes == 1)
    fprintf(stderr, "  gait          A = %.6f rad, omega = %.6f rad/s, beta = %.6f rad, gamma = %.6f rad\n",
            r->params[0].amplitude, r->params[0].frequency, r->params[0].phase_lag,
            r->params[0].offset);
  else {
    fprintf(stderr, "  gait          a schedule of %d nodes over %.4g s:\n", r->nnodes, r->horizon);
    for (int i = 0; i < r->nnodes; i++)
      fprintf(stderr, "    t = %7.4f s  A = %.6f rad, omega = %.6f rad/s, beta = %.6f rad, "
              "gamma = %.6f rad, psi = %.6f rad\n", r->times[i], r->params[i].amplitude,
              r->params[i].frequency, r->params[i].phase_lag, r->params[i].offset,
              r->phases[i]);
  }
  if (r->guess[0])
    fprintf(stderr, "  guess         %s: A = %.6g, omega = %.6g, beta = %.6g, gamma = %.6g (plan.guess)\n",
            r->guess, r->guess_gait.amplitude, r->guess_gait.frequency, r->guess_gait.phase_lag,
            r->guess_gait.offset);
  if (r->map[0])
    fprintf(stderr, "  map           %s, %.1f simulations (%s)\n",
            !strcmp(r->map, "library") ? "from the motion library (--library)" : "simulated on a grid",
            r->map_simulations, !strcmp(r->map, "library") ? "its best gaits over the horizon"
                                                          : "short runs, then its best gaits over the horizon");
  if (r->map_note[0]) fprintf(stderr, "  map note      %s\n", r->map_note);
  if (r->segments > 0)
    fprintf(stderr, "  segments      %d%s\n", r->segments,
            p->plan.segments == RR_PLAN_SEGMENTS_AUTO ? " (plan.segments auto)" : "");
  char value[32] = "-";
  if (verified) snprintf(value, sizeof value, "%.6g", r->objective);
  fprintf(stderr, "  objective     %s (%s), horizon %.4g s\n", value,
          p->plan.objective == RR_OBJECTIVE_EFFORT   ? "effort, N^2 m^2 s"
          : p->plan.objective == RR_OBJECTIVE_ENERGY ? "positive work, J"
          : p->plan.objective == RR_OBJECTIVE_TIME   ? "time, s"
                                                     : "none",
          r->horizon);
  if (r->starts > 0)
    fprintf(stderr, "  solver        %s: %s after %d iterations (start %d of %d)\n", r->solver,
            r->solver_status, r->iterations, r->start + 1, r->starts);
  else
    fprintf(stderr, "  solver        %s: %s (no start was run)\n", r->solver, r->solver_status);
  fprintf(stderr, "  work          %.1f simulations (horizon equivalents), %ld RHS evaluations, %.2f s\n",
          r->simulations, r->rhs_evaluations, r->wall_time);
  if (r->peak_torque_joint > 0) {
    fprintf(stderr, "  torque        peak |tau_%d| = %.4g N m at t = %.4g s", r->peak_torque_joint,
            r->peak_torque, r->peak_torque_time);
    if (p->plan.torque_limit > 0) fprintf(stderr, " (limit %.4g N m)", p->plan.torque_limit);
    fputc('\n', stderr);
  }
  if (r->jacobian_check >= 0)
    fprintf(stderr, "  derivatives   largest relative Jacobian error vs central differences %.2e\n",
            r->jacobian_check);
}

int rr_cmd_plan(int argc, char **argv) {
  static const struct option extra[] = {{"out", required_argument, NULL, OPT_OUT},
                                        {"trajectory", required_argument, NULL, OPT_TRAJ},
                                        {"warm-start", required_argument, NULL, OPT_WARM},
                                        {"target", required_argument, NULL, OPT_TARGET},
                                        {"solver", required_argument, NULL, OPT_SOLVER},
                                        {"animate", required_argument, NULL, OPT_ANIMATE},
                                        {"library", required_argument, NULL, OPT_LIBRARY},
                                        {NULL, 0, NULL, 0}};
  PlanArgs pa;
  memset(&pa, 0, sizeof pa);
  rr_CommonArgs a;
  int code = rr_cli_parse("plan", argc, argv, extra, on_opt, &pa, usage, &a);
  if (code >= 0) {
    rr_cli_args_free(&a);
    return code;
  }
  if (pa.target) {
    if (target_override(pa.target, pa.target_set, sizeof pa.target_set) != 0) {
      rr_cli_error("plan", "--target: expected X,Y,PHI (three finite numbers or `free`), got '%s'",
                   pa.target);
      rr_cli_args_free(&a);
      return RR_EXIT_INPUT;
    }
    a.sets[a.nsets++] = pa.target_set;
    a.warned = "target.pose[2]"; /* told above, as --target's */
  }
  if (pa.solver) {
    /* quoted, a YAML flow scalar; the loader checks the name */
    snprintf(pa.solver_set, sizeof pa.solver_set, "plan.solver=\"%.60s\"", pa.solver);
    a.sets[a.nsets++] = pa.solver_set;
  }
  const rr_CliFile files[] = {{"", a.problem, 0},          {"--warm-start", pa.warm, 0},
                              {"--library", pa.library, 0}, {"--out", pa.out, 1},
                              {"--trajectory", pa.trajectory, 1}, {"--animate", pa.animate, 1}};
  if ((code = rr_cli_distinct_files("plan", files, 6)) != 0) {
    rr_cli_args_free(&a);
    return code;
  }
  rr_Problem *p = rr_cli_load_problem("plan", &a, &code);
  int quiet = a.quiet;
  rr_cli_args_free(&a);
  if (!p) return code;

  char err[1024] = "";
  rr_PlanResult warm, r;
  rr_MapMotion *motions = NULL; /* --library of kind motion: the gait-cycle map's gaits */
  int lib_motion = 0;
  memset(&warm, 0, sizeof warm);
  memset(&r, 0, sizeof r);
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  if (!m) {
    rr_cli_error("plan", "%s: %s", p->source, err);
    rr_problem_free(p);
    return RR_EXIT_INPUT;
  }
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  if (pa.warm) {
    rr_Status st = rr__result_read_json(pa.warm, &rr_cli_interrupted, &warm, err, sizeof err);
    if (st != RR_OK) {
      rr_cli_error("plan", "--warm-start: %s", err);
      code = rr_cli_exit_code(st);
      goto done;
    }
    if ((code = warm_same_robot(pa.warm, p)) != 0) goto done;
    prob.warm_params = warm.params;
    prob.warm_nnodes = warm.nnodes;
    prob.warm_horizon = warm.horizon;
  }
  /* --library: the nearest reached entry of a targets library (a warm
   * start), or a motion library's gaits (the gait-cycle map) */
  rr_LibraryEntry lib_entry;
  if (pa.library) {
    if (pa.warm) rr_cli_error("plan", "--warm-start and --library: give one of them");
    int nm = 0;
    code = pa.warm ? RR_EXIT_INPUT
                   : rr_cli_library_plan(pa.library, p, quiet, &lib_entry, &motions, &nm, &lib_motion);
    if (code != 0) goto done;
    if (lib_motion && strcmp(p->plan.solver, "ipopt") != 0) {
      /* the baselines start from the problem's gait: no map to build */
      fprintf(stderr, "rootless plan: warning: --library %s: %s starts from the problem's gait "
              "and builds no gait-cycle map, so the motion library is not used\n",
              pa.library, p->plan.solver);
    } else if (lib_motion) {
      prob.map_motions = motions;
      prob.nmap_motions = nm;
    } else {
      prob.warm_params = lib_entry.plan.params;
      prob.warm_nnodes = lib_entry.plan.nnodes;
      prob.warm_horizon = lib_entry.plan.horizon;
    }
  }
  /* output paths are checked before the work: a run never ends unwritable */
  const char *paths[3] = {pa.out, pa.trajectory, pa.animate};
  const char *flags[3] = {"--out", "--trajectory", "--animate"};
  for (int i = 0; i < 3; i++) {
    const char *path = paths[i];
    rr_AtomicFile probe;
    if (path && rr_atomic_open(&probe, path, err, sizeof err) != 0) {
      rr_cli_error("plan", "%s: %s", flags[i], err);
      code = RR_EXIT_INPUT;
      goto done;
    }
    if (path) rr_atomic_abort(&probe);
  }
  const int segs = rr_plan_resolved(&p->plan).segments, nodes = rr_plan_nodes(&p->plan);
  char mode[48];
  if (p->plan.mode == RR_PLAN_SCHEDULE) snprintf(mode, sizeof mode, "schedule mode (%d nodes)", nodes);
  else snprintf(mode, sizeof mode, "constant mode");
  if (!quiet)
    fprintf(stderr, "rootless plan: %s, %s, %d segment%s%s, %s, %d start%s\n", p->source, mode, segs,
            segs == 1 ? "" : "s", p->plan.segments == RR_PLAN_SEGMENTS_AUTO ? " (auto)" : "",
            p->plan.solver, p->plan.starts, p->plan.starts > 1 ? "s" : "");
  rr_Status st = rr_plan(&prob, &p->plan, progress, &quiet, &rr_cli_interrupted, &r, err, sizeof err);
  if (st == RR_ERR_INTERRUPTED) {
    /* a start that finished before the signal has a verified gait: it is
     * written, marked "partial": true and "status": "interrupted" */
    code = RR_EXIT_INTERRUPTED;
    if (!r.params || r.status == RR_PLAN_FAILED) { /* failed: no verified gait */
      rr_cli_error("plan", "interrupted; no start had finished, no result written");
      goto done;
    }
    snprintf(r.message, sizeof r.message,
             "interrupted before all %d starts finished: the best finished start (%s)",
             p->plan.starts, rr_plan_status_str(r.status));
    if (write_result(&r, p, 1, pa.out) != 0) code = RR_EXIT_INPUT;
    else rr_cli_error("plan", "interrupted; the best finished start written, marked partial");
    goto done;
  }
  if (st != RR_OK) {
    rr_cli_error("plan", "%s: %s", p->source, err);
    code = rr_cli_exit_code(st);
    goto done;
  }
  if (!quiet) summary(&r, p);
  code = r.status == RR_PLAN_REACHED ? RR_EXIT_OK : RR_EXIT_NUMERIC;
  if (write_result(&r, p, 0, pa.out) != 0) code = RR_EXIT_INPUT;
  if ((pa.trajectory || pa.animate) && r.status != RR_PLAN_FAILED) {
    /* an unwritable file is bad input (2) whatever the plan's outcome, as for
     * --out; a replay that fails numerically is a numerical failure (3) */
    int rc = replay(p, &prob, m, &r, pa.trajectory, pa.animate);
    if (rc == RR_EXIT_INPUT || rc == RR_EXIT_INTERRUPTED) code = rc;
    else if (rc) code = code ? code : rc;
  }
done:
  free(motions);
  rr_plan_result_free(&r);
  rr_plan_result_free(&warm);
  rr_model_destroy(m);
  rr_problem_free(p);
  return code;
}
