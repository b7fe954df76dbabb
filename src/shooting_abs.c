/* shooting_abs.c: the absolute transcription of a plan's multiple shooting
 * (Bock and Plitt): segment integrations with CVODES forward sensitivities,
 * and the objective, constraints and sparse Jacobian assembled from them,
 * all in the absolute node states. The lowest of the three shooting layers:
 * it calls neither shooting_lift.c nor the public face (shooting.c). See
 * shooting.h for the layout of variables and constraints. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "shooting_impl.h"

/* the local gait of segment i at z */
void rr__shooting_seg_gait(rr_Shooting *sh, int i, const double *z) {
  Segment *g = &sh->seg[i];
  double T = horizon(sh, z), h = T / sh->S;
  g->t0 = i * h;
  g->t1 = i + 1 == sh->S ? T : (i + 1) * h;
  if (!sh->schedule) {
    memcpy(&g->gp[0], z, sizeof(rr_GaitParams));
    g->gait = rr_gait_constant(&g->gp[0], sh->prob.phase0);
    return;
  }
  if (sh->single) {
    /* the whole schedule, its phases the integrals of omega */
    memcpy(g->gp, z, (size_t)sh->K * sizeof(rr_GaitParams));
    for (int k = 0; k < sh->K; k++) g->gt[k] = rr__schedule_time(k, sh->K, T);
    rr_Gait full = {sh->K, g->gt, g->gp, sh->prob.phase0, NULL, 0};
    g->gait = full;
    return;
  }
  memcpy(&g->gp[0], z + node_var(sh, i, 0), sizeof(rr_GaitParams));
  memcpy(&g->gp[1], z + node_var(sh, i + 1, 0), sizeof(rr_GaitParams));
  g->gt[0] = g->t0;
  g->gt[1] = g->t1;
  g->gait.nnodes = 2;
  g->gait.times = g->gt;
  g->gait.params = g->gp;
  g->gait.phase0 = i == 0 ? sh->prob.phase0 : z[phase_var(sh, i)];
  g->gait.node_phase = NULL;
  g->gait.phase_param = i > 0;
}

/* --- the initial state and its gait derivatives -------------------------------- */

rr_Status rr__shooting_initial_state(rr_Shooting *sh, const rr_Gait *g, double *y, double *dydp,
                                     int npl) {
  char err[256];
  const int nx = sh->nx, n = sh->n, nj = sh->nj;
  rr_Status st = rr_initial_state_data(sh->m, sh->d, g, 0.0, sh->prob.head,
                                       sh->prob.nominal_rates, y, err, sizeof err);
  if (st != RR_OK) {
    snprintf(sh->err, sizeof sh->err, "%s", err);
    return st;
  }
  if (!dydp) return RR_OK;
  memset(dydp, 0, (size_t)(npl * nx) * sizeof(double));
  if (sh->prob.nominal_rates == RR_RATES_ZERO) {
    /* joints on theta_s(0), rates theta_s_dot(0): the gait's own derivatives */
    if (!sh->compliant) return RR_OK; /* the prescribed state holds no joint */
    double *dth = sh->wk;
    rr_gait_reference_dp(g, 0.0, nj, dth, dth + nj * npl, NULL, NULL, NULL);
    for (int l = 0; l < npl; l++)
      for (int j = 0; j < nj; j++) {
        dydp[l * nx + 3 + j] = dth[j * npl + l];
        dydp[l * nx + n + 3 + j] = dth[nj * npl + j * npl + l];
      }
    return RR_OK;
  }
  /* momentum-free nominal rates depend on M at the initial shape: central
   * differences of this algebraic map (no integration, error ~1e-10) */
  double *yp = sh->wk, *ym = yp + nx;
  rr_GaitParams *gp = sh->gpw; /* (K) a single-shooting schedule has K nodes */
  rr_Gait gg = *g;
  memcpy(gp, g->params, (size_t)g->nnodes * sizeof(rr_GaitParams));
  gg.params = gp;
  for (int l = 0; l < npl && st == RR_OK; l++) {
    double *x = l < 4 * g->nnodes ? (double *)&gp[l / 4] + l % 4 : &gg.phase0;
    double x0 = *x, h = 1e-6 * fmax(1.0, fabs(x0));
    *x = x0 + h;
    st = rr_initial_state_data(sh->m, sh->d, &gg, 0.0, sh->prob.head, sh->prob.nominal_rates, yp,
                               err, sizeof err);
    *x = x0 - h;
    if (st == RR_OK)
      st = rr_initial_state_data(sh->m, sh->d, &gg, 0.0, sh->prob.head, sh->prob.nominal_rates,
                                 ym, err, sizeof err);
    *x = x0;
    for (int k = 0; k < nx && st == RR_OK; k++) dydp[l * nx + k] = (yp[k] - ym[k]) / (2 * h);
  }
  return st;
}

