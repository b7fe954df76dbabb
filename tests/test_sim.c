/* test_sim.c: the integrated model checked as physics: two nominal
 * mechanisms give one motion, a free-floating robot conserves momentum,
 * kinetic energy balances the work done, the compliant drive converges to
 * the prescribed one, and forward sensitivities match differences of
 * trajectories. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "rootless/dynamics.h"
#include "rootless/sim.h"

typedef struct Setup {
  int N;
  rr_NominalType nom;
  rr_FrictionModel fric;
  rr_DriveType drive;
  double K, D, J;
  rr_Method method;
  rr_LinearSolver ls;
  double rtol, atol;
  double eps; /* Coulomb smoothing speed (m/s) */
} Setup;

static Setup paper(void) {
  Setup s = {9, RR_NOMINAL_RPR, RR_FRICTION_VISCOUS, RR_DRIVE_COMPLIANT, 1e4, 0.0, 0.1,
             RR_METHOD_BDF, RR_LINSOL_STRUCTURED, 1e-10, 1e-12, 1e-3};
  return s;
}

typedef struct Run {
  rr_Model *m;
  rr_Sim *sim;
  rr_GaitParams gp;
  rr_Gait g;
  double y[2 * 70];
  int nx;
} Run;

static void run_open(Run *r, const Setup *s, const double head[3], rr_NominalRates rates) {
  double l[64], ms[64], J[64], K[64], D[64];
  for (int i = 0; i < s->N; i++) {
    l[i] = 0.1;
    ms[i] = 0.1;
    J[i] = s->J;
  }
  for (int j = 0; j < s->N - 1; j++) {
    K[j] = s->K;
    D[j] = s->D;
  }
  rr_ModelDef def = rr_default_model_def();
  def.nlinks = s->N;
  def.length = l;
  def.mass = ms;
  def.inertia = J;
  def.stiffness = K;
  def.damping = D;
  def.nominal = s->nom;
  def.friction.model = s->fric;
  def.friction.eps = s->eps;
  def.drive = s->drive;
  char err[512];
  r->m = rr_model_create(&def, err, sizeof err);
  if (!r->m) fail_msg("model: %s", err);
  rr_SimOptions o = rr_default_sim_options();
  o.method = s->method;
  o.linear_solver = s->ls;
  o.rtol = s->rtol;
  o.atol = s->atol;
  o.max_steps = 1000000;
  r->sim = rr_sim_create(r->m, &o, err, sizeof err);
  if (!r->sim) fail_msg("sim: %s", err);
  r->gp = rr_default_gait_params();
  r->g = rr_gait_constant(&r->gp, rr_default_gait_phase0());
  r->nx = rr_model_nstates(r->m);
  if (rr_initial_state(r->m, &r->g, 0, head, rates, r->y, err, sizeof err) != RR_OK)
    fail_msg("initial: %s", err);
}

static void run_reset(Run *r) {
  if (rr_sim_reset(r->sim, 0, r->y, &r->g) != RR_OK) fail_msg("reset: %s", rr_sim_error(r->sim));
}

static void run_to(Run *r, double t) {
  if (rr_sim_advance(r->sim, t, r->y) != RR_OK) fail_msg("advance: %s", rr_sim_error(r->sim));
}

static void run_close(Run *r) {
  rr_sim_destroy(r->sim);
  rr_model_destroy(r->m);
}

/* head pose and joint angles of a state, whatever the drive and mechanism */
static void physical(const Run *r, double t, double *out) {
  int nj = rr_model_njoints(r->m);
  double th[70];
  memcpy(th, r->y, 3 * sizeof(double));
  if (rr_model_drive(r->m) == RR_DRIVE_COMPLIANT)
    memcpy(th + 3, r->y + 3, (size_t)nj * sizeof(double));
  else
    rr_gait_reference(&r->g, t, nj, th + 3, NULL, NULL);
  rr_head_pose(r->m, th, out);
  memcpy(out + 3, th + 3, (size_t)nj * sizeof(double));
}

static const double head0[3] = {1.0, 0.5, 0.0};

