/* shooting_lift.c: the variables the NLP sees. The node joints are lifted
 * to their deviations from the gait's reference; this file maps values,
 * bounds and derivatives between those variables and the absolute
 * transcription (shooting_abs.c, the only file it calls). The public face
 * (shooting.c) decides when to lift. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "shooting_impl.h"

/* --- the lift ------------------------------------------------------------------------------------
 * With a compliant drive, the joints follow the reference within about
 * tau / K, so a node's joint angles and rates sit on theta_s(t_i; gait) and
 * move with every change of the gait: as variables, they make the effort a
 * narrow curved valley between gait and node states that a quasi-Newton
 * Hessian crawls along (hundreds of iterations where single shooting takes
 * twenty). The variables are therefore the node joints' deviations from the
 * reference, z_abs = z + (theta_s, theta_s_dot)(t_i) on those entries; every
 * value and derivative above is of z_abs, and the chain rule
 * J = J_abs (I + D) maps the derivatives, D holding the reference's
 * derivatives by the gait variables of the node's segment. The joint
 * limit |q_j| <= q_max at a node, a bound on z_abs, becomes a row. Not
 * lifted: a free horizon (shooting.c says why), a prescribed drive (its
 * state holds no joint) and single shooting (no node states). */

static int lifted_joint(const rr_Shooting *sh, int c, int *node, int *jj) {
  if (!sh->lift || c < sh->is0) return 0;
  int off = (c - sh->is0) % sh->nx;
  *node = (c - sh->is0) / sh->nx + 1;
  if (off >= 3 && off < 3 + sh->nj) *jj = off - 3;
  else if (off >= sh->n + 3 && off < sh->n + 3 + sh->nj) *jj = sh->nj + off - sh->n - 3;
  else return 0;
  return 1;
}

/* out = z + sign (theta_s, theta_s_dot)(t_i) on the node joints; with
 * deriv, D at z as well */
static void lift_map(rr_Shooting *sh, const double *z, double *out, double sign, int deriv) {
  const int nj = sh->nj, n = sh->n, S = sh->S, nd = sh->ndep;
  if (out != z) memcpy(out, z, (size_t)sh->nvar * sizeof(double));
  if (!sh->lift) return;
  double *th = sh->lw, *thd = th + nj, *dth = thd + nj;
  for (int i = 1; i < S; i++) {
    Segment *g = &sh->seg[i];
    rr__shooting_seg_gait(sh, i, z); /* the gait variables are the same in z and z_abs */
    rr_gait_reference(&g->gait, g->t0, nj, th, thd, NULL);
    double *s = out + state_var(sh, i);
    for (int j = 0; j < nj; j++) {
      s[3 + j] += sign * th[j];
      s[n + 3 + j] += sign * thd[j];
    }
    if (!deriv) continue;
    const int npl = g->npl;
    double *Di = sh->D + (size_t)(i - 1) * 2 * nj * nd;
    memset(Di, 0, 2 * (size_t)nj * (size_t)nd * sizeof(double));
    rr_gait_reference_dp(&g->gait, g->t0, nj, dth, dth + nj * npl, NULL, NULL, NULL);
    for (int jj = 0; jj < 2 * nj; jj++)
      for (int l = 0; l < npl; l++) Di[jj * nd + l] = dth[jj * npl + l];
  }
}

const double *rr__shooting_lift_abs(rr_Shooting *sh, const double *z, int deriv) {
  if (!sh->lift) return z;
  lift_map(sh, z, sh->za, 1.0, deriv);
  return sh->za;
}