/* --- segment integration -------------------------------------------------------- */

/* Segment i from its ystart under its gait on thread tid, with ns
 * sensitivity directions seeded by S0 (ns x nx) and dp (ns x npl), their
 * end values into Sout (and the quadratures' into dq, may be NULL). */
void rr__shooting_integrate(rr_Shooting *sh, int i, int tid, int ns, const double *S0,
                            const double *dp, double *Sout, double *dq) {
  Segment *g = &sh->seg[i];
  Thread *th = &sh->th[tid];
  rr_SimStats st0;
  g->status = RR_OK;
  g->err[0] = '\0';
  rr_Status st = rr_sim_set_sensitivities(th->sim, ns, S0, dp, g->npl, sh->opt.sens_errcon);
  if (st == RR_OK) st = rr_sim_reset(th->sim, g->t0, g->ystart, &g->gait);
  if (st == RR_OK) st = rr_sim_advance(th->sim, g->t1, g->yend);
  if (st == RR_OK && ns > 0) st = rr_sim_get_sensitivities(th->sim, Sout);
  if (st == RR_OK && sh->quads) st = rr_sim_quadratures(th->sim, g->q, ns > 0 ? dq : NULL);
  if (st == RR_OK && sh->time_free) {
    st = rr_sim_rhs(th->sim, &g->gait, g->t1, g->yend, g->fend);
    if (st == RR_OK && i > 0) st = rr_sim_rhs(th->sim, &g->gait, g->t0, g->ystart, g->fstart);
  }
  if (st != RR_OK) {
    g->status = st;
    snprintf(g->err, sizeof g->err, "segment %d [%.6g, %.6g] s: %s", i, g->t0, g->t1,
             rr_sim_error(th->sim));
  }
  rr_sim_stats(th->sim, &st0);
  g->rhs = st0.rhs_evals + st0.tangent_evals;
}

/* segment i with the transcription's own directions: its start state's
 * (none for the first, whose start is x0(gait)) and its local parameters' */
static void run_segment(rr_Shooting *sh, int i, int tid, int sens) {
  Segment *g = &sh->seg[i];
  Thread *th = &sh->th[tid];
  const int nx = sh->nx, npl = g->npl;
  int ns = 0;
  if (sens) {
    ns = i == 0 ? npl : nx + npl;
    memset(th->S0, 0, (size_t)(ns * nx) * sizeof(double));
    memset(th->dp, 0, (size_t)(ns * npl) * sizeof(double));
    if (i == 0) {
      memcpy(th->S0, sh->x0dp, (size_t)(npl * nx) * sizeof(double));
    } else {
      for (int k = 0; k < nx; k++) th->S0[k * nx + k] = 1.0;
    }
    for (int l = 0; l < npl; l++) th->dp[(ns - npl + l) * npl + l] = 1.0;
  }
  rr__shooting_integrate(sh, i, tid, ns, th->S0, th->dp, g->S, g->dq);
}

void rr__shooting_load(rr_Shooting *sh, const double *z) {
  for (int i = 0; i < sh->S; i++) {
    rr__shooting_seg_gait(sh, i, z);
    if (i > 0) memcpy(sh->seg[i].ystart, z + state_var(sh, i), (size_t)sh->nx * sizeof(double));
  }
}

rr_Status rr__shooting_account(rr_Shooting *sh, int i, double T, rr_Status first) {
  const Segment *g = &sh->seg[i];
  sh->work.simulations += (g->t1 - g->t0) / T;
  sh->work.rhs_evaluations += g->rhs;
  if (first != RR_OK || g->status == RR_OK) return first;
  snprintf(sh->err, sizeof sh->err, "%s", g->err);
  return g->status;
}

