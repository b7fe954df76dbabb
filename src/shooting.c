/* shooting.c: the public face of the shooting transcription (shooting.h):
 * creation and the layout of z, then every rr_shooting_* evaluation, which
 * runs the absolute transcription (shooting_abs.c) directly or through the
 * lift of the node joints (shooting_lift.c); the condensed Gauss-Newton
 * linearization is shooting_condense.c's. Dependencies point one way:
 * this file -> shooting_condense.c -> shooting_lift.c -> shooting_abs.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shooting_impl.h"

static void seg_layout(rr_Shooting *sh, int i) {
  Segment *g = &sh->seg[i];
  if (!sh->schedule || sh->single) {
    g->npl = 4 * sh->K;
    for (int k = 0; k < g->npl; k++) g->map[k] = k;
    return;
  }
  g->npl = i == 0 ? 8 : 9;
  for (int k = 0; k < 4; k++) {
    g->map[k] = node_var(sh, i, k);
    g->map[4 + k] = node_var(sh, i + 1, k);
  }
  if (i > 0) g->map[8] = phase_var(sh, i);
}


/* --- creation ------------------------------------------------------------------------ */

rr_Shooting *rr_shooting_create(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                int threads, char *err, size_t errlen) {
  rr_Shooting *sh = calloc(1, sizeof *sh);
  if (!sh) goto oom;
  sh->m = prob->model;
  sh->prob = *prob;
  sh->opt = *opt;
  sh->S = opt->segments;
  sh->nx = rr_model_nstates(sh->m);
  sh->n = rr_model_ncoords(sh->m);
  sh->nj = rr_model_njoints(sh->m);
  sh->schedule = opt->mode == RR_PLAN_SCHEDULE;
  sh->single = sh->schedule && sh->S == 1;
  sh->K = rr__schedule_nodes(opt);
  sh->maxl = !sh->schedule || sh->single ? 4 * sh->K : 9;
  sh->time_free = opt->objective == RR_OBJECTIVE_TIME;
  sh->quads = opt->objective == RR_OBJECTIVE_EFFORT || opt->objective == RR_OBJECTIVE_ENERGY;
  sh->compliant = rr_model_drive(sh->m) == RR_DRIVE_COMPLIANT;
  sh->ngp = !sh->schedule ? 4 : sh->single ? 4 * sh->K : 4 * (sh->S + 1) + sh->S;
  sh->iT = sh->time_free ? sh->ngp : -1;
  sh->is0 = sh->ngp + (sh->time_free ? 1 : 0);
  sh->nvar = sh->is0 + (sh->S - 1) * sh->nx; /* the end state is not a variable */
  for (int a = 0; a < 3; a++)
    if (!isnan(prob->target.pose[a])) sh->term[sh->nterm++] = a;
  sh->nnodes_amp = sh->K;
  sh->r_term = (sh->S - 1) * sh->nx;
  sh->r_phase = sh->r_term + sh->nterm;
  sh->r_amp = sh->r_phase + (sh->schedule && !sh->single ? sh->S : 0);
  sh->r_qend = sh->r_amp + 2 * sh->nnodes_amp;
  sh->r_torque = sh->r_qend + (sh->compliant ? sh->nj : 0);
  int ntorque = (sh->compliant && opt->torque_limit > 0) ? sh->S * sh->nj : 0;
  sh->ncon0 = sh->r_torque + ntorque;
  /* the lift (shooting_lift.c), but not with a free horizon: there a step in
   * T slides every lifted node along the reference's oscillation, and Ipopt
   * lost plans it had reached (results/BENCHMARKS.md) */
  sh->lift = sh->compliant && sh->S > 1 && !sh->time_free;
  sh->ncon = sh->ncon0 + (sh->lift ? (sh->S - 1) * sh->nj : 0);

  sh->nthreads = threads < 1 ? 1 : threads;
  if (sh->nthreads > sh->S) sh->nthreads = sh->S;
  sh->seg = calloc((size_t)sh->S, sizeof(Segment));
  sh->th = calloc((size_t)sh->nthreads, sizeof(Thread));
  sh->d = rr_data_create(sh->m);
  sh->zc = calloc((size_t)sh->nvar, sizeof(double));
  sh->differences = opt->derivatives == RR_DERIVATIVES_DIFFERENCES;
  sh->zd = calloc((size_t)sh->nvar, sizeof(double));
  sh->x0dp = calloc((size_t)sh->maxl * (size_t)sh->nx, sizeof(double));
  {
    /* the evaluation scratch, one block sized here only:
     *   wk       used one at a time: the initial state's derivatives (2 nj ml,
     *            or yp, ym: 2 nx), the prescribed terminal pose's reference
     *            derivatives (nj ml), the node torques' reference (3 nj)
     *   wk_walk  the Jacobian walk, which calls the terminal pose: c (nx),
     *            cp (2 ml), J (3 nx), Jp (3 ml), dref (2 nj ml), ref (3 nj)
     *   wk_pose  the terminal pose: theta (n), d com_y / d theta (n)
     *   lw       the lift's reference at a node and its derivatives (2 nj + 2 nj ml) */
    const size_t nxs = (size_t)sh->nx, n = (size_t)sh->n, nj = (size_t)sh->nj;
    const size_t ml = (size_t)sh->maxl;
    size_t nwk = 2 * nj * ml;
    if (nwk < 2 * nxs) nwk = 2 * nxs;
    if (nwk < 3 * nj) nwk = 3 * nj;
    const size_t nwalk = 4 * nxs + 5 * ml + 2 * nj * ml + 3 * nj, npose = 2 * n;
    const size_t nlw = sh->lift ? 2 * nj + 2 * nj * ml : 0;
    sh->wk = calloc(nwk + nwalk + npose + nlw, sizeof(double));
    sh->wk_walk = sh->wk ? sh->wk + nwk : NULL;
    sh->wk_pose = sh->wk ? sh->wk_walk + nwalk : NULL;
    sh->lw = sh->wk && sh->lift ? sh->wk_pose + npose : NULL;
    /* a single-shooting schedule's K nodes, perturbed for the initial state */
    sh->gpw = calloc((size_t)(sh->K > 2 ? sh->K : 2), sizeof(rr_GaitParams));
  }
  if (!sh->seg || !sh->th || !sh->d || !sh->zc || !sh->x0dp || !sh->zd || !sh->wk || !sh->gpw)
    goto oom;
  const size_t nx = (size_t)sh->nx, ml = (size_t)sh->maxl, nd = nx + ml;
  const size_t ng = (size_t)(sh->K > 2 ? sh->K : 2);
  for (int i = 0; i < sh->S; i++) {
    Segment *g = &sh->seg[i];
    g->map = calloc(ml, sizeof(int));
    g->gp = calloc(ng, sizeof(rr_GaitParams));
    g->gt = calloc(ng, sizeof(double));
    g->ystart = calloc(4 * nx + nd * nx + nd * RR_NQUAD, sizeof(double));
    if (!g->map || !g->gp || !g->gt || !g->ystart) goto oom;
    seg_layout(sh, i);
    g->yend = g->ystart + nx;
    g->fstart = g->yend + nx;
    g->fend = g->fstart + nx;
    g->S = g->fend + nx;
    g->dq = g->S + nd * nx;
  }
  /* the problem's integrator (simulation.*: method, linear solver, step
   * limits; max_steps per segment) at the tolerances of iterating */
  rr_SimOptions so = prob->sim ? *prob->sim : rr_default_sim_options();
  so.rtol = opt->rtol;
  so.atol = opt->atol;
  for (int t = 0; t < sh->nthreads; t++) {
    Thread *th = &sh->th[t];
    th->sim = rr_sim_create(sh->m, &so, err, errlen);
    if (!th->sim) {
      rr_shooting_destroy(sh);
      return NULL;
    }
    rr_sim_set_energy_smoothing(th->sim, opt->energy_smoothing);
    /* nothing else reads them: a reach or time plan's sensitivity runs would
     * otherwise spend a third of their tangent directions on the quadratures' */
    rr_sim_set_quadratures(th->sim, sh->quads);
    th->S0 = calloc(nd * nx + nd * ml, sizeof(double));
    if (!th->S0) goto oom;
    th->dp = th->S0 + nd * nx;
  }
  sh->nnz0 = sh->nnz = rr__shooting_nnz_abs(sh);
  if (sh->lift && !rr__shooting_lift_create(sh)) goto oom;
  sh->condense = rr__shooting_condense_choice(sh);
  if (sh->condense) {
    const size_t q = (size_t)sh->is0 + 1;
    sh->cW = malloc(((size_t)(sh->S + 1) * q * nx + q * ml + 2 * q * nx) * sizeof(double));
    sh->cact = malloc(q * sizeof(int));
    if (!sh->cW || !sh->cact) goto oom;
    sh->cdp = sh->cW + (size_t)(sh->S + 1) * q * nx;
    sh->cS0 = sh->cdp + q * ml;
    sh->cSo = sh->cS0 + q * nx;
  }
  if (sh->differences) { /* the baseline's scratch: the structure, two constraint vectors */
    sh->drow = malloc(2 * (size_t)(sh->nnz > 0 ? sh->nnz : 1) * sizeof(int));
    sh->gd = malloc(2 * (size_t)(sh->ncon > 0 ? sh->ncon : 1) * sizeof(double));
    if (!sh->drow || !sh->gd) goto oom;
    rr_shooting_jacobian_structure(sh, sh->drow, sh->drow + sh->nnz);
  }
  return sh;
oom:
  if (err) snprintf(err, errlen, "out of memory");
  rr_shooting_destroy(sh);
  return NULL;
}