static void test_rpr_equals_ppr(void **state) {
  (void)state;
  Setup a = paper(), b = paper();
  b.nom = RR_NOMINAL_PPR;
  Run ra, rb;
  run_open(&ra, &a, head0, RR_RATES_ZERO);
  run_open(&rb, &b, head0, RR_RATES_ZERO);
  run_reset(&ra);
  run_reset(&rb);
  double worst = 0;
  for (int k = 1; k <= 20; k++) {
    double t = 0.1 * k, pa[70], pb[70];
    run_to(&ra, t);
    run_to(&rb, t);
    physical(&ra, t, pa);
    physical(&rb, t, pb);
    for (int i = 0; i < 3 + 8; i++) worst = fmax(worst, fabs(pa[i] - pb[i]));
  }
  /* about (steps x rtol): thousands of steps at 1e-10 */
  assert_true(worst < 1e-6);
  assert_true(worst > 0); /* two genuinely different integrations */
  run_close(&ra);
  run_close(&rb);
}

static void test_structured_equals_dense(void **state) {
  (void)state;
  Setup a = paper(), b = paper();
  b.ls = RR_LINSOL_DENSE;
  Run ra, rb;
  run_open(&ra, &a, head0, RR_RATES_ZERO);
  run_open(&rb, &b, head0, RR_RATES_ZERO);
  run_reset(&ra);
  run_reset(&rb);
  run_to(&ra, 1.0);
  run_to(&rb, 1.0);
  double pa[70], pb[70];
  physical(&ra, 1.0, pa);
  physical(&rb, 1.0, pb);
  for (int i = 0; i < 11; i++) assert_true(fabs(pa[i] - pb[i]) < 1e-7);
  run_close(&ra);
  run_close(&rb);
}

/* friction none, zero momentum: the centre of mass stays put and the
 * angular momentum stays zero, whatever the joints do */
static void test_free_floating_conservation(void **state) {
  (void)state;
  const int Ns[] = {3, 5, 9, 16};
  for (int c = 0; c < 4; c++) {
    Setup s = paper();
    s.N = Ns[c];
    s.fric = RR_FRICTION_NONE;
    s.nom = c % 2 ? RR_NOMINAL_RPR : RR_NOMINAL_PPR;
    s.J = 1e-3;
    s.D = 0.5;
    s.rtol = 1e-12;
    s.atol = 1e-14;
    Run r;
    run_open(&r, &s, head0, RR_RATES_MOMENTUM_FREE);
    rr_Data *d = rr_data_create(r.m);
    int n = rr_model_ncoords(r.m);
    double P[3], com0[2], com[2], P0[3];
    assert_int_equal(rr_momentum(r.m, d, r.y, r.y + n, P0, com0), RR_OK);
    /* the initial state is momentum-free to round-off */
    for (int i = 0; i < 3; i++) assert_true(fabs(P0[i]) < 1e-15);
    run_reset(&r);
    double drift = 0, Lmax = 0, pmax = 0, moved = 0;
    for (int k = 1; k <= 20; k++) {
      run_to(&r, 0.1 * k);
      assert_int_equal(rr_momentum(r.m, d, r.y, r.y + n, P, com), RR_OK);
      drift = fmax(drift, hypot(com[0] - com0[0], com[1] - com0[1]));
      pmax = fmax(pmax, hypot(P[0], P[1]));
      Lmax = fmax(Lmax, fabs(P[2]));
      double pose[3];
      rr_head_pose(r.m, r.y, pose);
      moved = fmax(moved, hypot(pose[0] - head0[0], pose[1] - head0[1]));
    }
    /* the head moves by centimetres while the centre of mass stays within
     * integrator error (rtol 1e-12 over thousands of steps) */
    assert_true(moved > 1e-3);
    if (!(drift < 1e-9 && pmax < 1e-9 && Lmax < 1e-9))
      fail_msg("N = %d: drift %.3g m, |p| %.3g, |L| %.3g", s.N, drift, pmax, Lmax);
    rr_data_destroy(d);
    run_close(&r);
  }
}