static rr_Status evaluate(rr_Shooting *sh, const double *z, int level) {
  if (sh->level >= level && memcmp(sh->zc, z, (size_t)sh->nvar * sizeof(double)) == 0)
    return sh->status;
  rr__shooting_load(sh, z);
  sh->status = rr__shooting_initial_state(sh, &sh->seg[0].gait, sh->seg[0].ystart,
                             level >= 2 ? sh->x0dp : NULL, sh->seg[0].npl);
  if (sh->status == RR_OK) {
    int sens = level >= 2;
#ifdef _OPENMP
#pragma omp parallel for num_threads(sh->nthreads) schedule(dynamic, 1)
#endif
    for (int i = 0; i < sh->S; i++) {
#ifdef _OPENMP
      int tid = omp_get_thread_num();
#else
      int tid = 0;
#endif
      run_segment(sh, i, tid, sens);
    }
    for (int i = 0; i < sh->S; i++) sh->status = rr__shooting_account(sh, i, horizon(sh, z), sh->status);
    sh->work.evaluations++;
  }
  memcpy(sh->zc, z, (size_t)sh->nvar * sizeof(double));
  sh->level = level;
  return sh->status;
}

/* --- the terminal pose ------------------------------------------------------------ */

/* The target point's pose at the end state sS (under the last segment's gait)
 * and, when J is not NULL, its derivatives with respect to sS (3 x nx) and
 * to the last segment's local parameters Jp (3 x npl; prescribed drive). */
static rr_Status terminal_pose(rr_Shooting *sh, const double *z, const double *sS, double out[3],
                               double *J, double *Jp) {
  const rr_Model *m = sh->m;
  const int nx = sh->nx, n = sh->n, nj = sh->nj;
  const Segment *last = &sh->seg[sh->S - 1];
  double *th = sh->wk_pose, *dcomy = th + n;
  rr_state_coordinates(m, &last->gait, horizon(sh, z), sS, th);
  double head[3];
  rr_head_pose(m, th, head);
  if (J) memset(J, 0, (size_t)(3 * nx) * sizeof(double));
  if (Jp) memset(Jp, 0, (size_t)(3 * last->npl) * sizeof(double));
  rr_Status st = rr__kin_positions(m, sh->d, th);
  if (st != RR_OK) {
    snprintf(sh->err, sizeof sh->err, "terminal state: %s", rr_data_error(sh->d));
    return st;
  }
  if (J) /* the heading, and the head position: T_v = d(head)/d(theta_v) */
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) J[r * nx + c] = sh->d->Tv[3 * r + c];
  out[0] = head[0];
  out[1] = head[1];
  out[2] = head[2];
  if (sh->prob.target.point == RR_TARGET_HEAD) return RR_OK;
  /* centre of mass: com = sum m_k c_k / M, d com = sum m_k G_k[0:2] / M */
  double com[2];
  rr_center_of_mass(m, sh->d, th, com);
  out[0] = com[0];
  out[1] = com[1];
  if (!J) return RR_OK;
  double *G = sh->d->Gk, M = rr_model_total_mass(m), *dcom = sh->d->v4;
  memset(dcom, 0, (size_t)n * sizeof(double));
  memset(dcomy, 0, (size_t)n * sizeof(double));
  for (int k = 0; k < m->N; k++) {
    if ((st = rr_influence(m, sh->d, th, k, G, NULL)) != RR_OK) return st;
    for (int c = 0; c < n; c++) {
      dcom[c] += m->m[k] * G[c] / M;
      dcomy[c] += m->m[k] * G[n + c] / M;
    }
  }
  for (int c = 0; c < 3; c++) {
    J[0 * nx + c] = dcom[c];
    J[1 * nx + c] = dcomy[c];
  }
  if (sh->compliant) {
    for (int c = 3; c < n; c++) {
      J[0 * nx + c] = dcom[c];
      J[1 * nx + c] = dcomy[c];
    }
    return RR_OK;
  }
  /* prescribed: the joints are theta_s(T; p) */
  int npl = last->npl;
  double *dref = sh->wk;
  rr_gait_reference_dp(&last->gait, horizon(sh, z), nj, dref, NULL, NULL, NULL, NULL);
  for (int l = 0; l < npl; l++)
    for (int j = 0; j < nj; j++) {
      Jp[0 * npl + l] += dcom[3 + j] * dref[j * npl + l];
      Jp[1 * npl + l] += dcomy[3 + j] * dref[j * npl + l];
    }
  return RR_OK;
}


