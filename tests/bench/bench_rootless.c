/* bench_rootless.c: the rootless side of the benchmark (bench_rootless.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_rootless.h"
#include "bench_util.h"
#include "data_impl.h"

rr_Model *br_robot(int N, rr_NominalType nominal) {
  double *a = malloc((size_t)(5 * N) * sizeof(double));
  if (!a) return NULL;
  double *l = a, *mass = a + N, *J = a + 2 * N, *K = a + 3 * N, *D = a + 4 * N;
  for (int i = 0; i < N; i++) {
    l[i] = 0.1;
    mass[i] = 0.1;
    J[i] = 0.1;
    K[i] = 1e4;
    D[i] = 0.0;
  }
  rr_ModelDef def = rr_default_model_def();
  def.nlinks = N;
  def.length = l;
  def.mass = mass;
  def.inertia = J;
  def.stiffness = K;
  def.damping = D;
  def.nominal = nominal;
  rr_Model *m = rr_model_create(&def, NULL, 0);
  free(a);
  return m;
}

rr_Status br_rhs_init(br_Rhs *r, const rr_Model *model, const rr_Gait *gait, unsigned seed,
                      double *ppr, double *pprd) {
  memset(r, 0, sizeof *r);
  const int n = rr_model_ncoords(model), nj = rr_model_njoints(model);
  r->model = model;
  r->gait = gait;
  r->t = 0.3;
  r->data = rr_data_create(model);
  r->theta = malloc((size_t)(3 * n + 2 * nj) * sizeof(double));
  if (!r->data || !r->theta) return RR_ERR_MEMORY;
  r->thetadot = r->theta + n;
  r->thetaddot = r->thetadot + n;
  r->ref = r->thetaddot + n;
  r->refd = r->ref + nj;
  /* the physical state: head pose and rates, joints near a serpenoid shape */
  const double pose[3] = {1.0, 0.5, 0.3};
  double rates[3];
  rates[0] = bu_uniform(&seed, -0.2, 0.2);
  rates[1] = bu_uniform(&seed, -0.2, 0.2);
  rates[2] = bu_uniform(&seed, -1.0, 1.0);
  for (int j = 0; j < nj; j++) {
    r->theta[3 + j] = bu_uniform(&seed, -0.5, 0.5);
    r->thetadot[3 + j] = bu_uniform(&seed, -1.0, 1.0);
  }
  rr_Status st = rr_nominal_from_pose(model, pose, NULL, r->theta);
  if (st == RR_OK) st = rr_nominal_rates_from_pose_rates(model, r->theta, rates, r->thetadot);
  if (st != RR_OK) return st;
  if (ppr) {
    memcpy(ppr, pose, sizeof pose);
    memcpy(ppr + 3, r->theta + 3, (size_t)nj * sizeof(double));
  }
  if (pprd) {
    memcpy(pprd, rates, sizeof rates);
    memcpy(pprd + 3, r->thetadot + 3, (size_t)nj * sizeof(double));
  }
  return RR_OK;
}

void br_rhs_free(br_Rhs *r) {
  rr_data_destroy(r->data);
  free(r->theta);
  memset(r, 0, sizeof *r);
}

void br_rhs_call(void *rhs) {
  br_Rhs *r = rhs;
  rr_gait_reference(r->gait, r->t, rr_model_njoints(r->model), r->ref, r->refd, NULL);
  r->status = rr_forward_dynamics(r->model, r->data, r->theta, r->thetadot, r->ref, r->refd,
                                  r->thetaddot);
}

void br_piece_gait(void *rhs) {
  br_Rhs *r = rhs;
  rr_gait_reference(r->gait, r->t, rr_model_njoints(r->model), r->ref, r->refd, NULL);
}

void br_piece_id(void *rhs) {
  br_Rhs *r = rhs;
  r->status = rr__id_base(r->model, r->data, r->theta, r->thetadot, NULL);
  rr__id_tau(r->model, r->data, r->thetaddot);
}

void br_piece_mass(void *rhs) {
  br_Rhs *r = rhs;
  rr__mass_matrix(r->model, r->data, r->data->M);
}

void br_piece_cholesky(void *rhs) {
  br_Rhs *r = rhs;
  r->status = rru_cholesky(r->model->n, r->data->M, r->data->L) == 0 ? RR_OK : RR_ERR_SINGULAR;
}

void br_piece_solve(void *rhs) {
  br_Rhs *r = rhs;
  /* a fresh right-hand side each time: repeated solves in place would grow */
  memcpy(r->data->v3, r->thetadot, (size_t)r->model->n * sizeof(double));
  rru_cholesky_solve(r->model->n, r->data->L, r->data->v3);
}