void rr_shooting_destroy(rr_Shooting *sh) {
  if (!sh) return;
  for (int i = 0; sh->seg && i < sh->S; i++) {
    free(sh->seg[i].ystart);
    free(sh->seg[i].map);
    free(sh->seg[i].gp);
    free(sh->seg[i].gt);
  }
  for (int t = 0; sh->th && t < sh->nthreads; t++) {
    rr_sim_destroy(sh->th[t].sim);
    free(sh->th[t].S0);
  }
  free(sh->seg);
  free(sh->th);
  rr_data_destroy(sh->d);
  free(sh->zc);
  free(sh->zd);
  free(sh->gd);
  free(sh->drow);
  free(sh->x0dp);
  free(sh->dep);
  free(sh->D);
  free(sh->za);
  free(sh->ja);
  free(sh->lrow);
  free(sh->pos0);
  free(sh->prod_src);
  free(sh->wk);
  free(sh->gpw);
  free(sh->cW);
  free(sh->cact);
  free(sh);
}

rr_Status rr_shooting_set_accuracy(rr_Shooting *sh, double rtol, double atol, int errcon) {
  for (int t = 0; t < sh->nthreads; t++) {
    rr_Status st = rr_sim_set_tolerances(sh->th[t].sim, rtol, atol);
    if (st != RR_OK) return st;
    rr_sim_set_quadrature_errcon(sh->th[t].sim, errcon);
  }
  sh->opt.sens_errcon = errcon;
  sh->level = 0; /* the cached evaluation was at other tolerances */
  return RR_OK;
}