/* --- bounds ------------------------------------------------------------------------------ */

void rr__shooting_bounds_abs(const rr_Shooting *sh, double *zl, double *zu, double *gl,
                             double *gu) {
  const rr_PlanOptions *o = &sh->opt;
  const int nx = sh->nx, n = sh->n, nj = sh->nj;
  for (int v = 0; v < sh->nvar; v++) {
    zl[v] = -BIG;
    zu[v] = BIG;
  }
  for (int node = 0; node < sh->K; node++)
    for (int k = 0; k < 4; k++) {
      zl[node_var(sh, node, k)] = o->bounds[k][0];
      zu[node_var(sh, node, k)] = o->bounds[k][1];
    }
  if (sh->iT >= 0) {
    zl[sh->iT] = o->horizon_bounds[0];
    zu[sh->iT] = o->horizon_bounds[1];
  }
  for (int i = 1; i < sh->S; i++) {
    double *lo = zl + state_var(sh, i), *hi = zu + state_var(sh, i);
    if (rr_model_nominal(sh->m) == RR_NOMINAL_RPR) lo[1] = 10.0 * rr_model_singular_distance(sh->m);
    if (sh->compliant)
      for (int j = 0; j < nj; j++) {
        lo[3 + j] = -o->joint_limit;
        hi[3 + j] = o->joint_limit;
      }
    (void)n;
    (void)nx;
  }
  for (int r = 0; r < sh->r_term; r++) gl[r] = gu[r] = 0.0;
  /* the terminal box keeps half the tolerance in reserve for the verification */
  int npos = 0;
  for (int a = 0; a < sh->nterm; a++) npos += sh->term[a] < 2;
  for (int a = 0; a < sh->nterm; a++) {
    int c = sh->term[a];
    double tgt = sh->prob.target.pose[c], tol = 0;
    if (o->terminal == RR_TERMINAL_BOX)
      tol = 0.5 * (c < 2 ? sh->prob.target.tol_position / sqrt((double)npos)
                         : sh->prob.target.tol_heading);
    gl[sh->r_term + a] = tgt - tol;
    gu[sh->r_term + a] = tgt + tol;
  }
  for (int r = sh->r_phase; r < sh->r_amp; r++) gl[r] = gu[r] = 0.0;
  for (int r = sh->r_amp; r < sh->r_qend; r++) {
    gl[r] = -BIG;
    gu[r] = o->joint_limit;
  }
  for (int r = sh->r_qend; r < sh->r_torque; r++) {
    gl[r] = -o->joint_limit;
    gu[r] = o->joint_limit;
  }
  for (int r = sh->r_torque; r < sh->ncon0; r++) {
    gl[r] = -o->torque_limit;
    gu[r] = o->torque_limit;
  }
}

/* --- values ---------------------------------------------------------------------------------- */

rr_Status rr__shooting_objective_abs(rr_Shooting *sh, const double *z, double *f) {
  if (sh->opt.objective == RR_OBJECTIVE_TIME) {
    *f = z[sh->iT];
    return RR_OK;
  }
  if (sh->opt.objective == RR_OBJECTIVE_NONE) {
    *f = 0.0;
    return RR_OK;
  }
  rr_Status st = evaluate(sh, z, 1);
  if (st != RR_OK) return st;
  int k = sh->opt.objective == RR_OBJECTIVE_EFFORT ? RR_QUAD_EFFORT : RR_QUAD_ENERGY;
  double s = 0;
  for (int i = 0; i < sh->S; i++) s += sh->seg[i].q[k];
  *f = s;
  return RR_OK;
}

