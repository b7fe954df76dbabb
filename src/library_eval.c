/* library_eval.c: computing one grid entry of a gait library: a motion
 * entry (simulate, measure the motion per cycle in the body frame) or a
 * targets entry (plan, then price the planned motion). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "library_impl.h"
#include "rootless/dynamics.h"
#include "rootless/sim.h"
#include "rr_math.h"

/* RR_QUAD_ENERGY's smoothing width (W): far below the milliwatts these
 * robots draw, so the positive work is not inflated by the smoothing. */
#define ENERGY_SMOOTHING 1e-9

struct rr_LibraryWorker {
  const rr_Problem *spec;
  rr_Model *model;
  rr_Sim *sim;       /* motion entries: the problem's simulation settings */
  rr_Data *data;
  double *y;         /* (nstates) */
  double *theta;     /* (n) */
  double *angle;     /* (N) */
};

static double now(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void rr_library_worker_destroy(rr_LibraryWorker *w) {
  if (!w) return;
  rr_sim_destroy(w->sim);
  rr_data_destroy(w->data);
  rr_model_destroy(w->model);
  free(w->y);
  free(w->theta);
  free(w->angle);
  free(w);
}

rr_LibraryWorker *rr_library_worker_create(const rr_Problem *spec, char *err, size_t errlen) {
  if (!spec || spec->library.kind == RR_LIBRARY_NONE) {
    if (err && errlen) snprintf(err, errlen, "not a library spec (library.kind is none)");
    return NULL;
  }
  rr_LibraryWorker *w = calloc(1, sizeof *w);
  if (!w) goto nomem;
  w->spec = spec;
  w->model = rr_model_create(&spec->model, err, errlen);
  if (!w->model) goto fail;
  if (spec->library.kind == RR_LIBRARY_MOTION) { /* targets entries replay the plan (price_plan) */
    w->sim = rr_sim_create(w->model, &spec->sim, err, errlen);
    if (!w->sim) goto fail;
    if (rr_sim_set_energy_smoothing(w->sim, ENERGY_SMOOTHING) != RR_OK) goto fail;
  }
  w->data = rr_data_create(w->model);
  w->y = malloc((size_t)rr_model_nstates(w->model) * sizeof(double));
  w->theta = malloc((size_t)rr_model_ncoords(w->model) * sizeof(double));
  w->angle = malloc((size_t)rr_model_nlinks(w->model) * sizeof(double));
  if (!w->data || !w->y || !w->theta || !w->angle) goto nomem;
  return w;
nomem:
  if (err && errlen) snprintf(err, errlen, "out of memory");
fail:
  rr_library_worker_destroy(w);
  return NULL;
}

/* the body frame at the current state: centre of mass and mean link angle */
static rr_Status body_frame(rr_LibraryWorker *w, const rr_Gait *g, double t, double frame[3]) {
  rr_state_coordinates(w->model, g, t, w->y, w->theta);
  rr_Status st = rr_center_of_mass(w->model, w->data, w->theta, frame);
  if (st == RR_OK) st = rr_link_frames(w->model, w->data, w->theta, NULL, w->angle, NULL);
  if (st != RR_OK) return st;
  const int N = rr_model_nlinks(w->model);
  double s = 0;
  for (int i = 0; i < N; i++) s += w->angle[i];
  frame[2] = s / N;
  return RR_OK;
}

/* F_a^-1 F_b: the displacement of b in a's axes, and the turn */
static void relative(const double a[3], const double b[3], double out[3]) {
  double dx = b[0] - a[0], dy = b[1] - a[1], c = cos(a[2]), s = sin(a[2]);
  out[0] = c * dx + s * dy;
  out[1] = -s * dx + c * dy;
  out[2] = b[2] - a[2];
}

/* the distance of two motions per cycle in the motion metric */
static double motion_gap(const double a[3], const double b[3], double rho) {
  return sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(rho * (a[2] - b[2]), 2));
}

/* Simulate cycle boundaries t_j = (transient + j) T one after the other:
 * frames (3 each) and quadratures (RR_NQUAD each) at every one reached. */
typedef struct Cycles {
  rr_LibraryWorker *w;
  const rr_Gait *g;
  double t0, period;
  int n, cap;
  double *frames, *quads;
} Cycles;

static rr_Status reach(Cycles *c, int j) {
  while (c->n <= j) {
    if (c->n >= c->cap) return RR_ERR_INPUT;
    double t = c->t0 + c->n * c->period;
    rr_Status st = RR_OK;
    if (t > rr_sim_time(c->w->sim)) st = rr_sim_advance(c->w->sim, t, c->w->y);
    if (st == RR_OK) st = body_frame(c->w, c->g, t, c->frames + 3 * c->n);
    if (st != RR_OK) return st;
    rr_sim_quadratures(c->w->sim, c->quads + RR_NQUAD * c->n, NULL);
    c->n++;
  }
  return RR_OK;
}