void br_piece_tangent(void *rhs) {
  br_Rhs *r = rhs;
  rr_Data *d = r->data;
  const int n = r->model->n;
  /* a unit direction in theta_dot of the last joint, as one Jacobian column */
  memset(d->v1, 0, (size_t)n * sizeof(double));
  d->v1[n - 1] = 1.0;
  rr__id_tangent(r->model, d, NULL, d->v1, NULL, d->v2);
  rru_cholesky_solve(n, d->L, d->v2);
}

void br_head_accel(const br_Rhs *r, double acc[3]) {
  const double *th = r->theta, *thd = r->thetadot, *thdd = r->thetaddot;
  if (rr_model_nominal(r->model) == RR_NOMINAL_PPR) {
    memcpy(acc, thdd, 3 * sizeof(double));
    return;
  }
  /* x = b_x + d cos t1, y = b_y + d sin t1, phi_1 = t1 + t3, twice in time */
  double c = cos(th[0]), s = sin(th[0]), D = th[1];
  double t1d = thd[0], Dd = thd[1], t1dd = thdd[0], Ddd = thdd[1];
  acc[0] = Ddd * c - 2.0 * Dd * s * t1d - D * c * t1d * t1d - D * s * t1dd;
  acc[1] = Ddd * s + 2.0 * Dd * c * t1d - D * s * t1d * t1d + D * c * t1dd;
  acc[2] = t1dd + thdd[2];
}

/* the model, gait and initial state of a problem */
typedef struct Setup {
  rr_Model *model;
  rr_Gait gait;
  double *y0;
} Setup;

static rr_Status setup(const rr_Problem *p, Setup *s, char *err, int errlen) {
  memset(s, 0, sizeof *s);
  s->model = rr_model_create(&p->model, err, errlen);
  if (!s->model) return RR_ERR_INPUT;
  rr_Status st = rr_problem_gait(p, &s->gait);
  if (st != RR_OK) return st;
  s->y0 = malloc((size_t)rr_model_nstates(s->model) * sizeof(double));
  if (!s->y0) return RR_ERR_MEMORY;
  return rr_initial_state(s->model, &s->gait, 0.0, p->head, p->nominal_rates, s->y0, err,
                          errlen);
}

static void teardown(Setup *s) {
  rr_model_destroy(s->model);
  free(s->y0);
}

void br_run(const rr_Problem *p, rr_Method method, double rtol, double atol, int reps,
            br_Run *out) {
  memset(out, 0, sizeof *out);
  Setup s;
  rr_Sim *sim = NULL;
  double *walls = malloc((size_t)reps * sizeof(double));
  double *y = NULL;
  if ((out->status = setup(p, &s, out->err, sizeof out->err)) != RR_OK) goto done;
  rr_SimOptions o = p->sim;
  o.method = method;
  o.rtol = rtol;
  o.atol = atol;
  o.max_steps = 1000000000L; /* one advance covers the whole run */
  sim = rr_sim_create(s.model, &o, out->err, sizeof out->err);
  y = malloc((size_t)rr_model_nstates(s.model) * sizeof(double));
  if (!sim || !y || !walls) {
    out->status = sim ? RR_ERR_MEMORY : RR_ERR_INPUT;
    goto done;
  }
  for (int r = 0; r < reps; r++) {
    double t0 = bu_now();
    out->status = rr_sim_reset(sim, 0.0, s.y0, &s.gait);
    if (out->status == RR_OK) out->status = rr_sim_advance(sim, p->sim.duration, y);
    walls[r] = bu_now() - t0;
    if (out->status != RR_OK) {
      snprintf(out->err, sizeof out->err, "%s", rr_sim_error(sim));
      goto done;
    }
    /* the first run's counters: not every counter restarts at a reset */
    if (r == 0) rr_sim_stats(sim, &out->stats);
  }
  out->wall = bu_median(walls, reps);
  rr_head_pose(s.model, y, out->pose);
done:
  rr_sim_destroy(sim);
  teardown(&s);
  free(walls);
  free(y);
}

rr_Status br_initial_ppr(const rr_Problem *p, double *qpos, double *qvel) {
  Setup s;
  char err[256];
  rr_Status st = setup(p, &s, err, sizeof err);
  if (st == RR_OK) {
    const int n = rr_model_ncoords(s.model);
    const double *y = s.y0;
    rr_head_pose(s.model, y, qpos);
    rr_head_rates(s.model, y, y + n, qvel);
    memcpy(qpos + 3, y + 3, (size_t)(n - 3) * sizeof(double));
    memcpy(qvel + 3, y + n + 3, (size_t)(n - 3) * sizeof(double));
  }
  teardown(&s);
  return st;
}
