/* bench_main.c: the speed benchmark of issue 2, in one run.
 *
 *   1. the cost of one forward-dynamics evaluation (what the CVODES
 *      right-hand side does) for N = 3 .. 65, both nominal mechanisms, with
 *      MuJoCo's mj_forward on the same snake timed beside it;
 *   2. paper-8r's work-precision table (BDF and Adams, rtol 1e-6 .. 1e-10)
 *      against a tight reference;
 *   3. whole runs at equal final-pose accuracy against MuJoCo's RK4:
 *      paper-8r and a stiff robot (uniform-rod inertia, K = 1e3, D = 2).
 *
 * Output is Markdown, so results/BENCHMARKS.md can quote it as printed.
 * Timings are medians over repeated batches or runs (the machine is shared
 * and noisy); the repetitions are printed with them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_mujoco.h"
#include "bench_rootless.h"
#include "bench_util.h"

#define NSIZES 6
static const int kSizes[NSIZES] = {3, 5, 9, 17, 33, 65};

typedef struct Opts {
  int reps;          /* whole runs per timing */
  int eval_reps;     /* batches per evaluation timing */
  double min_batch;  /* s per batch */
  double tol;        /* pose accuracy of the equal-accuracy runs */
  int parts;         /* bit i: run part i + 1 */
  const char *problem;
} Opts;

/* the numbers the summary compares with the aims */
typedef struct Summary {
  double eval_ratio[2]; /* N = 9: RPR, PPR over mj_forward */
  double run_ratio[2];  /* paper-8r, stiff: best rootless over RK4 */
} Summary;

/* --- the machine ------------------------------------------------------------ */

static void cpu_model(char *out, size_t len) {
  snprintf(out, len, "unknown");
  FILE *f = fopen("/proc/cpuinfo", "r");
  if (!f) return;
  char line[512];
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "model name", 10) != 0) continue;
    const char *v = strchr(line, ':');
    if (!v) break;
    v++;
    while (*v == ' ' || *v == '\t') v++;
    snprintf(out, len, "%s", v);
    out[strcspn(out, "\n")] = '\0';
    break;
  }
  fclose(f);
}

static void print_header(const Opts *o) {
  char cpu[256], date[64];
  time_t now = time(NULL);
  strftime(date, sizeof date, "%Y-%m-%d %H:%M %Z", localtime(&now));
  cpu_model(cpu, sizeof cpu);
  printf("# rootless speed benchmark\n\n");
  printf("- date: %s\n", date);
  printf("- machine: %ld cores (nproc), %s\n", sysconf(_SC_NPROCESSORS_ONLN), cpu);
  printf("- MuJoCo: %s\n", bm_version());
  printf("- repetitions: %d batches of >= %.0f ms per evaluation timing, %d runs per whole-run "
         "timing; medians\n\n",
         o->eval_reps, 1e3 * o->min_batch, o->reps);
}

/* --- 1. one evaluation --------------------------------------------------------- */

/* largest difference of a from b relative to the largest |b| */
static double rel_diff(const double *a, const double *b, int n) {
  double dmax = 0, bmax = 0;
  for (int i = 0; i < n; i++) {
    dmax = fmax(dmax, fabs(a[i] - b[i]));
    bmax = fmax(bmax, fabs(b[i]));
  }
  return dmax / (bmax > 0 ? bmax : 1.0);
}

/* both mechanisms' accelerations in PPR coordinates (head, then joints) */
static void ppr_accel(const br_Rhs *r, double *acc) {
  const int n = rr_model_ncoords(r->model);
  br_head_accel(r, acc);
  memcpy(acc + 3, r->thetaddot + 3, (size_t)(n - 3) * sizeof(double));
}

typedef struct EvalRow {
  double cost[4];  /* RPR, PPR, mj_forward, mj_forward without the callback (s) */
  double agree[2]; /* RPR, PPR relative difference from MuJoCo's qacc */
  double piece[6]; /* PPR: gait, id, M, Cholesky, solve, Jacobian column (s) */
} EvalRow;