rr_Status rr__shooting_gradient_abs(rr_Shooting *sh, const double *z, double *grad) {
  memset(grad, 0, (size_t)sh->nvar * sizeof(double));
  if (sh->opt.objective == RR_OBJECTIVE_TIME) {
    grad[sh->iT] = 1.0;
    return RR_OK;
  }
  if (sh->opt.objective == RR_OBJECTIVE_NONE) return RR_OK;
  rr_Status st = evaluate(sh, z, 2);
  if (st != RR_OK) return st;
  int k = sh->opt.objective == RR_OBJECTIVE_EFFORT ? RR_QUAD_EFFORT : RR_QUAD_ENERGY;
  for (int i = 0; i < sh->S; i++) {
    const Segment *g = &sh->seg[i];
    int nsx = i == 0 ? 0 : sh->nx; /* state directions first */
    for (int c = 0; c < nsx; c++) grad[state_var(sh, i) + c] += g->dq[c * RR_NQUAD + k];
    for (int l = 0; l < g->npl; l++)
      if (g->map[l] >= 0) grad[g->map[l]] += g->dq[(nsx + l) * RR_NQUAD + k];
  }
  return RR_OK;
}

/* node torques tau_j = K (theta_s - q) + D (theta_s_dot - q_dot) at node i
 * (1..S) under the gait of segment i-1 */
static void node_torques(const rr_Shooting *sh, const double *z, int i, double *tau,
                         double *ref) {
  const Segment *g = &sh->seg[i - 1];
  const int nj = sh->nj, n = sh->n;
  const double *s = i < sh->S ? z + state_var(sh, i) : g->yend, *K = rr_model_stiffness(sh->m),
               *D = rr_model_damping(sh->m);
  rr_gait_reference(&g->gait, g->t1, nj, ref, ref + nj, ref + 2 * nj);
  for (int j = 0; j < nj; j++)
    tau[j] = K[j] * (ref[j] - s[3 + j]) + D[j] * (ref[nj + j] - s[n + 3 + j]);
}

rr_Status rr__shooting_constraints_abs(rr_Shooting *sh, const double *z, double *g) {
  rr_Status st = evaluate(sh, z, 1);
  if (st != RR_OK) return st;
  const int nx = sh->nx, S = sh->S;
  for (int i = 0; i + 1 < S; i++) {
    const double *next = z + state_var(sh, i + 1);
    for (int k = 0; k < nx; k++) g[i * nx + k] = sh->seg[i].yend[k] - next[k];
  }
  const double *yend = sh->seg[S - 1].yend;
  double pose[3];
  if ((st = terminal_pose(sh, z, yend, pose, NULL, NULL)) != RR_OK) return st;
  for (int a = 0; a < sh->nterm; a++) g[sh->r_term + a] = pose[sh->term[a]];
  double h = horizon(sh, z) / S;
  for (int i = 0; sh->schedule && !sh->single && i < S; i++) {
    double psi0 = i == 0 ? sh->prob.phase0 : z[phase_var(sh, i)];
    g[sh->r_phase + i] = z[phase_var(sh, i + 1)] - psi0 -
                         0.5 * h * (z[node_var(sh, i, 1)] + z[node_var(sh, i + 1, 1)]);
  }
  for (int node = 0; node < sh->nnodes_amp; node++) {
    double A = z[node_var(sh, node, 0)], gam = z[node_var(sh, node, 3)];
    g[sh->r_amp + 2 * node] = A + gam;
    g[sh->r_amp + 2 * node + 1] = A - gam;
  }
  for (int j = 0; j < sh->r_torque - sh->r_qend; j++) g[sh->r_qend + j] = yend[3 + j];
  if (sh->ncon0 > sh->r_torque) {
    double *ref = sh->wk;
    for (int i = 1; i <= S; i++) node_torques(sh, z, i, g + sh->r_torque + (i - 1) * sh->nj, ref);
  }
  return RR_OK;
}

/* --- the sparse Jacobian ------------------------------------------------------------------------
 * One walk over the blocks records the structure (values == NULL) or the
 * values, always in the same order. */

typedef struct Emit {
  int *row, *col;
  double *val;
  int k;
  const rr_Condense *cond; /* condensing (rr__shooting_condense_rows), or NULL */
} Emit;

static void condense(const rr_Condense *cd, int r, int c, double v);