int rr__shooting_lift_create(rr_Shooting *sh) {
  const int S = sh->S, nj = sh->nj, nlim = (S - 1) * nj, nabs = sh->nnz0 + nlim;
  sh->ndep = sh->maxl; /* the horizon is fixed: the reference at t_i moves with the gait only */
  const int nd = sh->ndep;
  sh->dep = malloc((size_t)(S - 1) * (size_t)nd * sizeof(int));
  sh->D = calloc((size_t)(S - 1) * 2 * (size_t)nj * (size_t)nd, sizeof(double));
  sh->za = calloc(2 * (size_t)sh->nvar, sizeof(double));
  sh->ja = calloc((size_t)nabs, sizeof(double));
  int *arow = malloc(2 * (size_t)nabs * sizeof(int)), *acol = arow ? arow + nabs : NULL;
  int *byrow = malloc(((size_t)nabs + (size_t)sh->ncon + 1 + (size_t)sh->nvar) * sizeof(int));
  sh->pos0 = malloc((size_t)nabs * sizeof(int));
  if (!sh->dep || !sh->D || !sh->za || !sh->ja || !arow || !byrow || !sh->pos0) {
    free(arow);
    free(byrow);
    return 0;
  }
  sh->ga = sh->za + sh->nvar;
  for (int i = 1; i < S; i++) {
    const Segment *g = &sh->seg[i];
    int *d = sh->dep + (i - 1) * nd;
    for (int l = 0; l < nd; l++) d[l] = l < g->npl ? g->map[l] : -1;
  }
  /* the absolute entries, then the limit rows: q_j(abs) at node i */
  rr__shooting_structure_abs(sh, arow, acol);
  for (int i = 1; i < S; i++)
    for (int j = 0; j < nj; j++) {
      int k = sh->nnz0 + (i - 1) * nj + j;
      arow[k] = sh->ncon0 + (i - 1) * nj + j;
      acol[k] = state_var(sh, i) + 3 + j;
      sh->ja[k] = 1.0;
    }
  /* entries by row (a counting sort), and per row a column marker */
  int *start = byrow + nabs, *mark = start + sh->ncon + 1;
  memset(start, 0, (size_t)(sh->ncon + 1) * sizeof(int));
  for (int k = 0; k < nabs; k++) start[arow[k] + 1]++;
  for (int r = 0; r < sh->ncon; r++) start[r + 1] += start[r];
  for (int k = 0; k < nabs; k++) byrow[start[arow[k]]++] = k;
  for (int r = sh->ncon; r > 0; r--) start[r] = start[r - 1];
  start[0] = 0;
  for (int c = 0; c < sh->nvar; c++) mark[c] = -1;
  /* two passes: count, then fill */
  int nnz = 0, nprod = 0, node, jj;
  for (int pass = 0; pass < 2; pass++) {
    nnz = nprod = 0;
    for (int r = 0; r < sh->ncon; r++) {
      for (int q = start[r]; q < start[r + 1]; q++) {
        int k = byrow[q], c = acol[k];
        if (mark[c] < 0) {
          if (pass) sh->lrow[nnz] = r, sh->lcol[nnz] = c;
          mark[c] = nnz++;
        }
        if (pass) sh->pos0[k] = mark[c];
      }
      for (int q = start[r]; q < start[r + 1]; q++) {
        int k = byrow[q];
        if (!lifted_joint(sh, acol[k], &node, &jj)) continue;
        const int *d = sh->dep + (node - 1) * nd;
        for (int l = 0; l < nd; l++) {
          if (d[l] < 0) continue;
          if (mark[d[l]] < 0) {
            if (pass) sh->lrow[nnz] = r, sh->lcol[nnz] = d[l];
            mark[d[l]] = nnz++;
          }
          if (pass) {
            sh->prod_src[nprod] = k;
            sh->prod_pos[nprod] = mark[d[l]];
            sh->prod_d[nprod] = ((node - 1) * 2 * nj + jj) * nd + l;
          }
          nprod++;
        }
      }
      for (int q = start[r]; q < start[r + 1]; q++) mark[acol[byrow[q]]] = -1;
      for (int q = start[r]; q < start[r + 1]; q++) {
        int k = byrow[q];
        if (!lifted_joint(sh, acol[k], &node, &jj)) continue;
        const int *d = sh->dep + (node - 1) * nd;
        for (int l = 0; l < nd; l++)
          if (d[l] >= 0) mark[d[l]] = -1;
      }
    }
    if (pass == 0) {
      sh->lrow = malloc(2 * (size_t)(nnz > 0 ? nnz : 1) * sizeof(int));
      sh->prod_src = malloc(3 * (size_t)(nprod > 0 ? nprod : 1) * sizeof(int));
      if (!sh->lrow || !sh->prod_src) break;
      sh->lcol = sh->lrow + nnz;
      sh->prod_pos = sh->prod_src + nprod;
      sh->prod_d = sh->prod_pos + nprod;
    }
  }
  free(arow);
  free(byrow);
  if (!sh->lrow || !sh->prod_src) return 0;
  sh->nnz = nnz;
  sh->nprod = nprod;
  return 1;
}

/* --- the lifted values and derivatives from the absolute ones ------------------- */

void rr__shooting_lift_bounds(const rr_Shooting *sh, double *zl, double *zu, double *gl,
                              double *gu) {
  for (int i = 1; sh->lift && i < sh->S; i++)
    for (int j = 0; j < sh->nj; j++) {
      int c = state_var(sh, i) + 3 + j, r = sh->ncon0 + (i - 1) * sh->nj + j;
      gl[r] = zl[c];
      gu[r] = zu[c];
      zl[c] = -BIG;
      zu[c] = BIG;
    }
}

void rr__shooting_lift_limit_rows(const rr_Shooting *sh, const double *za, double *g) {
  for (int i = 1; sh->lift && i < sh->S; i++)
    for (int j = 0; j < sh->nj; j++)
      g[sh->ncon0 + (i - 1) * sh->nj + j] = za[state_var(sh, i) + 3 + j];
}

void rr__shooting_lift_gradient(const rr_Shooting *sh, double *grad) {
  memcpy(grad, sh->ga, (size_t)sh->nvar * sizeof(double));
  const int nd = sh->ndep;
  int node, jj;
  for (int c = sh->is0; c < sh->nvar; c++) {
    if (sh->ga[c] == 0.0 || !lifted_joint(sh, c, &node, &jj)) continue;
    const int *d = sh->dep + (node - 1) * nd;
    const double *Dr = sh->D + ((size_t)(node - 1) * 2 * sh->nj + jj) * nd;
    for (int l = 0; l < nd; l++)
      if (d[l] >= 0) grad[d[l]] += sh->ga[c] * Dr[l];
  }
}

void rr__shooting_lift_jacobian(const rr_Shooting *sh, double *values) {
  const int nabs = sh->nnz0 + (sh->S - 1) * sh->nj;
  memset(values, 0, (size_t)sh->nnz * sizeof(double));
  for (int k = 0; k < nabs; k++) values[sh->pos0[k]] += sh->ja[k];
  for (int p = 0; p < sh->nprod; p++)
    values[sh->prod_pos[p]] += sh->ja[sh->prod_src[p]] * sh->D[sh->prod_d[p]];
}

void rr__shooting_lift_relative(rr_Shooting *sh, double *z) { lift_map(sh, z, z, -1.0, 0); }