/* one robot size: both mechanisms at the same physical state, and MuJoCo */
typedef struct EvalCase {
  rr_Model *model[2]; /* RPR, PPR */
  br_Rhs rhs[2];
  bm_Snake *snake;
  double *qpos, *qvel, *acc; /* (n) each */
} EvalCase;

static void case_free(EvalCase *c) {
  bm_destroy(c->snake);
  for (int k = 0; k < 2; k++) {
    br_rhs_free(&c->rhs[k]);
    rr_model_destroy(c->model[k]);
  }
  free(c->qpos);
}

static int case_init(EvalCase *c, int N, const rr_Gait *g) {
  const int n = N + 2;
  const unsigned seed = 12345u + (unsigned)N;
  memset(c, 0, sizeof *c);
  c->model[0] = br_robot(N, RR_NOMINAL_RPR);
  c->model[1] = br_robot(N, RR_NOMINAL_PPR);
  c->qpos = malloc((size_t)(3 * n) * sizeof(double));
  if (!c->model[0] || !c->model[1] || !c->qpos) return -1;
  c->qvel = c->qpos + n;
  c->acc = c->qvel + n;
  if (br_rhs_init(&c->rhs[0], c->model[0], g, seed, NULL, NULL) != RR_OK ||
      br_rhs_init(&c->rhs[1], c->model[1], g, seed, c->qpos, c->qvel) != RR_OK)
    return -1;
  if (!bm_available()) return 0;
  char err[1024] = "";
  c->snake = bm_create(c->model[1], g, err, sizeof err);
  if (!c->snake) {
    fprintf(stderr, "bench: MuJoCo snake N = %d: %s\n", N, err);
    return 0;
  }
  bm_set_state(c->snake, c->rhs[1].t, c->qpos, c->qvel);
  return 0;
}

/* both mechanisms' accelerations against MuJoCo's qacc at the same state */
static int case_agree(EvalCase *c, double agree[2]) {
  const int n = rr_model_ncoords(c->model[0]);
  agree[0] = agree[1] = NAN;
  for (int k = 0; k < 2; k++) {
    br_rhs_call(&c->rhs[k]);
    if (c->rhs[k].status != RR_OK) return -1;
  }
  if (!c->snake) return 0;
  bm_forward(c->snake);
  for (int k = 0; k < 2; k++) {
    ppr_accel(&c->rhs[k], c->acc);
    agree[k] = rel_diff(c->acc, bm_qacc(c->snake), n);
  }
  return 0;
}

static int case_time(const Opts *o, EvalCase *c, EvalRow *row) {
  /* the evaluations in turn, so the machine's noise falls on all alike */
  bu_Fn fn[4] = {br_rhs_call, br_rhs_call, bm_forward, bm_forward_engine};
  void *arg[4] = {&c->rhs[0], &c->rhs[1], c->snake, c->snake};
  if (bu_time_calls(c->snake ? 4 : 2, fn, arg, o->eval_reps, o->min_batch, row->cost) != 0)
    return -1;
  if (c->snake) bm_forward(c->snake); /* leave MuJoCo's state whole */
  /* the pieces of PPR's evaluation; the base pass must come first */
  br_Rhs *r = &c->rhs[1];
  bu_Fn pf[6] = {br_piece_gait,     br_piece_id,    br_piece_mass,
                 br_piece_cholesky, br_piece_solve, br_piece_tangent};
  void *pa[6] = {r, r, r, r, r, r};
  return bu_time_calls(6, pf, pa, o->eval_reps, o->min_batch, row->piece);
}

static int eval_size(const Opts *o, int N, const rr_Gait *g, EvalRow *row) {
  EvalCase c;
  memset(row, 0, sizeof *row);
  row->cost[2] = row->cost[3] = NAN;
  int ok = case_init(&c, N, g) == 0 && case_agree(&c, row->agree) == 0 &&
           case_time(o, &c, row) == 0;
  case_free(&c);
  return ok ? 0 : -1;
}