void rr_shooting_set_interrupt(rr_Shooting *sh, const volatile sig_atomic_t *flag) {
  sh->interrupt = flag;
  for (int t = 0; t < sh->nthreads; t++) rr_sim_set_interrupt(sh->th[t].sim, flag);
}

int rr_shooting_nvar(const rr_Shooting *sh) { return sh->nvar; }
int rr_shooting_ncon(const rr_Shooting *sh) { return sh->ncon; }
int rr_shooting_nnz(const rr_Shooting *sh) { return sh->nnz; }
int rr_shooting_ngait(const rr_Shooting *sh) { return sh->is0; }
int rr_shooting_differences(const rr_Shooting *sh) { return sh->differences; }
const char *rr_shooting_error(const rr_Shooting *sh) { return sh->err; }
void rr_shooting_work(const rr_Shooting *sh, rr_ShootingWork *w) { *w = sh->work; }

int rr_shooting_terminal(const rr_Shooting *sh, int *first, int comp[3]) {
  *first = sh->r_term;
  for (int a = 0; a < sh->nterm; a++) comp[a] = sh->term[a];
  return sh->nterm;
}

void rr_shooting_set_target(rr_Shooting *sh, const double pose[3]) {
  for (int a = 0; a < sh->nterm; a++) sh->prob.target.pose[sh->term[a]] = pose[sh->term[a]];
}

/* --- the finite-difference baseline ------------------------------------------------
 * Central differences of plain integrations, h = rtol^(1/3) max(1, |z_j|):
 * the step that balances the truncation error (h^2) against the
 * integration noise (rtol / h). For comparison with the sensitivities. */

static double fd_step(const rr_Shooting *sh, double zj) {
  return cbrt(sh->opt.rtol) * fmax(1.0, fabs(zj));
}

static rr_Status gradient_differences(rr_Shooting *sh, const double *z, double *grad) {
  memcpy(sh->zd, z, (size_t)sh->nvar * sizeof(double));
  for (int j = 0; j < sh->nvar; j++) {
    double h = fd_step(sh, z[j]), fp, fm;
    sh->zd[j] = z[j] + h;
    rr_Status st = rr_shooting_objective(sh, sh->zd, &fp);
    sh->zd[j] = z[j] - h;
    if (st == RR_OK) st = rr_shooting_objective(sh, sh->zd, &fm);
    sh->zd[j] = z[j];
    if (st != RR_OK) return st;
    grad[j] = (fp - fm) / (2 * h);
  }
  return RR_OK;
}