static rr_Status compute_motion(rr_LibraryWorker *w, rr_LibraryEntry *e,
                                const volatile sig_atomic_t *interrupt, char *err, size_t errlen) {
  const rr_Problem *p = w->spec;
  const rr_LibrarySpec *L = &p->library;
  const int K = L->cycles;
  const double rho = rr_library_default_heading_scale(p);
  rr_MotionResult *r = &e->motion;
  rr_Gait g = rr_gait_constant(&e->gait, p->phase0);
  r->period = 2.0 * RR_PI / e->gait.frequency;
  /* boundaries: the cycles that may be skipped past the first, then K, and one more */
  int extra = L->settle > 0 ? (int)floor(L->max_transient - L->transient) : 0;
  Cycles c = {w, &g, L->transient * r->period, r->period, 0, extra + K + 2, NULL, NULL};
  c.frames = malloc((size_t)c.cap * (3 + RR_NQUAD) * sizeof(double));
  if (!c.frames) {
    snprintf(err, errlen, "out of memory");
    return RR_ERR_MEMORY;
  }
  c.quads = c.frames + 3 * c.cap;
  char msg[512] = "";
  rr_Status st = rr_initial_state_data(w->model, w->data, &g, 0.0, p->head, p->nominal_rates,
                                       w->y, msg, sizeof msg);
  if (st == RR_OK) {
    rr_sim_set_interrupt(w->sim, interrupt);
    st = rr_sim_reset(w->sim, 0.0, w->y, &g);
  }
  /* the start-up transient: skip cycles until one moves the body as the one
   * before it did (to library.settle), or library.max_transient is reached */
  int s = 0;
  double last = 0.0, d[3], prev[3];
  r->settled = 1;
  if (st == RR_OK && L->settle > 0 && extra >= 1) {
    r->settled = 0;
    for (s = 1; st == RR_OK; s++) {
      st = reach(&c, s + 1);
      if (st != RR_OK) break;
      relative(c.frames + 3 * (s - 1), c.frames + 3 * s, prev);
      relative(c.frames + 3 * s, c.frames + 3 * (s + 1), d);
      last = motion_gap(prev, d, rho);
      if (last <= L->settle) {
        r->settled = 1;
        break;
      }
      if (s >= extra) break;
    }
  }
  if (st == RR_OK) st = reach(&c, s + K);
  if (st != RR_OK && !msg[0])
    snprintf(msg, sizeof msg, "%s", rr_sim_error(w->sim)[0] ? rr_sim_error(w->sim) : rr_data_error(w->data));
  if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) {
    free(c.frames);
    snprintf(err, errlen, "%s", msg);
    return st;
  }
  if (st != RR_OK) {
    e->status = RR_MOTION_FAILED;
    snprintf(e->message, sizeof e->message, "simulation failed: %.360s", msg);
    free(c.frames);
    return RR_OK;
  }
  /* the mean of the measured cycles' motions, and how far they stray from it */
  const double *F = c.frames + 3 * s, *q0 = c.quads + RR_NQUAD * s, *q1 = c.quads + RR_NQUAD * (s + K);
  double mean[3] = {0, 0, 0};
  r->distance = 0;
  for (int k = 0; k < K; k++) {
    relative(F + 3 * k, F + 3 * (k + 1), d);
    for (int i = 0; i < 3; i++) mean[i] += d[i] / K;
    r->distance += hypot(F[3 * k + 3] - F[3 * k], F[3 * k + 4] - F[3 * k + 1]);
  }
  r->spread = 0;
  for (int k = 0; k < K; k++) {
    relative(F + 3 * k, F + 3 * (k + 1), d);
    r->spread = fmax(r->spread, motion_gap(d, mean, rho));
  }
  r->transient = L->transient + s;
  r->forward = mean[0];
  r->lateral = mean[1];
  r->turn = mean[2];
  r->speed = r->distance / (K * r->period);
  r->energy = q1[RR_QUAD_ENERGY] - q0[RR_QUAD_ENERGY];
  r->drive_work = q1[RR_QUAD_DRIVE_WORK] - q0[RR_QUAD_DRIVE_WORK];
  r->effort = q1[RR_QUAD_EFFORT] - q0[RR_QUAD_EFFORT];
  double weight = rr_model_total_mass(w->model) * p->model.friction.g;
  r->cot = r->distance > 0 && weight > 0 ? r->energy / (weight * r->distance) : NAN;
  e->status = RR_MOTION_OK;
  if (r->settled)
    snprintf(e->message, sizeof e->message, "ok");
  else
    snprintf(e->message, sizeof e->message,
             "ok, but not settled: after %.6g cycles two cycles' motions still differ by %.3g m "
             "(library.settle %.3g m)",
             r->transient, last, L->settle);
  free(c.frames);
  return RR_OK;
}

/* the positive work of a planned gait and its centre-of-mass displacement:
 * the plan's verified run (rr_plan_replay_options), with an energy
 * smoothing far below the robot's power */