static void print_fit(const char *what, const double *cost) {
  double x[NSIZES];
  for (int i = 0; i < NSIZES; i++) x[i] = kSizes[i];
  double all = bu_powerlaw(x, cost, NSIZES, NULL);
  double small = bu_powerlaw(x, cost, 3, NULL);
  double large = bu_powerlaw(x + 3, cost + 3, 3, NULL);
  printf("- %s: cost ~ N^%.2f over N = 3..65 (N^%.2f over 3..9, N^%.2f over 17..65)\n", what,
         all, small, large);
}

static void part_eval(const Opts *o, Summary *sum) {
  rr_GaitParams gp = rr_default_gait_params();
  rr_Gait g = rr_gait_constant(&gp, rr_default_gait_phase0());
  EvalRow rows[NSIZES];
  printf("## 1. One forward-dynamics evaluation\n\n");
  printf("The right-hand side as CVODES calls it (serpenoid reference at t, then\n"
         "rr_forward_dynamics) against mj_forward on the same snake, whose mjcb_passive\n"
         "adds the same drive torques (reference at d->time) and viscous ground wrench.\n"
         "paper-8r's robot (l 0.1, m 0.1, J 0.1, K 1e4, c_t 0.1, c_n 1) with N links, one\n"
         "state (head (1, 0.5, 0.3), joint angles and rates drawn from a fixed seed).\n"
         "`agree`: largest difference of our accelerations, mapped to MuJoCo's PPR qacc,\n"
         "relative to the largest |qacc|. The last column is mj_forward with mjcb_passive\n"
         "switched off: MuJoCo's engine alone, without the drive and ground forces.\n\n");
  printf("| N | RPR (us) | PPR (us) | mj_forward (us) | RPR / MuJoCo | PPR / MuJoCo | agree RPR | "
         "agree PPR | mj_forward, no callback (us) |\n|---|---|---|---|---|---|---|---|---|\n");
  double cost[3][NSIZES];
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < NSIZES; i++) cost[k][i] = NAN;
  for (int i = 0; i < NSIZES; i++) {
    EvalRow *r = &rows[i];
    if (eval_size(o, kSizes[i], &g, r) != 0) {
      printf("| %d | failed |\n", kSizes[i]);
      continue;
    }
    printf("| %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.1e | %.1e | %.3f |\n", kSizes[i],
           1e6 * r->cost[0], 1e6 * r->cost[1], 1e6 * r->cost[2], r->cost[0] / r->cost[2],
           r->cost[1] / r->cost[2], r->agree[0], r->agree[1], 1e6 * r->cost[3]);
    fflush(stdout);
    for (int k = 0; k < 3; k++) cost[k][i] = r->cost[k];
    if (kSizes[i] == 9) {
      sum->eval_ratio[0] = r->cost[0] / r->cost[2];
      sum->eval_ratio[1] = r->cost[1] / r->cost[2];
    }
  }
  printf("\nGrowth with N (least-squares power law):\n\n");
  print_fit("rootless RPR", cost[0]);
  print_fit("rootless PPR", cost[1]);
  if (bm_available()) print_fit("mj_forward", cost[2]);
  printf("\nWhere PPR's evaluation goes (us; the pieces timed alone, so they need not add up\n"
         "exactly), and one column of the analytic Jacobian (a tangent of inverse dynamics\n"
         "and a solve with the factor of M):\n\n");
  printf("| N | gait reference, O(N) | kinematics + wrenches, O(N) | M, O(N^2) | "
         "Cholesky, O(N^3) | solve, O(N^2) | Jacobian column |\n|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < NSIZES; i++) {
    const double *p = rows[i].piece;
    printf("| %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", kSizes[i], 1e6 * p[0],
           1e6 * p[1], 1e6 * p[2], 1e6 * p[3], 1e6 * p[4], 1e6 * p[5]);
  }
  printf("\n");
}

/* --- 2. work-precision ----------------------------------------------------------- */