static void emit(Emit *e, int r, int c, double v) {
  if (e->cond) {
    condense(e->cond, r, c, v);
    return;
  }
  if (e->row) {
    e->row[e->k] = r;
    e->col[e->k] = c;
  }
  if (e->val) e->val[e->k] = v;
  e->k++;
}

/* d y_end / dT of segment i: t_i = i T / S moves both of its ends */
static double end_dT(const rr_Shooting *sh, const Segment *g, int i, int k) {
  const int nx = sh->nx, S = sh->S;
  double v = g->fend[k] * (i + 1) / S;
  if (i > 0)
    for (int c = 0; c < nx; c++) v -= g->S[c * nx + k] * g->fstart[c] * i / S;
  return v;
}

/* A row that depends on the last segment's end state through c . y_end, and
 * directly on its local gait parameters (cp, may be NULL) and on T (cT):
 * the chain rule through the end sensitivities. */
static void emit_end_row(rr_Shooting *sh, Emit *e, int r, const double *c, const double *cp,
                         double cT) {
  const int nx = sh->nx, S = sh->S;
  const Segment *g = &sh->seg[S - 1];
  const int nsx = S == 1 ? 0 : nx, values = e->val != NULL;
  if (e->cond) { /* on the end state itself, and the gait directly */
    for (int k = 0; k < nx; k++) emit(e, r, sh->nvar + k, c[k]);
    for (int l = 0; cp && l < g->npl; l++)
      if (g->map[l] >= 0) emit(e, r, g->map[l], cp[l]);
    return;
  }
  for (int l = 0; l < g->npl; l++) {
    if (g->map[l] < 0) continue;
    double v = cp ? cp[l] : 0;
    for (int k = 0; values && k < nx; k++) v += c[k] * g->S[(nsx + l) * nx + k];
    emit(e, r, g->map[l], values ? v : 0);
  }
  for (int a = 0; a < nsx; a++) {
    double v = 0;
    for (int k = 0; values && k < nx; k++) v += c[k] * g->S[a * nx + k];
    emit(e, r, state_var(sh, S - 1) + a, values ? v : 0);
  }
  if (sh->iT >= 0) {
    double v = cT;
    for (int k = 0; values && k < nx; k++) v += c[k] * end_dT(sh, g, S - 1, k);
    emit(e, r, sh->iT, values ? v : 0);
  }
}