/* kinetic energy change = work of the drive + work of the ground */
static void test_energy_balance(void **state) {
  (void)state;
  const rr_FrictionModel frics[] = {RR_FRICTION_VISCOUS, RR_FRICTION_COULOMB};
  for (int c = 0; c < 2; c++) {
    Setup s = paper();
    s.fric = frics[c];
    s.D = 0.2;
    s.J = 1e-3;
    Run r;
    run_open(&r, &s, head0, RR_RATES_ZERO);
    rr_sim_set_quadrature_errcon(r.sim, 1);
    rr_Data *d = rr_data_create(r.m);
    int n = rr_model_ncoords(r.m);
    double ke0, ke1, q[RR_NQUAD];
    assert_int_equal(rr_kinetic_energy(r.m, d, r.y, r.y + n, &ke0), RR_OK);
    run_reset(&r);
    run_to(&r, 2.0);
    assert_int_equal(rr_kinetic_energy(r.m, d, r.y, r.y + n, &ke1), RR_OK);
    assert_int_equal(rr_sim_quadratures(r.sim, q, NULL), RR_OK);
    double lhs = ke1 - ke0, rhs = q[RR_QUAD_DRIVE_WORK] + q[RR_QUAD_FRICTION_WORK];
    double scale = fabs(q[RR_QUAD_DRIVE_WORK]) + fabs(q[RR_QUAD_FRICTION_WORK]);
    assert_true(q[RR_QUAD_FRICTION_WORK] < 0);
    assert_true(scale > 1e-3);
    if (!(fabs(lhs - rhs) < 1e-7 * scale))
      fail_msg("friction %d: dKE %.10g, work %.10g (scale %.3g)", c, lhs, rhs, scale);
    rr_data_destroy(d);
    run_close(&r);
  }
}

/* as K grows the compliant drive's motion converges to the prescribed one */
static void test_compliant_converges_to_prescribed(void **state) {
  (void)state;
  Setup p = paper();
  p.drive = RR_DRIVE_PRESCRIBED;
  p.J = 1e-3;
  Run rp;
  run_open(&rp, &p, head0, RR_RATES_ZERO);
  run_reset(&rp);
  run_to(&rp, 2.0);
  double ref[70];
  physical(&rp, 2.0, ref);
  run_close(&rp);
  const double Ks[] = {1e2, 1e3, 1e4, 1e5, 1e6};
  double errs[5];
  for (int c = 0; c < 5; c++) {
    Setup s = paper();
    s.J = 1e-3;
    s.K = Ks[c];
    s.D = 2.0 * sqrt(Ks[c] * 1e-3); /* critically damped joint modes */
    Run r;
    run_open(&r, &s, head0, RR_RATES_ZERO);
    run_reset(&r);
    run_to(&r, 2.0);
    double x[70];
    physical(&r, 2.0, x);
    errs[c] = hypot(x[0] - ref[0], x[1] - ref[1]) + fabs(x[2] - ref[2]);
    run_close(&r);
  }
  printf("    compliant vs prescribed after 2 s: K 1e2 %.3e  1e3 %.3e  1e4 %.3e  1e5 %.3e  1e6 %.3e\n",
         errs[0], errs[1], errs[2], errs[3], errs[4]);
  for (int c = 1; c < 5; c++) assert_true(errs[c] < 0.5 * errs[c - 1]);
  assert_true(errs[4] < 1e-4);
}

/* CVODES sensitivities against central differences of whole trajectories:
 * directions in the initial state and in the gait parameters */