static const char *method_name(rr_Method m) { return m == RR_METHOD_ADAMS ? "Adams" : "BDF"; }

static void print_run_row(const char *what, double rtol, const br_Run *r, double err) {
  if (r->status != RR_OK) {
    printf("| %s | %.0e | failed: %s |\n", what, rtol, r->err);
    return;
  }
  printf("| %s | %.0e | %.1f | %ld | %ld | %ld | %ld | %.2e |\n", what, rtol, 1e3 * r->wall,
         r->stats.steps, r->stats.rhs_evals, r->stats.jac_evals, r->stats.tangent_evals, err);
}

#define RUN_TABLE_HEAD                                                                           \
  "| method | rtol | wall (ms) | steps | RHS evals | Jacobians | tangent columns | pose error "  \
  "|\n|---|---|---|---|---|---|---|---|\n"

/* A tight reference and a second one by other means, to show its accuracy. */
static int reference(const char *label, const rr_Problem *p, rr_Method main, rr_Method check,
                     double check_rtol, double ref[3]) {
  br_Run a, b;
  br_run(p, main, 1e-12, 1e-14, 1, &a);
  br_run(p, check, check_rtol, 1e-2 * check_rtol, 1, &b);
  if (a.status != RR_OK || b.status != RR_OK) {
    printf("%s reference failed: %s%s\n", label, a.err, b.err);
    return -1;
  }
  memcpy(ref, a.pose, sizeof a.pose);
  printf("%s reference: %s, rtol 1e-12, atol 1e-14: final pose (%.12f, %.12f, %.12f); %s at "
         "rtol %.0e differs from it by %.1e.\n\n",
         label, method_name(main), ref[0], ref[1], ref[2], method_name(check), check_rtol,
         bu_pose_error(b.pose, ref));
  return 0;
}

static void part_work_precision(const Opts *o, const rr_Problem *p, const double ref[3]) {
  printf("Pose error everywhere: max(|p - p_ref| (m), |phi - phi_ref| (rad)) of the final head\n"
         "pose. atol = rtol / 100. One advance to the duration (no output sampling).\n\n");
  printf("## 2. paper-8r work-precision (%g s simulated)\n\n", p->sim.duration);
  printf(RUN_TABLE_HEAD);
  const double rtols[3] = {1e-6, 1e-8, 1e-10};
  const rr_Method methods[2] = {RR_METHOD_BDF, RR_METHOD_ADAMS};
  for (int mi = 0; mi < 2; mi++)
    for (int i = 0; i < 3; i++) {
      br_Run r;
      br_run(p, methods[mi], rtols[i], 1e-2 * rtols[i], o->reps, &r);
      print_run_row(method_name(methods[mi]), rtols[i], &r, bu_pose_error(r.pose, ref));
      fflush(stdout);
    }
  printf("\n");
}

/* --- 3. equal accuracy ------------------------------------------------------------- */

/* The loosest rtol on a half-decade ladder (1e-5 .. 1e-12) whose run and
 * the next tighter one both reach tol. Returns 0, or -1 when none does. */
static int rootless_at_tol(const Opts *o, const rr_Problem *p, rr_Method method,
                           const double ref[3], double *rtol_out) {
  int prev_ok = 0;
  double prev = 0;
  for (int k = 10; k <= 24; k++) {
    double rtol = pow(10.0, -0.5 * k);
    br_Run r;
    br_run(p, method, rtol, 1e-2 * rtol, 1, &r);
    int ok = r.status == RR_OK && bu_pose_error(r.pose, ref) <= o->tol;
    if (ok && prev_ok) {
      *rtol_out = prev;
      return 0;
    }
    prev_ok = ok;
    prev = rtol;
  }
  return -1;
}

/* MuJoCo's side of a problem: its robot in PPR coordinates (MuJoCo's) and
 * the initial state mapped to them */
typedef struct Rk4Case {
  rr_Model *model;
  rr_Gait gait;
  bm_Snake *snake;
  double *q0, *v0; /* (N+2) each */
  double T;
} Rk4Case;