static rr_Status price_plan(rr_LibraryWorker *w, const rr_PlanProblem *prob,
                            const rr_PlanOptions *opt, const rr_PlanResult *pr,
                            rr_TargetResult *r, const volatile sig_atomic_t *interrupt) {
  const rr_Problem *p = w->spec;
  rr_Gait g = rr_plan_result_gait(pr);
  rr_ReplayOptions ro = rr_plan_replay_options(prob, opt);
  ro.energy_smoothing = ENERGY_SMOOTHING;
  ro.torque_samples = 0; /* no torques needed */
  ro.torque_step = 0.0;
  rr_ReplayResult v;
  rr_Status st = rr_replay(w->model, &g, pr->horizon, p->head, p->nominal_rates, &ro, NULL, NULL,
                           interrupt, &v, NULL, 0);
  if (st != RR_OK) return st;
  r->energy = v.quad[RR_QUAD_ENERGY];
  double dist = hypot(v.com[0] - v.com_start[0], v.com[1] - v.com_start[1]);
  double weight = rr_model_total_mass(w->model) * p->model.friction.g;
  r->cot = dist > 0 && weight > 0 ? r->energy / (weight * dist) : NAN;
  return RR_OK;
}

static rr_Status compute_target(rr_LibraryWorker *w, rr_LibraryEntry *e,
                                const volatile sig_atomic_t *interrupt, char *err, size_t errlen) {
  const rr_Problem *p = w->spec;
  rr_PlanProblem prob;
  rr_problem_plan_input(p, w->model, &prob);
  memcpy(prob.target.pose, e->target, sizeof e->target);
  rr_PlanOptions opt = p->plan;
  opt.threads = 1; /* entries run in parallel instead */
  rr_PlanResult pr;
  char msg[512] = "";
  memset(&pr, 0, sizeof pr);
  rr_Status st = rr_plan(&prob, &opt, NULL, NULL, interrupt, &pr, msg, sizeof msg);
  if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY || st == RR_ERR_INPUT) {
    rr_plan_result_free(&pr); /* rr_plan clears it first, so this is always safe */
    snprintf(err, errlen, "%s", msg[0] ? msg : rr_status_str(st));
    return st;
  }
  rr_TargetResult *r = &e->plan;
  r->energy = r->cot = NAN;
  if (st != RR_OK) {
    rr_plan_result_free(&pr);
    e->status = RR_PLAN_FAILED;
    snprintf(e->message, sizeof e->message, "the planner failed: %.360s", msg[0] ? msg : rr_status_str(st));
    for (int c = 0; c < 3; c++) r->reached[c] = NAN;
    r->err_position = r->err_heading = r->objective = r->horizon = NAN;
    return RR_OK;
  }
  e->status = (int)pr.status;
  snprintf(e->message, sizeof e->message, "%.380s", pr.message);
  memcpy(r->reached, pr.reached, sizeof r->reached);
  r->err_position = pr.err_position;
  r->err_heading = pr.err_heading;
  r->objective = pr.objective;
  r->horizon = pr.horizon;
  r->iterations = pr.iterations;
  r->simulations = pr.simulations;
  r->phase0 = pr.phase0;
  snprintf(r->solver_status, sizeof r->solver_status, "%s", pr.solver_status);
  r->nnodes = pr.nnodes < RR_LIBRARY_MAX_NODES ? pr.nnodes : RR_LIBRARY_MAX_NODES;
  for (int i = 0; i < r->nnodes && pr.params; i++) {
    r->params[i] = pr.params[i];
    r->times[i] = pr.times ? pr.times[i] : 0.0;
    r->phases[i] = pr.phases ? pr.phases[i] : 0.0;
  }
  if (r->nnodes > 0) e->gait = r->params[0];
  /* the plan was verified; an entry whose pricing run fails keeps energy NaN */
  if (pr.status != RR_PLAN_FAILED && r->nnodes > 0 &&
      price_plan(w, &prob, &opt, &pr, r, interrupt) == RR_ERR_INTERRUPTED) {
    rr_plan_result_free(&pr);
    snprintf(err, errlen, "interrupted");
    return RR_ERR_INTERRUPTED;
  }
  rr_plan_result_free(&pr);
  return RR_OK;
}

rr_Status rr_library_compute(rr_LibraryWorker *w, long idx, const volatile sig_atomic_t *interrupt,
                             rr_LibraryEntry *out, char *err, size_t errlen) {
  char dummy[8];
  if (!err || errlen <= 0) {
    err = dummy;
    errlen = sizeof dummy;
  }
  err[0] = '\0';
  if (!w || !out) return RR_ERR_INPUT;
  double t0 = now();
  memset(out, 0, sizeof *out);
  out->idx = idx;
  out->kind = w->spec->library.kind;
  if (rr_library_point(w->spec, idx, &out->gait, out->target, out->index) != RR_OK) {
    snprintf(err, errlen, "grid entry %ld is outside the grid (0 .. %ld)", idx,
             rr_library_size(w->spec) - 1);
    return RR_ERR_INPUT;
  }
  rr_Status st = out->kind == RR_LIBRARY_MOTION ? compute_motion(w, out, interrupt, err, errlen)
                                                : compute_target(w, out, interrupt, err, errlen);
  out->wall_time = now() - t0;
  return st;
}
