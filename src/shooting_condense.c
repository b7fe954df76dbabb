/* shooting_condense.c: the multiple-shooting transcription condensed onto
 * the gait variables (shooting.h says what and why), for Gauss-Newton
 * steps that move the node states with the linearized continuity rows
 * (lifted Newton: Albersmeyer and Diehl, SIAM J. Optim. 20(3), 2010) while
 * paying about single shooting's sensitivities per step. Runs the segments
 * through shooting_abs.c, in turn: each one's seeds are the last one's
 * result. Below the public face (shooting.c), beside the lift: it calls
 * shooting_lift.c and shooting_abs.c only. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shooting_impl.h"

/* Whether to condense sh: multiple shooting, a fixed horizon, sensitivities,
 * and fewer directions to integrate than the sparse Jacobian's. Segment i
 * carries the gait variables it or an earlier segment depends on (plus
 * a_i): a constant gait's 4 everywhere, but a schedule's count grows along
 * it (a 10-segment schedule: 9 to 54 against nx + 9, not cheaper). */
int rr__shooting_condense_choice(const rr_Shooting *sh) {
  if (sh->S < 2 || sh->time_free || sh->differences) return 0;
  const int ng = sh->is0;
  char *seen = calloc((size_t)ng, 1);
  if (!seen) return 0;
  long condensed = 0, sparse = 0;
  int nseen = 0;
  for (int i = 0; i < sh->S; i++) {
    const Segment *g = &sh->seg[i];
    for (int l = 0; l < g->npl; l++)
      if (g->map[l] >= 0 && !seen[g->map[l]]) seen[g->map[l]] = 1, nseen++;
    condensed += nseen + 1;
    sparse += (i == 0 ? 0 : sh->nx) + g->npl;
  }
  free(seen);
  return condensed < sparse;
}

int rr_shooting_condensable(const rr_Shooting *sh) { return sh->condense; }

void rr_shooting_to_abs(rr_Shooting *sh, const double *z, double *za) {
  memcpy(za, rr__shooting_lift_abs(sh, z, 0), (size_t)sh->nvar * sizeof(double));
}

void rr_shooting_from_abs(rr_Shooting *sh, const double *za, double *z) {
  if (z != za) memcpy(z, za, (size_t)sh->nvar * sizeof(double));
  if (sh->lift) rr__shooting_lift_relative(sh, z);
}

