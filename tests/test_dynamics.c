/* test_dynamics.c: the paper's quantities checked against independent
 * computations: G_k and H_k against central differences of link positions
 * and of G_k; M against sum G_k^T N_k G_k and for symmetry and definiteness;
 * c against theta_dot^T H theta_dot and against the Christoffel identity
 * from differences of M; the inverse-dynamics tangent against central
 * differences; forward against inverse dynamics. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "data_impl.h"
#include "test_util.h"

/* a model with uneven links so that no symmetry hides an index error */
static rr_Model *make_model(int N, rr_NominalType nom, rr_FrictionModel fric) {
  double l[64], ms[64], J[64], K[64], D[64];
  for (int i = 0; i < N; i++) {
    l[i] = 0.08 + 0.01 * (i % 4);
    ms[i] = 0.1 + 0.02 * (i % 3);
    J[i] = 1e-3 * (1.0 + 0.5 * (i % 2));
  }
  for (int j = 0; j < N - 1; j++) {
    K[j] = 50.0 + j;
    D[j] = 0.3;
  }
  rr_ModelDef def = rr_default_model_def();
  def.nlinks = N;
  def.length = l;
  def.mass = ms;
  def.inertia = J;
  def.stiffness = K;
  def.damping = D;
  def.nominal = nom;
  def.base[0] = -0.3;
  def.base[1] = 0.2;
  def.friction.model = fric;
  def.friction.ct = 0.2;
  def.friction.cn = 1.5;
  def.friction.eps = 0.05;
  char err[256];
  rr_Model *m = rr_model_create(&def, err, sizeof err);
  if (!m) fail_msg("model: %s", err);
  return m;
}

/* a configuration away from the RPR base point, with every joint bent */
static void random_state(const rr_Model *m, unsigned *seed, double *th, double *thd,
                         double *thdd) {
  int n = rr_model_ncoords(m);
  for (int i = 0; i < n; i++) {
    th[i] = tu_uniform(seed, -0.8, 0.8);
    thd[i] = tu_uniform(seed, -1.5, 1.5);
    if (thdd) thdd[i] = tu_uniform(seed, -3, 3);
  }
  if (rr_model_nominal(m) == RR_NOMINAL_RPR) th[1] = 0.7 + 0.3 * tu_uniform(seed, 0, 1);
}

typedef struct Case {
  int N;
  rr_NominalType nom;
  rr_FrictionModel fric;
} Case;

static const Case cases[] = {
    {2, RR_NOMINAL_PPR, RR_FRICTION_VISCOUS}, {2, RR_NOMINAL_RPR, RR_FRICTION_VISCOUS},
    {5, RR_NOMINAL_PPR, RR_FRICTION_COULOMB}, {5, RR_NOMINAL_RPR, RR_FRICTION_COULOMB},
    {9, RR_NOMINAL_RPR, RR_FRICTION_VISCOUS}, {9, RR_NOMINAL_PPR, RR_FRICTION_NONE},
    {17, RR_NOMINAL_RPR, RR_FRICTION_VISCOUS},
};
#define NCASES ((int)(sizeof cases / sizeof cases[0]))

/* centre of mass and angle of link k, the quantities G_k differentiates */
static void link_pose(const rr_Model *m, rr_Data *d, const double *th, int k, double out[3]) {
  int N = rr_model_nlinks(m);
  double com[2 * 64], ang[64];
  assert_int_equal(rr_link_frames(m, d, th, com, ang, NULL), RR_OK);
  (void)N;
  out[0] = com[2 * k];
  out[1] = com[2 * k + 1];
  out[2] = ang[k];
}

