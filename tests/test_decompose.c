/* test_decompose.c: Eq. 7-11 against the full forward dynamics of Eq. 1. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "rootless/decompose.h"
#include "test_util.h"

static rr_Model *make(int N, rr_NominalType nom, rr_FrictionModel fric, rr_DriveType drive,
                      double damping) {
  double l[40], ms[40], J[40], K[40], D[40];
  for (int i = 0; i < N; i++) {
    l[i] = 0.1 + 0.01 * (i % 3);
    ms[i] = 0.1;
    J[i] = 2e-3 * (1 + i % 2);
    K[i] = 1e4;
    D[i] = damping;
  }
  rr_ModelDef def = rr_default_model_def();
  def.nlinks = N;
  def.length = l;
  def.mass = ms;
  def.inertia = J;
  def.stiffness = K;
  def.damping = D;
  def.nominal = nom;
  def.friction.model = fric;
  def.friction.eps = 0.02;
  def.drive = drive;
  def.base[0] = -0.5;
  char err[256];
  rr_Model *m = rr_model_create(&def, err, sizeof err);
  if (!m) fail_msg("%s", err);
  return m;
}

static double rel(const double *a, const double *b) {
  double d = 0, s = 1e-300;
  for (int i = 0; i < 3; i++) {
    d = fmax(d, fabs(a[i] - b[i]));
    s = fmax(s, fabs(b[i]));
  }
  return d / s;
}

/* returns the largest relative difference of Eq. 11 as printed */
static double check(rr_Model *m, unsigned *seed) {
  rr_Data *d = rr_data_create(m);
  rr_Decomposition *dec = rr_decomposition_create(m);
  int n = rr_model_ncoords(m), nj = rr_model_njoints(m);
  double th[40], thd[40], ref[40], refd[40], refdd[40], worst_paper = 0;
  for (int rep = 0; rep < 10; rep++) {
    for (int i = 0; i < n; i++) {
      th[i] = tu_uniform(seed, -0.7, 0.7);
      thd[i] = tu_uniform(seed, -1, 1);
    }
    th[1] = 1.0;
    for (int j = 0; j < nj; j++) {
      ref[j] = th[3 + j] + tu_uniform(seed, -0.05, 0.05);
      refd[j] = tu_uniform(seed, -1, 1);
      refdd[j] = tu_uniform(seed, -2, 2);
    }
    assert_int_equal(rr_decompose(m, d, th, thd, ref, refd, refdd, dec), RR_OK);
    /* the general form and Eq. 7 hold to round-off */
    double g = rel(dec->eq11_general, dec->thetaddot_v);
    if (!(g < 1e-10)) fail_msg("Eq. 11 general form differs by %.3g (relative)", g);
    /* relative to its terms: M_va theta_a_ddot nearly cancels M_vv theta_v_ddot */
    double r7 = 0, s7 = 0;
    for (int i = 0; i < 3; i++) {
      double mt = 0;
      for (int j = 0; j < 3; j++) mt += fabs(dec->Mvv[3 * i + j] * dec->thetaddot_v[j]);
      r7 = fmax(r7, fabs(dec->eq7_residual[i]));
      s7 = fmax(s7, mt + fabs(dec->cv[i]) + fabs(dec->tau_vf[i]));
    }
    assert_true(r7 < 1e-12 * fmax(s7, 1.0));
    /* S is symmetric positive definite (a Schur complement of M) */
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) assert_true(fabs(dec->S[3 * i + j] - dec->S[3 * j + i]) < 1e-14);
    assert_true(dec->S[0] > 0 && dec->S[4] > 0 && dec->S[8] > 0);
    if (rr_model_drive(m) == RR_DRIVE_PRESCRIBED) {
      /* Eq. 10-11's spring form does not apply (K -> infinity); Eq. 7 with
       * the joints on the reference does, exactly, whatever the friction */
      assert_false(dec->spring_form);
      assert_false(dec->paper_applies);
      double pv = rel(dec->prescribed_v, dec->thetaddot_v);
      if (!(pv < 1e-10)) fail_msg("prescribed Eq. 7 form differs by %.3g (relative)", pv);
      continue;
    }
    assert_true(dec->spring_form);
    worst_paper = fmax(worst_paper, rel(dec->eq11_paper, dec->thetaddot_v));
  }
  rr_decomposition_destroy(dec);
  rr_data_destroy(d);
  return worst_paper;
}

static void test_general_form(void **state) {
  (void)state;
  unsigned seed = 5;
  const rr_NominalType noms[2] = {RR_NOMINAL_RPR, RR_NOMINAL_PPR};
  const rr_FrictionModel frs[3] = {RR_FRICTION_VISCOUS, RR_FRICTION_COULOMB, RR_FRICTION_NONE};
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 3; b++)
      for (int dr = 0; dr < 2; dr++) {
        rr_Model *m = make(7, noms[a], frs[b], dr ? RR_DRIVE_PRESCRIBED : RR_DRIVE_COMPLIANT, 0.3);
        check(m, &seed);
        rr_model_destroy(m);
      }
}

/* Eq. 11 as printed (M_cr form) is exact with tau_f = 0 and D = 0, and only then */
static void test_paper_form(void **state) {
  (void)state;
  unsigned seed = 6;
  const int Ns[3] = {3, 9, 17};
  for (int c = 0; c < 3; c++) {
    rr_Model *m = make(Ns[c], c % 2 ? RR_NOMINAL_PPR : RR_NOMINAL_RPR, RR_FRICTION_NONE,
                       RR_DRIVE_COMPLIANT, 0.0);
    double w = check(m, &seed);
    if (!(w < 1e-10)) fail_msg("N = %d: Eq. 11 as printed differs by %.3g", Ns[c], w);
    rr_model_destroy(m);
  }
  /* with ground friction, or with damping, it is a different model */
  rr_Model *m = make(9, RR_NOMINAL_RPR, RR_FRICTION_VISCOUS, RR_DRIVE_COMPLIANT, 0.0);
  assert_true(check(m, &seed) > 1e-6);
  rr_model_destroy(m);
  m = make(9, RR_NOMINAL_RPR, RR_FRICTION_NONE, RR_DRIVE_COMPLIANT, 0.3);
  assert_true(check(m, &seed) > 1e-6);
  rr_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_general_form),
      cmocka_unit_test(test_paper_form),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