static void check_sensitivities(const Setup *s) {
  Run r;
  run_open(&r, s, head0, RR_RATES_ZERO);
  const int nx = r.nx, np = RR_GAIT_NPARAMS;
  double y0[140];
  memcpy(y0, r.y, sizeof(double) * (size_t)nx);
  /* directions: a nominal coordinate (a rigid motion: the quadratures do not
   * change), the first joint, the last rate, and every gait parameter */
  const int state_dirs[3] = {0, 3, nx - 1};
  const int ns = 3 + np;
  double *S0 = calloc((size_t)(ns * nx), sizeof(double)), *dp = calloc((size_t)(ns * np), sizeof(double));
  double *S = calloc((size_t)(ns * nx), sizeof(double)), dq[8 * RR_NQUAD], q[RR_NQUAD];
  for (int i = 0; i < 3; i++) S0[i * nx + state_dirs[i]] = 1.0;
  for (int k = 0; k < np; k++) dp[(3 + k) * np + k] = 1.0;
  assert_int_equal(rr_sim_set_sensitivities(r.sim, ns, S0, dp, np, 1), RR_OK);
  rr_sim_set_quadrature_errcon(r.sim, 1);
  /* a smoothing wide against the power changes of the differences (K h q_dot),
   * so that they see the derivative and not the kink of max(P, 0) */
  assert_int_equal(rr_sim_set_energy_smoothing(r.sim, 1.0), RR_OK);
  run_reset(&r);
  const double T = 0.5;
  run_to(&r, T);
  assert_int_equal(rr_sim_get_sensitivities(r.sim, S), RR_OK);
  assert_int_equal(rr_sim_quadratures(r.sim, q, dq), RR_OK);
  assert_int_equal(rr_sim_set_sensitivities(r.sim, 0, NULL, NULL, 0, 0), RR_OK);
  /* the differenced runs are integrated 10 times tighter, so that their
   * error over 2h stays below the tolerance of the comparison */
  assert_int_equal(rr_sim_set_tolerances(r.sim, 0.1 * s->rtol, 0.1 * s->atol), RR_OK);
  for (int i = 0; i < ns; i++) {
    double yp[140], ym[140], qp[RR_NQUAD], qm[RR_NQUAD];
    /* small: the effort is far from quadratic in the phase lag (at h = 1e-5
     * the difference quotient is off by 2e-4 of itself) */
    const double h = 1e-6;
    for (int sign = 0; sign < 2; sign++) {
      double e = sign ? -h : h;
      rr_GaitParams gp = rr_default_gait_params();
      double *pv = (double *)&gp;
      memcpy(r.y, y0, sizeof(double) * (size_t)nx);
      if (i < 3) r.y[state_dirs[i]] += e;
      else pv[i - 3] += e;
      if (i >= 3 && s->drive == RR_DRIVE_PRESCRIBED) { /* nothing else depends on p */ }
      r.gp = gp;
      run_reset(&r);
      run_to(&r, T);
      memcpy(sign ? ym : yp, r.y, sizeof(double) * (size_t)nx);
      rr_sim_quadratures(r.sim, sign ? qm : qp, NULL);
    }
    r.gp = rr_default_gait_params();
    /* relative to the largest sensitivity, or to 0.01 for directions that
     * barely move the state (below that the differences' noise, about
     * steps x rtol / 2h, dominates) */
    double worst = 0, scale = 1e-2;
    for (int k = 0; k < nx; k++) scale = fmax(scale, fabs(S[i * nx + k]));
    for (int k = 0; k < nx; k++) {
      double fd = (yp[k] - ym[k]) / (2 * h);
      worst = fmax(worst, fabs(fd - S[i * nx + k]));
    }
    if (getenv("RR_VERBOSE")) printf("    dir %d: worst %.3g scale %.3g\n", i, worst, scale);
    if (!(worst < 1e-4 * scale))
      fail_msg("direction %d: sensitivity differs from differences by %.3g (scale %.3g)", i, worst, scale);
    for (int k = 0; k < RR_NQUAD; k++) {
      /* differences of two integrations carry their error over 2h: allow
       * 1e-5 of the quadrature itself besides 1e-4 of the derivative */
      double fd = (qp[k] - qm[k]) / (2 * h), an = dq[i * RR_NQUAD + k];
      if (!(fabs(fd - an) < 1e-4 * fabs(fd) + 1e-5 * fabs(q[k]) + 1e-12))
        fail_msg("drive %d nominal %d friction %d, direction %d quadrature %d (= %.6g): "
                 "%.8g vs differences %.8g", s->drive, s->nom, s->fric, i, k, q[k], an, fd);
    }
  }
  free(S0);
  free(dp);
  free(S);
  run_close(&r);
}

static void test_sensitivities(void **state) {
  (void)state;
  Setup s = paper();
  s.N = 5;
  s.J = 1e-3;
  s.K = 1e3;
  s.D = 0.5;
  s.rtol = 1e-12; /* both sides of the comparison carry ~(steps x rtol) */
  s.atol = 1e-14;
  check_sensitivities(&s);
  s.nom = RR_NOMINAL_PPR;
  s.fric = RR_FRICTION_COULOMB;
  /* with eps = 1e-3 m/s the motion is so nonlinear in the parameters that
   * differences need h < 1e-7 to converge; a wider tanh keeps them honest */
  s.eps = 0.05;
  check_sensitivities(&s);
  s.drive = RR_DRIVE_PRESCRIBED;
  check_sensitivities(&s);
  s.nom = RR_NOMINAL_RPR;
  s.fric = RR_FRICTION_VISCOUS;
  check_sensitivities(&s);
}