static void rk4_case_free(Rk4Case *c) {
  bm_destroy(c->snake);
  free(c->q0);
  rr_model_destroy(c->model);
}

static int rk4_case_init(Rk4Case *c, const rr_Problem *p) {
  memset(c, 0, sizeof *c);
  if (!bm_available()) return -1;
  rr_ModelDef def = p->model;
  def.nominal = RR_NOMINAL_PPR;
  const int n = p->links + 2;
  char err[1024] = "";
  c->model = rr_model_create(&def, err, sizeof err);
  c->q0 = malloc((size_t)(2 * n) * sizeof(double));
  c->T = p->sim.duration;
  if (!c->model || !c->q0 || rr_problem_gait(p, &c->gait) != RR_OK) return -1;
  c->v0 = c->q0 + n;
  if (br_initial_ppr(p, c->q0, c->v0) != RR_OK) return -1;
  c->snake = bm_create(c->model, &c->gait, err, sizeof err);
  if (!c->snake) fprintf(stderr, "bench: %s\n", err);
  return c->snake ? 0 : -1;
}

/* error of an RK4 run with nsteps (+inf when it went unstable); its wall
 * time in *wall if not NULL */
static double rk4_error(Rk4Case *c, long nsteps, const double ref[3], double *wall) {
  double pose[3], t0 = bu_now();
  int st = bm_rk4_run(c->snake, c->q0, c->v0, c->T, nsteps, pose);
  if (wall) *wall = bu_now() - t0;
  return st == 0 ? bu_pose_error(pose, ref) : INFINITY;
}

/* The largest fixed step reaching tol: double the step count from h = 10 ms
 * until a count and twice it both pass, then bisect the count to 1%.
 * Returns the count, or -1. */
