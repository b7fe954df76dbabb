/* library_interp.c: a warm start interpolated between the reached entries of
 * a targets library nearest to a target (issue 14.3).
 *
 * Where neighbouring entries reached, the map from the target to the
 * optimal gait is smooth, and a weighted affine fit over the neighbours
 *
 *   p_i ~ a + B u_i,   u_i = the neighbour's target minus the wanted one,
 *   weights w_i = 1 / (d_i^2 + eps^2)           (d_i the pose metric)
 *
 * gives at u = 0 the gait a, exact for a map that is affine over the
 * neighbours (the barycentric interpolation of a simplex when there are
 * exactly dim + 1 of them). The dimensions are the target's constrained
 * components (x, y, and rho phi). Neighbours on another branch of solutions
 * (a gait parameter more than BRANCH_FRACTION of its bound's width from the
 * nearest entry's; the phase lag compared modulo 2 pi) or with another
 * schedule shape (nodes, horizon) are left out. When the fit is degenerate
 * (neighbours on a line in a plane of targets) the weighted mean is used.
 * The result is a warm start, not an answer: the planner corrects it onto
 * the constraints and verifies it (plan_newton.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "data_impl.h"
#include "rootless/library.h"
#include "rr_math.h"

#define BRANCH_FRACTION 0.1
#define MAX_NEIGHBOURS 16

typedef struct Scratch {
  rr_LibraryHit hits[MAX_NEIGHBOURS];
  double u[MAX_NEIGHBOURS * 3], w[MAX_NEIGHBOURS], P[MAX_NEIGHBOURS * 4 * RR_LIBRARY_MAX_NODES];
} Scratch;

/* the neighbour's parameter vector (4 nnodes), its phase lags unwrapped to
 * the nearest entry's; returns how many it wrote (4 nnodes) */
static int params_of(const rr_LibraryEntry *e, const rr_LibraryEntry *ref, double *p) {
  int i = 0;
  for (; i < e->plan.nnodes; i++) {
    const rr_GaitParams *g = &e->plan.params[i];
    p[4 * i] = g->amplitude;
    p[4 * i + 1] = g->frequency;
    p[4 * i + 2] = ref->plan.params[i].phase_lag +
                   remainder(g->phase_lag - ref->plan.params[i].phase_lag, 2.0 * RR_PI);
    p[4 * i + 3] = g->offset;
  }
  return 4 * i;
}

/* same shape and branch as the nearest entry? */
static int compatible(const rr_LibraryEntry *e, const rr_LibraryEntry *ref, const rr_PlanOptions *o) {
  if (e->plan.nnodes != ref->plan.nnodes || fabs(e->plan.horizon - ref->plan.horizon) > 1e-12)
    return 0;
  double p[4 * RR_LIBRARY_MAX_NODES], q[4 * RR_LIBRARY_MAX_NODES];
  /* compared over what was written (the same count: nnodes agree) */
  const int np = params_of(e, ref, p);
  params_of(ref, ref, q);
  for (int i = 0; i < np; i++) {
    double width = o->bounds[i % 4][1] - o->bounds[i % 4][0];
    if (fabs(p[i] - q[i]) > BRANCH_FRACTION * width) return 0;
  }
  return 1;
}

/* the weighted affine fit's constant term for component c of the params
 * (nb neighbours, u their offsets (nb x dim), w their weights); -1 when the
 * normal matrix is singular */