/* Quadratures off (rr_sim_set_quadratures): the state and its sensitivities
 * are bit for bit those of a run with them, the run spends no tangent
 * directions on their sensitivities (one per direction at the start and after
 * every step), asking for
 * them fails, and turned on again they start afresh. */
static void test_quadratures_off(void **state) {
  (void)state;
  Setup s = paper();
  s.N = 5;
  s.D = 2.0;
  s.rtol = 1e-8;
  s.atol = 1e-10;
  Run r;
  run_open(&r, &s, head0, RR_RATES_ZERO);
  const int nx = r.nx, np = RR_GAIT_NPARAMS, ns = np;
  double y0[140], S0[4 * 140] = {0}, dp[16] = {0}, y[2][140], S[2][4 * 140], q[2][RR_NQUAD];
  double dq[4 * RR_NQUAD];
  memcpy(y0, r.y, sizeof(double) * (size_t)nx);
  for (int k = 0; k < np; k++) dp[k * np + k] = 1.0;
  assert_int_equal(rr_sim_set_sensitivities(r.sim, ns, S0, dp, np, 0), RR_OK);
  rr_SimStats st[2];
  for (int off = 0; off < 2; off++) {
    rr_sim_set_quadratures(r.sim, !off);
    memcpy(r.y, y0, sizeof(double) * (size_t)nx);
    run_reset(&r);
    run_to(&r, 1.0);
    memcpy(y[off], r.y, sizeof(double) * (size_t)nx);
    assert_int_equal(rr_sim_get_sensitivities(r.sim, S[off]), RR_OK);
    rr_sim_stats(r.sim, &st[off]);
  }
  assert_memory_equal(y[0], y[1], sizeof(double) * (size_t)nx);
  assert_memory_equal(S[0], S[1], sizeof(double) * (size_t)(ns * nx));
  assert_int_equal(st[0].steps, st[1].steps);
  assert_int_equal(st[0].tangent_evals - st[1].tangent_evals, ns * (st[0].steps + 1));
  assert_int_equal(rr_sim_quadratures(r.sim, q[0], dq), RR_ERR_INPUT);
  assert_non_null(strstr(rr_sim_error(r.sim), "quadratures are off"));
  /* on again: the same quadratures as a first run with them */
  for (int k = 0; k < 2; k++) {
    rr_sim_set_quadratures(r.sim, 1);
    memcpy(r.y, y0, sizeof(double) * (size_t)nx);
    run_reset(&r);
    run_to(&r, 1.0);
    assert_int_equal(rr_sim_quadratures(r.sim, q[k], dq), RR_OK);
    assert_true(q[k][RR_QUAD_EFFORT] > 0);
  }
  assert_memory_equal(q[0], q[1], sizeof q[0]);
  run_close(&r);
}

static void test_singularity_mid_run(void **state) {
  (void)state;
  Setup s = paper();
  Run r;
  /* the paper's gait drives the robot backwards along -x: the head tip
   * passes within a centimetre of a base point 3 cm behind it */
  const double h[3] = {0.03, 0.0, 0.0};
  double l[9], ms[9], J[9], K[8], D[8];
  for (int i = 0; i < 9; i++) l[i] = ms[i] = J[i] = 0.1;
  for (int j = 0; j < 8; j++) {
    K[j] = 1e4;
    D[j] = 0;
  }
  rr_ModelDef def = rr_default_model_def();
  def.length = l;
  def.mass = ms;
  def.inertia = J;
  def.stiffness = K;
  def.damping = D;
  def.singular_distance = 0.01;
  char err[512];
  r.m = rr_model_create(&def, err, sizeof err);
  rr_SimOptions o = rr_default_sim_options();
  o.method = RR_METHOD_ADAMS;
  r.sim = rr_sim_create(r.m, &o, err, sizeof err);
  r.gp = rr_default_gait_params();
  r.g = rr_gait_constant(&r.gp, rr_default_gait_phase0());
  assert_int_equal(rr_initial_state(r.m, &r.g, 0, h, RR_RATES_ZERO, r.y, err, sizeof err), RR_OK);
  run_reset(&r);
  rr_Status st = rr_sim_advance(r.sim, 10.0, r.y);
  assert_int_equal(st, RR_ERR_SINGULAR);
  const char *msg = rr_sim_error(r.sim);
  assert_non_null(strstr(msg, "singular"));
  assert_non_null(strstr(msg, "stopped at t ="));
  assert_non_null(strstr(msg, "CV_RHSFUNC_FAIL"));
  (void)s;
  run_close(&r);
}