static long rk4_at_tol(const Opts *o, Rk4Case *c, const double ref[3]) {
  long lo = 0, hi = (long)ceil(c->T / 1e-2);
  for (;;) {
    if (hi > 400000000L) return -1;
    if (rk4_error(c, hi, ref, NULL) <= o->tol && rk4_error(c, 2 * hi, ref, NULL) <= o->tol)
      break;
    lo = hi;
    hi *= 2;
  }
  while (hi - lo > 1 && hi - lo > hi / 100) {
    long mid = lo + (hi - lo) / 2;
    if (rk4_error(c, mid, ref, NULL) <= o->tol)
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

/* one equal-accuracy contestant: a rootless method at its rtol, or RK4 */
typedef struct Contestant {
  int found;
  double rtol;   /* rootless */
  long nsteps;   /* RK4 */
  double err, *walls;
  br_Run run;    /* rootless: the last timed run */
} Contestant;

/* the contestants' runs in turn, reps times, so that the machine's noise
 * falls on all alike */
static void time_in_turn(const Opts *o, const rr_Problem *p, const double ref[3],
                         const rr_Method *methods, Contestant *ct, Rk4Case *rk) {
  for (int r = 0; r < o->reps; r++) {
    for (int mi = 0; mi < 2; mi++) {
      if (!ct[mi].found) continue;
      br_run(p, methods[mi], ct[mi].rtol, 1e-2 * ct[mi].rtol, 1, &ct[mi].run);
      ct[mi].walls[r] = ct[mi].run.wall;
      ct[mi].err = bu_pose_error(ct[mi].run.pose, ref);
    }
    if (ct[2].found) ct[2].err = rk4_error(rk, ct[2].nsteps, ref, &ct[2].walls[r]);
  }
}

static void print_contestants(const Opts *o, const rr_Method *methods, Contestant *ct,
                              double T, double *ratio) {
  printf("| integrator | setting | pose error | steps | RHS evals (MuJoCo: mj_forward calls) | "
         "wall (ms) | / RK4 |\n|---|---|---|---|---|---|---|\n");
  double wall[3], best = INFINITY;
  for (int k = 0; k < 3; k++) wall[k] = ct[k].found ? bu_median(ct[k].walls, o->reps) : NAN;
  for (int mi = 0; mi < 2; mi++) {
    if (!ct[mi].found) {
      printf("| rootless %s | no rtol down to 1e-12 reached %.0e |\n", method_name(methods[mi]),
             o->tol);
      continue;
    }
    const rr_SimStats *st = &ct[mi].run.stats;
    best = fmin(best, wall[mi]);
    printf("| rootless %s | rtol %.1e | %.2e | %ld | %ld | %.1f | %.4f |\n",
           method_name(methods[mi]), ct[mi].rtol, ct[mi].err, st->steps, st->rhs_evals,
           1e3 * wall[mi], wall[mi] / wall[2]);
  }
  if (ct[2].found)
    printf("| MuJoCo RK4 | h %.3e s | %.2e | %ld | %ld | %.1f | 1 |\n", T / (double)ct[2].nsteps,
           ct[2].err, ct[2].nsteps, 4 * ct[2].nsteps, 1e3 * wall[2]);
  else
    printf("| MuJoCo RK4 | not run (%s) |\n", bm_available() ? "no step reached tol" : bm_version());
  *ratio = best / wall[2];
  printf("\n");
}

static void equal_accuracy(const Opts *o, const char *label, const rr_Problem *p,
                           const double ref[3], double *ratio) {
  const rr_Method methods[2] = {RR_METHOD_BDF, RR_METHOD_ADAMS};
  Contestant ct[3];
  memset(ct, 0, sizeof ct);
  double *walls = calloc((size_t)(3 * o->reps), sizeof(double));
  if (!walls) return;
  for (int k = 0; k < 3; k++) ct[k].walls = walls + k * o->reps;
  for (int mi = 0; mi < 2; mi++)
    ct[mi].found = rootless_at_tol(o, p, methods[mi], ref, &ct[mi].rtol) == 0;
  Rk4Case rk;
  if (rk4_case_init(&rk, p) == 0) {
    ct[2].nsteps = rk4_at_tol(o, &rk, ref);
    ct[2].found = ct[2].nsteps > 0;
  }
  time_in_turn(o, p, ref, methods, ct, &rk);
  rk4_case_free(&rk);
  printf("### %s\n\n", label);
  print_contestants(o, methods, ct, p->sim.duration, ratio);
  free(walls);
}

/* paper-8r with uniform-rod inertia, K = 1e3 and D = 2: stiff */
static rr_Problem *load_stiff(const Opts *o) {
  char inertia[64];
  snprintf(inertia, sizeof inertia, "robot.inertia=%.17g", 0.1 * 0.1 * 0.1 / 12.0);
  const char *ov[] = {inertia, "drive.stiffness=1000", "drive.damping=2",
                      "simulation.method=bdf", "name=stiff-8r"};
  rr_Problem *p = NULL;
  rr_ProblemError e;
  if (rr_problem_load(o->problem, ov, 5, &p, &e) != RR_OK) {
    fprintf(stderr, "bench: %s\n", e.message);
    return NULL;
  }
  return p;
}

static void part_equal_accuracy(const Opts *o, const rr_Problem *p, const double ref[3],
                                Summary *sum) {
  printf("## 3. Whole runs at equal final-pose accuracy (%.0e)\n\n", o->tol);
  printf("rootless: the loosest rtol on a half-decade ladder (1e-5 .. 1e-12) that reaches the\n"
         "accuracy, with the next tighter one reaching it too. MuJoCo: the largest fixed RK4\n"
         "step (mj_step, 4 mj_forward per step) reaching it, found by doubling the step count\n"
         "from h = 10 ms until a count and twice it pass, then bisecting the count to 1%%.\n"
         "Both against the same rootless reference. The timed runs of the three contestants\n"
         "are taken in turn, %d rounds, medians; times exclude model creation.\n\n",
         o->reps);
  equal_accuracy(o, "paper-8r", p, ref, &sum->run_ratio[0]);
  rr_Problem *ps = load_stiff(o);
  double sref[3];
  if (ps && reference("stiff-8r (paper-8r with J = m l^2/12, K = 1e3, D = 2)", ps,
                      RR_METHOD_BDF, RR_METHOD_BDF, 1e-11, sref) == 0)
    equal_accuracy(o, "stiff-8r", ps, sref, &sum->run_ratio[1]);
  rr_problem_free(ps);
}

/* --- summary and main ------------------------------------------------------------------ */

static void aim_row(const char *what, double ratio, double aim) {
  if (isnan(ratio))
    printf("| %s | not measured | %.2f | - |\n", what, aim);
  else
    printf("| %s | %.3f | %.2f | %s |\n", what, ratio, aim, ratio <= aim ? "met" : "missed");
}

static void print_summary(const Opts *o, const Summary *s) {
  printf("## Against the aims of issue 2\n\n| ratio | measured | aim | |\n|---|---|---|---|\n");
  if (o->parts & 1) {
    aim_row("one evaluation, N = 9, RPR / mj_forward", s->eval_ratio[0], 0.25);
    aim_row("one evaluation, N = 9, PPR / mj_forward", s->eval_ratio[1], 0.25);
  }
  if (o->parts & 4) {
    aim_row("paper-8r whole run / MuJoCo RK4, equal accuracy", s->run_ratio[0], 0.35);
    aim_row("stiff-8r whole run / MuJoCo RK4, equal accuracy", s->run_ratio[1], 0.02);
  }
}

static void usage(void) {
  fprintf(stderr,
          "usage: bench_dynamics [--reps N] [--eval-reps N] [--batch-ms MS] [--tol T]\n"
          "                      [--parts 123] [--problem FILE.yaml]\n");
}

static int parse(int argc, char **argv, Opts *o) {
  o->reps = 5;
  o->eval_reps = 11;
  o->min_batch = 0.02;
  o->tol = 1e-6;
  o->parts = 7;
  o->problem = ROOTLESS_SOURCE_DIR "/problems/paper-8r.yaml";
  for (int i = 1; i < argc; i += 2) { /* --option VALUE pairs */
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!v) return -1;
    if (!strcmp(a, "--reps")) o->reps = atoi(v);
    else if (!strcmp(a, "--eval-reps")) o->eval_reps = atoi(v);
    else if (!strcmp(a, "--batch-ms")) o->min_batch = 1e-3 * atof(v);
    else if (!strcmp(a, "--tol")) o->tol = atof(v);
    else if (!strcmp(a, "--problem")) o->problem = v;
    else if (!strcmp(a, "--parts")) {
      o->parts = 0;
      for (const char *c = v; *c; c++)
        if (*c >= '1' && *c <= '3') o->parts |= 1 << (*c - '1');
    } else
      return -1;
  }
  return o->reps >= 1 && o->eval_reps >= 1 && o->min_batch > 0 && o->tol > 0 ? 0 : -1;
}

int main(int argc, char **argv) {
  Opts o;
  if (parse(argc, argv, &o) != 0) {
    usage();
    return 2;
  }
  Summary sum = {{NAN, NAN}, {NAN, NAN}};
  print_header(&o);
  if (o.parts & 1) part_eval(&o, &sum);
  if (o.parts & 6) {
    rr_Problem *p = NULL;
    rr_ProblemError e;
    if (rr_problem_load(o.problem, NULL, 0, &p, &e) != RR_OK) {
      fprintf(stderr, "bench: %s\n", e.message);
      return 2;
    }
    double ref[3];
    if (reference("paper-8r", p, RR_METHOD_ADAMS, RR_METHOD_BDF, 1e-12, ref) == 0) {
      if (o.parts & 2) part_work_precision(&o, p, ref);
      if (o.parts & 4) part_equal_accuracy(&o, p, ref, &sum);
    }
    rr_problem_free(p);
  }
  print_summary(&o, &sum);
  return 0;
}