static rr_Status jacobian_differences(rr_Shooting *sh, const double *z, double *values) {
  const int n = sh->nvar, m = sh->ncon, nnz = sh->nnz;
  const int *row = sh->drow, *col = sh->drow + nnz; /* the structure, from creation */
  double *gp = sh->gd, *gm = gp + m;
  memcpy(sh->zd, z, (size_t)n * sizeof(double));
  memset(values, 0, (size_t)nnz * sizeof(double));
  rr_Status st = RR_OK;
  for (int j = 0; j < n && st == RR_OK; j++) {
    double h = fd_step(sh, z[j]);
    sh->zd[j] = z[j] + h;
    st = rr_shooting_constraints(sh, sh->zd, gp);
    sh->zd[j] = z[j] - h;
    if (st == RR_OK) st = rr_shooting_constraints(sh, sh->zd, gm);
    sh->zd[j] = z[j];
    /* each (row, col) once: duplicates in the structure hold 0 beyond the first */
    for (int k = 0; k < nnz && st == RR_OK; k++)
      if (col[k] == j) {
        int first = 1;
        for (int q = 0; q < k && first; q++) first = !(row[q] == row[k] && col[q] == j);
        if (first) values[k] = (gp[row[k]] - gm[row[k]]) / (2 * h);
      }
  }
  return st;
}


/* --- guesses and decoding ------------------------------------------------------------------------- */

void rr_shooting_decode(const rr_Shooting *sh, const double *z, rr_GaitParams *params,
                        double *times, double *phases, int *nnodes, double *T) {
  double Tz = horizon(sh, z);
  *T = Tz;
  if (!sh->schedule) {
    *nnodes = 1;
    memcpy(&params[0], z, sizeof(rr_GaitParams));
    times[0] = 0.0;
    phases[0] = sh->prob.phase0;
    return;
  }
  const int K = sh->K;
  *nnodes = K;
  for (int i = 0; i < K; i++) {
    memcpy(&params[i], z + node_var(sh, i, 0), sizeof(rr_GaitParams));
    times[i] = rr__schedule_time(i, K, Tz);
  }
  /* the phases as the schedule defines them: integrals of omega */
  rr_Gait g = {K, times, params, sh->prob.phase0, NULL, 0};
  rr_gait_node_phases(&g, phases);
}

/* --- the transcription in the NLP's variables -------------------------------------- */

void rr_shooting_bounds(const rr_Shooting *sh, double *zl, double *zu, double *gl, double *gu) {
  rr__shooting_bounds_abs(sh, zl, zu, gl, gu);
  if (sh->lift) rr__shooting_lift_bounds(sh, zl, zu, gl, gu);
}

rr_Status rr_shooting_objective(rr_Shooting *sh, const double *z, double *f) {
  return rr__shooting_objective_abs(sh, rr__shooting_lift_abs(sh, z, 0), f);
}

rr_Status rr_shooting_gradient(rr_Shooting *sh, const double *z, double *grad) {
  if (sh->differences) return gradient_differences(sh, z, grad);
  if (!sh->lift) return rr__shooting_gradient_abs(sh, z, grad);
  rr_Status st = rr__shooting_gradient_abs(sh, rr__shooting_lift_abs(sh, z, 1), sh->ga);
  if (st == RR_OK) rr__shooting_lift_gradient(sh, grad);
  return st;
}

rr_Status rr_shooting_constraints(rr_Shooting *sh, const double *z, double *g) {
  const double *za = rr__shooting_lift_abs(sh, z, 0);
  rr_Status st = rr__shooting_constraints_abs(sh, za, g);
  if (st == RR_OK && sh->lift) rr__shooting_lift_limit_rows(sh, za, g);
  return st;
}

void rr_shooting_jacobian_structure(rr_Shooting *sh, int *row, int *col) {
  if (!sh->lift) {
    rr__shooting_structure_abs(sh, row, col);
    return;
  }
  memcpy(row, sh->lrow, (size_t)sh->nnz * sizeof(int));
  memcpy(col, sh->lcol, (size_t)sh->nnz * sizeof(int));
}

rr_Status rr_shooting_jacobian(rr_Shooting *sh, const double *z, double *values) {
  if (sh->differences) return jacobian_differences(sh, z, values);
  if (!sh->lift) return rr__shooting_jacobian_abs(sh, z, values);
  rr_Status st = rr__shooting_jacobian_abs(sh, rr__shooting_lift_abs(sh, z, 1), sh->ja);
  if (st == RR_OK) rr__shooting_lift_jacobian(sh, values);
  return st;
}

rr_Status rr_shooting_guess(rr_Shooting *sh, const rr_GaitParams *params, int nnodes, double T,
                            double *z) {
  rr_Status st = rr__shooting_guess_abs(sh, params, nnodes, T, z);
  if (st == RR_OK && sh->lift) rr__shooting_lift_relative(sh, z);
  return st;
}