rr_Status rr_shooting_condensed(rr_Shooting *sh, const double *z, double *g, double *gc,
                                double *Jc) {
  const int S = sh->S, nx = sh->nx, ng = sh->is0, q = ng + 1;
  if (!sh->condense) {
    snprintf(sh->err, sizeof sh->err, "rr_shooting_condensed: not a condensable transcription");
    return RR_ERR_INPUT;
  }
  const double *za = rr__shooting_lift_abs(sh, z, 0);
  rr__shooting_load(sh, za);
  sh->level = 0;
  Segment *g0 = &sh->seg[0];
  rr_Status st = rr__shooting_initial_state(sh, &g0->gait, g0->ystart, sh->x0dp, g0->npl);
  if (st != RR_OK) return sh->status = st;
  /* node 0: M_0 = d x0 / d gait (its local parameters mapped), a_0 = 0 */
  double *W = sh->cW;
  memset(W, 0, (size_t)q * nx * sizeof(double));
  for (int l = 0; l < g0->npl; l++)
    if (g0->map[l] >= 0)
      for (int k = 0; k < nx; k++) W[g0->map[l] * nx + k] += sh->x0dp[l * nx + k];
  const double T = horizon(sh, za);
  for (int i = 0; i < S && st == RR_OK; i++) {
    Segment *s = &sh->seg[i];
    double *Wi = W + (size_t)i * q * nx, *Wn = Wi + (size_t)q * nx;
    /* the directions that move this segment, packed: a gait variable it
     * depends on, or one that moved its start (a schedule's later nodes do
     * neither), and a_i; the rest end at 0 */
    int *act = sh->cact, na = 0;
    double *S0 = sh->cS0, *dp = sh->cdp;
    for (int l = 0; l <= ng; l++) {
      int on = l == ng && i > 0; /* a_0 = 0 */
      for (int k = 0; k < nx && !on; k++) on = Wi[l * nx + k] != 0.0;
      for (int m = 0; m < s->npl && !on; m++) on = s->map[m] == l;
      if (on) act[na++] = l;
    }
    memset(dp, 0, (size_t)na * s->npl * sizeof(double));
    for (int a = 0; a < na; a++) {
      memcpy(S0 + (size_t)a * nx, Wi + (size_t)act[a] * nx, (size_t)nx * sizeof(double));
      for (int m = 0; m < s->npl; m++)
        if (s->map[m] == act[a]) dp[a * s->npl + m] = 1.0;
    }
    rr__shooting_integrate(sh, i, 0, na, S0, dp, sh->cSo, NULL);
    if ((st = rr__shooting_account(sh, i, T, RR_OK)) != RR_OK) break;
    memset(Wn, 0, (size_t)q * nx * sizeof(double));
    for (int a = 0; a < na; a++)
      memcpy(Wn + (size_t)act[a] * nx, sh->cSo + (size_t)a * nx, (size_t)nx * sizeof(double));
    if (i + 1 < S) /* a_{i+1} = A_i a_i + c_i */
      for (int k = 0; k < nx; k++) Wn[ng * nx + k] += s->yend[k] - za[state_var(sh, i + 1) + k];
  }
  sh->work.evaluations++;
  if (st != RR_OK) return sh->status = st;
  /* the values at z are those of an evaluation there */
  memcpy(sh->zc, za, (size_t)sh->nvar * sizeof(double));
  sh->status = RR_OK;
  sh->level = 1;
  if ((st = rr__shooting_constraints_abs(sh, sh->zc, g)) != RR_OK) return st;
  if (sh->lift) rr__shooting_lift_limit_rows(sh, sh->zc, g);
  memcpy(gc, g, (size_t)sh->ncon * sizeof(double));
  memset(Jc, 0, (size_t)sh->ncon * ng * sizeof(double));
  rr_Condense cd = {sh, W, ng, Jc, gc};
  if ((st = rr__shooting_condense_rows(sh, sh->zc, &cd)) != RR_OK) return st;
  for (int r = 0; r < sh->r_term; r++) gc[r] = 0.0; /* continuity: eliminated */
  /* the lift's rows: the node joints' absolute angles */
  for (int i = 1; sh->lift && i < S; i++)
    for (int j = 0; j < sh->nj; j++) {
      int r = sh->ncon0 + (i - 1) * sh->nj + j;
      const double *Wi = W + (size_t)i * q * nx;
      for (int l = 0; l < ng; l++) Jc[(size_t)r * ng + l] = Wi[l * nx + 3 + j];
      gc[r] += Wi[ng * nx + 3 + j];
    }
  return RR_OK;
}

void rr_shooting_condensed_nodes(const rr_Shooting *sh, double *a, double *M) {
  const int nx = sh->nx, ng = sh->is0, q = ng + 1;
  memset(a, 0, (size_t)ng * sizeof(double));
  memset(M, 0, (size_t)ng * ng * sizeof(double));
  for (int l = 0; l < ng; l++) M[l * ng + l] = 1.0;
  for (int i = 1; i < sh->S; i++) {
    const double *Wi = sh->cW + (size_t)i * q * nx;
    const int j0 = state_var(sh, i);
    for (int k = 0; k < nx; k++) {
      a[j0 + k] = Wi[ng * nx + k];
      for (int l = 0; l < ng; l++) M[(size_t)(j0 + k) * ng + l] = Wi[l * nx + k];
    }
  }
}