static rr_Status jacobian_walk(rr_Shooting *sh, const double *z, Emit *e) {
  const int nx = sh->nx, S = sh->S, n = sh->n, nj = sh->nj;
  const int values = e->val != NULL || e->cond != NULL;
  rr_Status st = RR_OK;
  double T = values && z ? horizon(sh, z) : sh->opt.horizon;
  const Segment *last = &sh->seg[S - 1];
  /* scratch: c (nx), cp (npl), the terminal Jacobians, the reference at T */
  const int ml = sh->maxl;
  double *c = sh->wk_walk;
  double *cp = c + nx, *J = cp + 2 * ml, *Jp = J + 3 * nx, *dref = Jp + 3 * ml;
  double *ref = dref + 2 * nj * ml;
  (void)n;

  /* continuity: d y_end / d (gait, s_i), -I on s_{i+1}, d / dT (condensing
   * eliminates these rows) */
  for (int i = 0; i + 1 < S && !e->cond; i++) {
    const Segment *g = &sh->seg[i];
    int r0 = i * nx, nsx = i == 0 ? 0 : nx;
    for (int l = 0; l < g->npl; l++) {
      if (g->map[l] < 0) continue;
      for (int k = 0; k < nx; k++) emit(e, r0 + k, g->map[l], values ? g->S[(nsx + l) * nx + k] : 0);
    }
    for (int a = 0; a < nsx; a++)
      for (int k = 0; k < nx; k++) emit(e, r0 + k, state_var(sh, i) + a, values ? g->S[a * nx + k] : 0);
    for (int k = 0; k < nx; k++) emit(e, r0 + k, state_var(sh, i + 1) + k, -1.0);
    if (sh->iT >= 0)
      for (int k = 0; k < nx; k++) emit(e, r0 + k, sh->iT, values ? end_dT(sh, g, i, k) : 0);
  }
  /* the terminal pose of the end state */
  double pose[3];
  memset(J, 0, (size_t)(3 * nx) * sizeof(double));
  memset(Jp, 0, (size_t)(3 * ml) * sizeof(double));
  if (values) st = terminal_pose(sh, z, last->yend, pose, J, Jp);
  int prescribed_com = !sh->compliant && sh->prob.target.point == RR_TARGET_COM;
  for (int a = 0; a < sh->nterm; a++)
    emit_end_row(sh, e, sh->r_term + a, J + sh->term[a] * nx,
                 prescribed_com ? Jp + sh->term[a] * last->npl : NULL, 0.0);
  /* phase continuity of a schedule */
  double h = T / S;
  for (int i = 0; sh->schedule && !sh->single && i < S; i++) {
    int r = sh->r_phase + i;
    emit(e, r, phase_var(sh, i + 1), 1.0);
    if (i > 0) emit(e, r, phase_var(sh, i), -1.0);
    emit(e, r, node_var(sh, i, 1), -0.5 * h);
    emit(e, r, node_var(sh, i + 1, 1), -0.5 * h);
  }
  /* |A| + |gamma| <= q_max */
  for (int node = 0; node < sh->nnodes_amp; node++) {
    int r = sh->r_amp + 2 * node;
    emit(e, r, node_var(sh, node, 0), 1.0);
    emit(e, r, node_var(sh, node, 3), 1.0);
    emit(e, r + 1, node_var(sh, node, 0), 1.0);
    emit(e, r + 1, node_var(sh, node, 3), -1.0);
  }
  /* the joint limit at the end state */
  for (int j = 0; j < sh->r_torque - sh->r_qend; j++) {
    memset(c, 0, (size_t)nx * sizeof(double));
    c[3 + j] = 1.0;
    emit_end_row(sh, e, sh->r_qend + j, c, NULL, 0.0);
  }
  /* node torques tau_j = K (theta_s - q) + D (theta_s_dot - q_dot) */
  if (sh->ncon0 > sh->r_torque) {
    const double *K = rr_model_stiffness(sh->m), *D = rr_model_damping(sh->m);
    for (int i = 1; i <= S; i++) {
      const Segment *g = &sh->seg[i - 1];
      int npl = g->npl;
      if (values) {
        rr_gait_reference_dp(&g->gait, g->t1, nj, dref, dref + nj * npl, NULL, NULL, NULL);
        rr_gait_reference(&g->gait, g->t1, nj, ref, ref + nj, ref + 2 * nj);
      }
      for (int j = 0; j < nj; j++) {
        int r = sh->r_torque + (i - 1) * nj + j;
        for (int l = 0; l < npl; l++)
          cp[l] = values ? K[j] * dref[j * npl + l] + D[j] * dref[nj * npl + j * npl + l] : 0;
        double cT = values ? (K[j] * ref[nj + j] + D[j] * ref[2 * nj + j]) * i / S : 0;
        if (i == S) {
          memset(c, 0, (size_t)nx * sizeof(double));
          c[3 + j] = -K[j];
          c[sh->n + 3 + j] = -D[j];
          emit_end_row(sh, e, r, c, cp, cT);
          continue;
        }
        emit(e, r, state_var(sh, i) + 3 + j, -K[j]);
        emit(e, r, state_var(sh, i) + sh->n + 3 + j, -D[j]);
        for (int l = 0; l < npl; l++)
          if (g->map[l] >= 0) emit(e, r, g->map[l], cp[l]);
        if (sh->iT >= 0) emit(e, r, sh->iT, cT);
      }
    }
  }
  return st;
}

/* One row entry v = d g_r / d (column c) condensed: a column of z (a
 * gait variable, or node state s_i's component), or nvar + k for the end
 * state's component k. */
static void condense(const rr_Condense *cd, int r, int c, double v) {
  const rr_Shooting *sh = cd->sh;
  const int nx = sh->nx, ng = cd->ngait, q = ng + 1;
  double *Jr = cd->Jc + (size_t)r * ng;
  if (c < ng) {
    Jr[c] += v;
    return;
  }
  int node, k;
  if (c >= sh->nvar) node = sh->S, k = c - sh->nvar;
  else node = (c - sh->is0) / nx + 1, k = (c - sh->is0) % nx;
  const double *W = cd->W + (size_t)node * q * nx;
  for (int l = 0; l < ng; l++) Jr[l] += v * W[l * nx + k];
  cd->gc[r] += v * W[ng * nx + k];
}