static void test_influence_first_order(void **state) {
  (void)state;
  unsigned seed = 11;
  for (int ci = 0; ci < NCASES; ci++) {
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m);
    double th[66], thd[66], G[3 * 66], tp[66], tm[66], a[3], b[3];
    random_state(m, &seed, th, thd, NULL);
    const double h = 1e-6;
    double worst = 0;
    for (int k = 0; k < rr_model_nlinks(m); k++) {
      assert_int_equal(rr_influence(m, d, th, k, G, NULL), RR_OK);
      for (int j = 0; j < n; j++) {
        memcpy(tp, th, sizeof(double) * (size_t)n);
        memcpy(tm, th, sizeof(double) * (size_t)n);
        tp[j] += h;
        tm[j] -= h;
        link_pose(m, d, tp, k, a);
        link_pose(m, d, tm, k, b);
        for (int r = 0; r < 3; r++) {
          double fd = (a[r] - b[r]) / (2 * h);
          double e = fabs(fd - G[r * n + j]);
          if (e > worst) worst = e;
        }
      }
    }
    /* central differences are O(h^2) ~ 1e-12 plus round-off ~ 1e-16 / h */
    assert_true(worst < 1e-8);
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

static void test_influence_second_order(void **state) {
  (void)state;
  unsigned seed = 12;
  for (int ci = 0; ci < NCASES; ci++) {
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m);
    double th[66], thd[66], tp[66], tm[66];
    double *H = malloc(sizeof(double) * 3 * (size_t)(n * n));
    double *Gp = malloc(sizeof(double) * 3 * (size_t)n), *Gm = malloc(sizeof(double) * 3 * (size_t)n);
    random_state(m, &seed, th, thd, NULL);
    const double h = 1e-6;
    double worst = 0, asym = 0;
    for (int k = 0; k < rr_model_nlinks(m); k++) {
      assert_int_equal(rr_influence(m, d, th, k, NULL, H), RR_OK);
      for (int i = 0; i < n; i++) {
        memcpy(tp, th, sizeof(double) * (size_t)n);
        memcpy(tm, th, sizeof(double) * (size_t)n);
        tp[i] += h;
        tm[i] -= h;
        assert_int_equal(rr_influence(m, d, tp, k, Gp, NULL), RR_OK);
        assert_int_equal(rr_influence(m, d, tm, k, Gm, NULL), RR_OK);
        for (int r = 0; r < 3; r++)
          for (int j = 0; j < n; j++) {
            double fd = (Gp[r * n + j] - Gm[r * n + j]) / (2 * h);
            double an = H[((size_t)r * n + j) * n + i];
            worst = fmax(worst, fabs(fd - an));
            asym = fmax(asym, fabs(an - H[((size_t)r * n + i) * n + j]));
          }
      }
    }
    assert_true(worst < 1e-8);
    assert_true(asym < 1e-15); /* H_k[:, j, i] is symmetric in i, j */
    free(H);
    free(Gp);
    free(Gm);
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

static void test_mass_matrix(void **state) {
  (void)state;
  unsigned seed = 13;
  for (int ci = 0; ci < NCASES; ci++) {
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m);
    double th[66], thd[66], ke;
    double *M = malloc(sizeof(double) * (size_t)(n * n)), *Mr = malloc(sizeof(double) * (size_t)(n * n));
    double *L = malloc(sizeof(double) * (size_t)(n * n));
    for (int rep = 0; rep < 5; rep++) {
      random_state(m, &seed, th, thd, NULL);
      assert_int_equal(rr_mass_matrix(m, d, th, M), RR_OK);
      assert_int_equal(rr_mass_matrix_reference(m, d, th, Mr), RR_OK);
      double scale = 0, diff = 0, asym = 0;
      for (int i = 0; i < n * n; i++) scale = fmax(scale, fabs(Mr[i]));
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
          diff = fmax(diff, fabs(M[i * n + j] - Mr[i * n + j]));
          asym = fmax(asym, fabs(M[i * n + j] - M[j * n + i]));
        }
      assert_true(diff < 1e-13 * scale);
      assert_true(asym == 0.0); /* written symmetric by construction */
      assert_int_equal(rru_cholesky(n, M, L), 0);
      /* kinetic energy of the links equals 1/2 theta_dot^T M theta_dot */
      double q = 0;
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) q += 0.5 * thd[i] * M[i * n + j] * thd[j];
      assert_int_equal(rr_kinetic_energy(m, d, th, thd, &ke), RR_OK);
      assert_true(fabs(q - ke) < 1e-13 * fmax(1.0, ke));
    }
    free(M);
    free(Mr);
    free(L);
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

static void test_coriolis(void **state) {
  (void)state;
  unsigned seed = 14;
  for (int ci = 0; ci < NCASES; ci++) {
    if (cases[ci].N > 9) continue; /* the O(N^4) reference */
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m);
    double th[66], thd[66], c[66], cref[66], tp[66], tm[66];
    double *dM = malloc(sizeof(double) * (size_t)(n * n * n)); /* dM[k][i][j] */
    double *Mp = malloc(sizeof(double) * (size_t)(n * n)), *Mm = malloc(sizeof(double) * (size_t)(n * n));
    random_state(m, &seed, th, thd, NULL);
    assert_int_equal(rr_coriolis(m, d, th, thd, c), RR_OK);
    assert_int_equal(rr_coriolis_reference(m, d, th, thd, cref), RR_OK);
    double scale = 1e-3;
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs(cref[i]));
    for (int i = 0; i < n; i++) assert_true(fabs(c[i] - cref[i]) < 1e-13 * scale);
    /* Christoffel identity: c_i = sum_jk (dM_ij/dth_k - 1/2 dM_jk/dth_i) thd_j thd_k */
    const double h = 1e-6;
    for (int k = 0; k < n; k++) {
      memcpy(tp, th, sizeof(double) * (size_t)n);
      memcpy(tm, th, sizeof(double) * (size_t)n);
      tp[k] += h;
      tm[k] -= h;
      assert_int_equal(rr_mass_matrix(m, d, tp, Mp), RR_OK);
      assert_int_equal(rr_mass_matrix(m, d, tm, Mm), RR_OK);
      for (int i = 0; i < n * n; i++) dM[(size_t)k * n * n + i] = (Mp[i] - Mm[i]) / (2 * h);
    }
    for (int i = 0; i < n; i++) {
      double s = 0;
      for (int j = 0; j < n; j++)
        for (int k = 0; k < n; k++)
          s += (dM[((size_t)k * n + i) * n + j] - 0.5 * dM[((size_t)i * n + j) * n + k]) * thd[j] * thd[k];
      assert_true(fabs(s - c[i]) < 1e-7 * scale);
    }
    free(dM);
    free(Mp);
    free(Mm);
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

/* the analytic tangent of inverse dynamics against central differences */
static void test_inverse_dynamics_tangent(void **state) {
  (void)state;
  unsigned seed = 15;
  for (int ci = 0; ci < NCASES; ci++) {
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m);
    double th[66], thd[66], thdd[66], dth[66], dthd[66], dthdd[66], dtau[66];
    double tp[3][66], tm[3][66], taup[66], taum[66];
    for (int rep = 0; rep < 4; rep++) {
      random_state(m, &seed, th, thd, thdd);
      for (int i = 0; i < n; i++) {
        dth[i] = tu_uniform(&seed, -1, 1);
        dthd[i] = tu_uniform(&seed, -1, 1);
        dthdd[i] = tu_uniform(&seed, -1, 1);
      }
      assert_int_equal(rr_inverse_dynamics_tangent(m, d, th, thd, thdd, dth, dthd, dthdd, dtau), RR_OK);
      const double h = 1e-6;
      for (int i = 0; i < n; i++) {
        tp[0][i] = th[i] + h * dth[i];
        tm[0][i] = th[i] - h * dth[i];
        tp[1][i] = thd[i] + h * dthd[i];
        tm[1][i] = thd[i] - h * dthd[i];
        tp[2][i] = thdd[i] + h * dthdd[i];
        tm[2][i] = thdd[i] - h * dthdd[i];
      }
      assert_int_equal(rr_inverse_dynamics(m, d, tp[0], tp[1], tp[2], taup), RR_OK);
      assert_int_equal(rr_inverse_dynamics(m, d, tm[0], tm[1], tm[2], taum), RR_OK);
      double scale = 1e-2;
      for (int i = 0; i < n; i++) scale = fmax(scale, fabs(dtau[i]));
      for (int i = 0; i < n; i++) {
        double fd = (taup[i] - taum[i]) / (2 * h);
        if (fabs(fd - dtau[i]) > 1e-7 * scale)
          fail_msg("case %d rep %d: dtau[%d] = %.12g, central difference %.12g", ci, rep, i,
                   dtau[i], fd);
      }
    }
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

/* forward dynamics solves inverse dynamics: ID(theta_ddot) = tau_e */
static void test_forward_inverse(void **state) {
  (void)state;
  unsigned seed = 16;
  for (int ci = 0; ci < NCASES; ci++) {
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m), nj = rr_model_njoints(m);
    double th[66], thd[66], thdd[66], tau[66], ref[64], refd[64], taua[64];
    random_state(m, &seed, th, thd, NULL);
    for (int j = 0; j < nj; j++) {
      ref[j] = tu_uniform(&seed, -0.5, 0.5);
      refd[j] = tu_uniform(&seed, -1, 1);
    }
    assert_int_equal(rr_forward_dynamics(m, d, th, thd, ref, refd, thdd), RR_OK);
    assert_int_equal(rr_inverse_dynamics(m, d, th, thd, thdd, tau), RR_OK);
    rr_drive_torques(m, th + 3, thd + 3, ref, refd, taua);
    /* backward error of the solve: round-off relative to the torques, times n */
    double tscale = 1;
    for (int j = 0; j < nj; j++) tscale = fmax(tscale, fabs(taua[j]));
    const double tol = 1e-13 * n * tscale;
    for (int i = 0; i < 3; i++)
      if (!(fabs(tau[i]) < tol)) fail_msg("case %d: ID_v[%d] = %g", ci, i, tau[i]);
    for (int j = 0; j < nj; j++) assert_true(fabs(tau[3 + j] - taua[j]) < tol);
    /* prescribed: Eq. 7 holds with the joints on the reference */
    double thv[3], thdv[3], thddv[3], refdd[64], full[66], fulld[66], fulldd[66], hold[64];
    memcpy(thv, th, sizeof thv);
    memcpy(thdv, thd, sizeof thdv);
    for (int j = 0; j < nj; j++) refdd[j] = tu_uniform(&seed, -2, 2);
    assert_int_equal(rr_forward_dynamics_prescribed(m, d, thv, thdv, ref, refd, refdd, thddv, hold), RR_OK);
    memcpy(full, thv, sizeof thv);
    memcpy(full + 3, ref, sizeof(double) * (size_t)nj);
    memcpy(fulld, thdv, sizeof thdv);
    memcpy(fulld + 3, refd, sizeof(double) * (size_t)nj);
    memcpy(fulldd, thddv, sizeof thddv);
    memcpy(fulldd + 3, refdd, sizeof(double) * (size_t)nj);
    assert_int_equal(rr_inverse_dynamics(m, d, full, fulld, fulldd, tau), RR_OK);
    for (int i = 0; i < 3; i++) assert_true(fabs(tau[i]) < tol);
    for (int j = 0; j < nj; j++) assert_true(fabs(tau[3 + j] - hold[j]) < tol);
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

/* friction: generalized forces are G^T F, and the dissipated power is
 * tau_f . theta_dot = sum F_k . V_k <= 0 */
static void test_friction_power(void **state) {
  (void)state;
  unsigned seed = 17;
  for (int ci = 0; ci < NCASES; ci++) {
    rr_Model *m = make_model(cases[ci].N, cases[ci].nom, cases[ci].fric);
    rr_Data *d = rr_data_create(m);
    int n = rr_model_ncoords(m), N = rr_model_nlinks(m);
    double th[66], thd[66], tf[66], F[3 * 64], G[3 * 66];
    random_state(m, &seed, th, thd, NULL);
    assert_int_equal(rr_friction_forces(m, d, th, thd, tf), RR_OK);
    assert_int_equal(rr_link_friction(m, d, th, thd, F), RR_OK);
    double p1 = 0, p2 = 0;
    for (int i = 0; i < n; i++) p1 += tf[i] * thd[i];
    for (int k = 0; k < N; k++) {
      assert_int_equal(rr_influence(m, d, th, k, G, NULL), RR_OK);
      for (int r = 0; r < 3; r++) {
        double V = 0;
        for (int j = 0; j < n; j++) V += G[r * n + j] * thd[j];
        p2 += F[3 * k + r] * V;
      }
    }
    assert_true(fabs(p1 - p2) < 1e-13 * fmax(1, fabs(p1)));
    assert_true(p1 <= 0);
    if (cases[ci].fric == RR_FRICTION_NONE) assert_true(p1 == 0);
    else assert_true(p1 < 0);
    rr_data_destroy(d);
    rr_model_destroy(m);
  }
}

static void test_rpr_singularity(void **state) {
  (void)state;
  rr_Model *m = make_model(5, RR_NOMINAL_RPR, RR_FRICTION_VISCOUS);
  rr_Data *d = rr_data_create(m);
  double th[7] = {0.3, 0.0, 0.1, 0.1, 0.1, 0.1, 0.1}, M[49];
  assert_int_equal(rr_mass_matrix(m, d, th, M), RR_ERR_SINGULAR);
  assert_non_null(strstr(rr_data_error(d), "singular"));
  /* a negative d_2 is not the head at the base point: the state left the model */
  th[1] = -2.05;
  assert_int_equal(rr_mass_matrix(m, d, th, M), RR_ERR_SINGULAR);
  assert_null(strstr(rr_data_error(d), "below the singular distance"));
  assert_non_null(strstr(rr_data_error(d), "d_2 = -2.05 m"));
  assert_non_null(strstr(rr_data_error(d), "left its valid region"));
  assert_non_null(strstr(rr_data_error(d), "Tighten simulation.rtol"));
  th[1] = NAN;
  assert_int_equal(rr_mass_matrix(m, d, th, M), RR_ERR_SINGULAR);
  assert_non_null(strstr(rr_data_error(d), "left its valid region"));
  double pose[3] = {-0.3, 0.2, 0.0}, tv[3];
  assert_int_equal(rr_nominal_from_pose(m, pose, NULL, tv), RR_ERR_SINGULAR);
  rr_data_destroy(d);
  rr_model_destroy(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_influence_first_order),
      cmocka_unit_test(test_influence_second_order),
      cmocka_unit_test(test_mass_matrix),
      cmocka_unit_test(test_coriolis),
      cmocka_unit_test(test_inverse_dynamics_tangent),
      cmocka_unit_test(test_forward_inverse),
      cmocka_unit_test(test_friction_power),
      cmocka_unit_test(test_rpr_singularity),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