static int affine(int nb, int dim, const double *u, const double *w, const double *P, int np,
                  double *out) {
  double A[16], L[16], rhs[4];
  const int d1 = dim + 1;
  memset(A, 0, sizeof A);
  for (int i = 0; i < nb; i++) {
    double x[4] = {1.0, 0, 0, 0};
    for (int a = 0; a < dim; a++) x[a + 1] = u[i * dim + a];
    for (int a = 0; a < d1; a++)
      for (int b = 0; b < d1; b++) A[a * d1 + b] += w[i] * x[a] * x[b];
  }
  /* a relative floor on the pivots: neighbours on a line in a plane of targets */
  double scale = 0;
  for (int a = 0; a < d1; a++) scale = fmax(scale, A[a * d1 + a]);
  for (int a = 0; a < d1; a++)
    if (!(A[a * d1 + a] > 1e-10 * scale)) return -1;
  if (rru_cholesky(d1, A, L) != 0) return -1;
  for (int a = 1; a < d1; a++)
    if (L[a * d1 + a] * L[a * d1 + a] < 1e-10 * A[a * d1 + a]) return -1;
  for (int c = 0; c < np; c++) {
    memset(rhs, 0, sizeof rhs);
    for (int i = 0; i < nb; i++) {
      double x[4] = {1.0, 0, 0, 0};
      for (int a = 0; a < dim; a++) x[a + 1] = u[i * dim + a];
      for (int a = 0; a < d1; a++) rhs[a] += w[i] * x[a] * P[i * np + c];
    }
    rru_cholesky_solve(d1, L, rhs);
    out[c] = rhs[0];
  }
  return 0;
}

rr_Status rr_library_interpolate_target(rr_Library *lib, const double pose[3], double rho, int k,
                                        rr_LibraryEntry *out, int *used) {
  const rr_Problem *spec = rr_library_spec(lib);
  if (k < 1) k = 1;
  if (k > MAX_NEIGHBOURS) k = MAX_NEIGHBOURS;
  if (!(rho > 0)) rho = rr_library_default_heading_scale(spec);
  int n = 0;
  *used = 0;
  Scratch *sc = malloc(sizeof *sc);
  if (!sc) return RR_ERR_MEMORY;
  rr_LibraryHit *hits = sc->hits;
  double *u = sc->u, *w = sc->w, *P = sc->P;
  rr_Status st = rr_library_nearest_target(lib, pose, rho, 1, k, hits, &n);
  if (st != RR_OK || n == 0) {
    free(sc);
    return st;
  }
  const rr_LibraryEntry *ref = &hits[0].entry;
  *out = *ref;
  *used = 1;
  if (hits[0].distance < 1e-12 || n == 1) {
    free(sc);
    return RR_OK;
  }
  /* the dimensions: the components constrained in the wanted pose and the library's */
  int dims[3], dim = 0;
  for (int a = 0; a < 3; a++)
    if (!isnan(pose[a]) && !isnan(ref->target[a])) dims[dim++] = a;
  const int np = 4 * ref->plan.nnodes;
  int nb = 0;
  for (int i = 0; i < n; i++) {
    const rr_LibraryEntry *e = &hits[i].entry;
    if (!compatible(e, ref, &spec->plan)) continue;
    for (int a = 0; a < dim; a++) {
      int c = dims[a];
      double dt = e->target[c] - pose[c];
      u[nb * dim + a] = c == 2 ? rho * remainder(dt, 2.0 * RR_PI) : dt;
    }
    w[nb] = 1.0 / (hits[i].distance * hits[i].distance + 1e-18);
    params_of(e, ref, P + (size_t)nb * np);
    nb++;
  }
  double p[4 * RR_LIBRARY_MAX_NODES];
  if (nb < dim + 1 || affine(nb, dim, u, w, P, np, p) != 0) {
    /* the weighted mean: inverse-distance weighting */
    double sw = 0;
    memset(p, 0, sizeof p);
    for (int i = 0; i < nb; i++) {
      sw += w[i];
      for (int c = 0; c < np; c++) p[c] += w[i] * P[i * np + c];
    }
    for (int c = 0; c < np; c++) p[c] /= sw;
  }
  /* within the bounds and |A| + |gamma| <= q_max, as every guess is */
  const rr_PlanOptions *o = &spec->plan;
  for (int i = 0; i < ref->plan.nnodes; i++) {
    double *g = p + 4 * i;
    for (int c = 0; c < 4; c++) g[c] = fmin(fmax(g[c], o->bounds[c][0]), o->bounds[c][1]);
    g[0] = fmin(g[0], o->joint_limit - fabs(g[3]));
    rr_GaitParams *gp = &out->plan.params[i];
    gp->amplitude = g[0];
    gp->frequency = g[1];
    gp->phase_lag = remainder(g[2], 2.0 * RR_PI);
    gp->offset = g[3];
  }
  out->gait = out->plan.params[0];
  *used = nb;
  free(sc);
  return RR_OK;
}