rr_Status rr__shooting_condense_rows(rr_Shooting *sh, const double *z, const rr_Condense *cd) {
  Emit e = {NULL, NULL, NULL, 0, cd};
  return jacobian_walk(sh, z, &e);
}

int rr__shooting_nnz_abs(rr_Shooting *sh) {
  Emit e = {NULL, NULL, NULL, 0, NULL};
  jacobian_walk(sh, NULL, &e);
  return e.k;
}

void rr__shooting_structure_abs(rr_Shooting *sh, int *row, int *col) {
  Emit e = {row, col, NULL, 0, NULL};
  jacobian_walk(sh, NULL, &e);
}

rr_Status rr__shooting_jacobian_abs(rr_Shooting *sh, const double *z, double *values) {
  rr_Status st = evaluate(sh, z, 2);
  if (st != RR_OK) return st;
  Emit e = {NULL, NULL, values, 0, NULL};
  return jacobian_walk(sh, z, &e);
}


rr_Status rr__shooting_guess_abs(rr_Shooting *sh, const rr_GaitParams *params, int nnodes,
                                 double T, double *z) {
  const int S = sh->S, nx = sh->nx, K = sh->K;
  memset(z, 0, (size_t)sh->nvar * sizeof(double));
  if (sh->iT >= 0) z[sh->iT] = T;
  rr_GaitParams *nodes = calloc((size_t)K, sizeof(rr_GaitParams));
  double *times = malloc((size_t)(2 * K + S + 1) * sizeof(double));
  double *phases = times ? times + K : NULL, *seg_t = times ? phases + K : NULL;
  if (!nodes || !times) {
    free(nodes);
    free(times);
    return RR_ERR_MEMORY;
  }
  /* a guess of another node count maps by time: the nearest of its nodes */
  for (int i = 0; i < K; i++) {
    nodes[i] = params[rr__schedule_nearest(i, K, nnodes)];
    times[i] = rr__schedule_time(i, K, T);
  }
  for (int i = 0; i <= S; i++) seg_t[i] = i == S ? T : i * T / S;
  rr_Gait g = rr_gait_constant(&nodes[0], sh->prob.phase0);
  if (sh->schedule) {
    rr_Gait gs = {K, times, nodes, sh->prob.phase0, NULL, 0};
    g = gs;
    rr_gait_node_phases(&g, phases);
    for (int i = 0; i < K; i++) memcpy(z + node_var(sh, i, 0), &nodes[i], sizeof(rr_GaitParams));
    for (int i = 1; !sh->single && i <= S; i++) z[phase_var(sh, i)] = phases[i];
  } else {
    memcpy(z, &nodes[0], sizeof(rr_GaitParams));
  }
  /* node states from one simulation of the guess */
  double *y = malloc((size_t)nx * sizeof(double));
  rr_Sim *sim = sh->th[0].sim;
  rr_Status st = y ? rr__shooting_initial_state(sh, &g, y, NULL, 0) : RR_ERR_MEMORY;
  if (st == RR_OK) st = rr_sim_set_sensitivities(sim, 0, NULL, NULL, 0, 0);
  if (st == RR_OK) st = rr_sim_reset(sim, 0.0, y, &g);
  for (int i = 1; i < S && st == RR_OK; i++) {
    st = rr_sim_advance(sim, seg_t[i], y);
    if (st == RR_OK) memcpy(z + state_var(sh, i), y, (size_t)nx * sizeof(double));
  }
  if (st != RR_OK && sh->err[0] == '\0')
    snprintf(sh->err, sizeof sh->err, "initial guess: %s", rr_sim_error(sim));
  if (st == RR_OK) {
    rr_SimStats ss;
    rr_sim_stats(sim, &ss);
    /* the part of the horizon simulated: to the last interior node (none
     * with single shooting, where no node state is needed) */
    sh->work.simulations += S > 1 ? seg_t[S - 1] / T : 0.0;
    sh->work.rhs_evaluations += ss.rhs_evals + ss.tangent_evals;
  }
  free(y);
  free(nodes);
  free(times);
  return st;
}