static void test_integrator_failure_message(void **state) {
  (void)state;
  Setup s = paper();
  Run r;
  run_open(&r, &s, head0, RR_RATES_ZERO);
  rr_sim_destroy(r.sim);
  rr_SimOptions o = rr_default_sim_options();
  o.max_steps = 50;
  char err[256];
  r.sim = rr_sim_create(r.m, &o, err, sizeof err);
  run_reset(&r);
  double before[140];
  memcpy(before, r.y, sizeof before);
  rr_Status st = rr_sim_advance(r.sim, 5.0, r.y);
  assert_int_equal(st, RR_ERR_INTEGRATOR);
  assert_non_null(strstr(rr_sim_error(r.sim), "CV_TOO_MUCH_WORK"));
  assert_non_null(strstr(rr_sim_error(r.sim), "stopped at t ="));
  /* the caller's state is left untouched on failure */
  assert_memory_equal(before, r.y, sizeof(double) * (size_t)r.nx);
  run_close(&r);
}

/* The error buffers of model, options, integrator and initial state, as
 * rr_plan's: size_t errlen (checked at compile time), err may be NULL, and a
 * message is cut to errlen bytes. */
#define TAKES(f, type) _Static_assert(_Generic(&(f), type: 1, default: 0), #f ": " #type)
TAKES(rr_model_create, rr_Model *(*)(const rr_ModelDef *, char *, size_t));
TAKES(rr_sim_options_check, rr_Status (*)(const rr_SimOptions *, char *, size_t));
TAKES(rr_sim_create, rr_Sim *(*)(const rr_Model *, const rr_SimOptions *, char *, size_t));
TAKES(rr_initial_state, rr_Status (*)(const rr_Model *, const rr_Gait *, double, const double *,
                                      rr_NominalRates, double *, char *, size_t));
static void test_error_buffers(void **state) {
  (void)state;
  rr_ModelDef def = rr_default_model_def();
  def.nlinks = 1;
  char err[8];
  assert_null(rr_model_create(&def, NULL, 0));
  assert_null(rr_model_create(&def, NULL, sizeof err));
  memset(err, 'x', sizeof err);
  assert_null(rr_model_create(&def, err, 6));
  assert_string_equal(err, "nlink"); /* "nlinks: need at least 2 links", cut to 6 bytes */
  assert_int_equal(err[6], 'x');
  def = rr_default_model_def();
  rr_Model *m = rr_model_create(&def, NULL, 0);
  assert_non_null(m);
  rr_SimOptions o = rr_default_sim_options();
  o.rtol = 1.0;
  assert_int_equal(rr_sim_options_check(&o, NULL, 0), RR_ERR_INPUT);
  assert_null(rr_sim_create(m, &o, NULL, 0));
  memset(err, 'x', sizeof err);
  assert_null(rr_sim_create(m, &o, err, 5));
  assert_string_equal(err, "simu"); /* "simulation.rtol: ..." */
  assert_int_equal(err[5], 'x');
  assert_null(rr_sim_create(NULL, &o, NULL, 0));
  o = rr_default_sim_options();
  rr_Sim *sim = rr_sim_create(m, &o, NULL, 0);
  assert_non_null(sim);
  rr_sim_destroy(sim);
  rr_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rpr_equals_ppr),
      cmocka_unit_test(test_structured_equals_dense),
      cmocka_unit_test(test_free_floating_conservation),
      cmocka_unit_test(test_energy_balance),
      cmocka_unit_test(test_compliant_converges_to_prescribed),
      cmocka_unit_test(test_sensitivities),
      cmocka_unit_test(test_quadratures_off),
      cmocka_unit_test(test_singularity_mid_run),
      cmocka_unit_test(test_integrator_failure_message),
      cmocka_unit_test(test_error_buffers),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
