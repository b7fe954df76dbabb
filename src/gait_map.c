/* gait_map.c: the gait-cycle map (gait_map.h): coarse constant gaits over
 * plan.bounds, each simulated for about two cycles, their end poses at the
 * horizon predicted by composing the motion of one cycle. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait_map.h"
#include "rootless/dynamics.h"
#include "rootless/sim.h"
#include "rr_math.h"

/* the map's integrator tolerances: a guess, not a plan (the chosen gaits
 * are simulated again at plan.rtol, and Ipopt and the verification follow) */
#define MAP_RTOL 1e-6
#define MAP_ATOL 1e-8

typedef struct Ctx {
  const rr_PlanProblem *prob;
  const rr_PlanOptions *opt;
  rr_Sim *sim;
  rr_Data *d;
  double *y;      /* (nstates) */
  double *theta;  /* (N + 2) */
  double *angle;  /* (N) */
  double start[2];/* the target point at t = 0 */
} Ctx;

static void ctx_close(Ctx *c) {
  rr_sim_destroy(c->sim);
  rr_data_destroy(c->d);
  free(c->y);
}

static rr_Status ctx_open(Ctx *c, const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                          double rtol, double atol, const volatile sig_atomic_t *interrupt,
                          char *err, int errlen) {
  const rr_Model *m = prob->model;
  memset(c, 0, sizeof *c);
  c->prob = prob;
  c->opt = opt;
  rr_SimOptions so = rr_default_sim_options();
  so.rtol = rtol;
  so.atol = atol;
  so.max_steps = 2000000;
  c->sim = rr_sim_create(m, &so, err, errlen);
  c->d = rr_data_create(m);
  const int nx = rr_model_nstates(m), n = rr_model_ncoords(m), N = rr_model_nlinks(m);
  c->y = malloc((size_t)(nx + n + N) * sizeof(double));
  if (!c->sim || !c->d || !c->y) {
    if (err && errlen > 0 && c->sim) snprintf(err, (size_t)errlen, "out of memory");
    ctx_close(c);
    return RR_ERR_MEMORY;
  }
  c->theta = c->y + nx;
  c->angle = c->theta + n;
  rr_sim_set_interrupt(c->sim, interrupt);
  return RR_OK;
}

/* The body frame (centre of mass, mean link angle) and the target point
 * (x, y of the head or the centre of mass, and the head's heading) of the
 * current state at time t. */
static rr_Status observe(Ctx *c, const rr_Gait *g, double t, double frame[3], double point[3]) {
  const rr_Model *m = c->prob->model;
  const int nj = rr_model_njoints(m), N = rr_model_nlinks(m);
  memcpy(c->theta, c->y, 3 * sizeof(double));
  if (rr_model_drive(m) == RR_DRIVE_COMPLIANT) memcpy(c->theta + 3, c->y + 3, (size_t)nj * sizeof(double));
  else rr_gait_reference(g, t, nj, c->theta + 3, NULL, NULL);
  rr_Status st = rr_center_of_mass(m, c->d, c->theta, frame);
  if (st == RR_OK) st = rr_link_frames(m, c->d, c->theta, NULL, c->angle, NULL);
  if (st != RR_OK) return st;
  double s = 0;
  for (int i = 0; i < N; i++) s += c->angle[i];
  frame[2] = s / N;
  rr_head_pose(m, c->theta, point);
  if (c->prob->target.point == RR_TARGET_COM) point[0] = frame[0], point[1] = frame[1];
  return RR_OK;
}

/* a b: pose b given in a's frame, in world axes */
static void compose(const double a[3], const double b[3], double out[3]) {
  double c = cos(a[2]), s = sin(a[2]);
  double x = a[0] + c * b[0] - s * b[1], y = a[1] + s * b[0] + c * b[1];
  out[0] = x, out[1] = y, out[2] = a[2] + b[2];
}

/* a^-1 b: pose b in a's frame */
static void relative(const double a[3], const double b[3], double out[3]) {
  double dx = b[0] - a[0], dy = b[1] - a[1], c = cos(a[2]), s = sin(a[2]);
  out[0] = c * dx + s * dy;
  out[1] = -s * dx + c * dy;
  out[2] = b[2] - a[2];
}

double rr__gait_map_gap(const rr_Target *t, const double a[3], double rho) {
  double dx = isnan(t->pose[0]) ? 0 : a[0] - t->pose[0];
  double dy = isnan(t->pose[1]) ? 0 : a[1] - t->pose[1];
  double dp = isnan(t->pose[2]) ? 0 : remainder(a[2] - t->pose[2], 2.0 * RR_PI);
  return sqrt(dx * dx + dy * dy + rho * rho * dp * dp);
}

/* One sampled gait: the frame B at t* (the last time before the horizon
 * at the gait phase of T, at least 1.5 cycles in), the motion m of the
 * cycle ending at t*, and the target point h in B; its end pose at T is
 * B m^n h. When the horizon is under 2.5 cycles the run goes to T and
 * B is the end itself (m, h zero, n 0). */
typedef struct Sample {
  double v[9]; /* B (3), m (3), h (3) */
} Sample;

static void predict(const Sample *s, int n, double end[3]) {
  double F[3] = {s->v[0], s->v[1], s->v[2]};
  for (int i = 0; i < n; i++) compose(F, s->v + 3, F);
  compose(F, s->v + 6, end);
}

/* cycles to compose for frequency omega over horizon T (0: simulate to T) */
static int cycles_after(double omega, double T) {
  double P = 2.0 * RR_PI / omega;
  return T <= 2.5 * P ? 0 : (int)floor((T - 1.5 * P) / P);
}

static rr_Status run_sample(Ctx *c, const rr_GaitParams *p, Sample *s, double *cost) {
  const rr_PlanProblem *prob = c->prob;
  const double T = c->opt->horizon, P = 2.0 * RR_PI / p->frequency;
  rr_Gait g = rr_gait_constant(p, prob->phase0);
  rr_Status st = rr_initial_state(prob->model, &g, 0.0, prob->head, prob->nominal_rates, c->y, NULL, 0);
  if (st == RR_OK) st = rr_sim_reset(c->sim, 0.0, c->y, &g);
  const int n = cycles_after(p->frequency, T);
  double A[3], B[3], pt[3];
  memset(s, 0, sizeof *s);
  if (n == 0) {
    if (st == RR_OK) st = rr_sim_advance(c->sim, T, c->y);
    if (st == RR_OK) st = observe(c, &g, T, B, pt);
    if (st == RR_OK) memcpy(s->v, pt, sizeof pt);
    *cost = 1.0;
    return st;
  }
  const double ts = T - n * P;
  if (st == RR_OK) st = rr_sim_advance(c->sim, ts - P, c->y);
  if (st == RR_OK) st = observe(c, &g, ts - P, A, pt);
  if (st == RR_OK) st = rr_sim_advance(c->sim, ts, c->y);
  if (st == RR_OK) st = observe(c, &g, ts, B, pt);
  if (st != RR_OK) return st;
  memcpy(s->v, B, sizeof B);
  relative(A, B, s->v + 3);
  relative(B, pt, s->v + 6);
  *cost = ts / T;
  return RR_OK;
}

/* the axis values of the grid: k of count over [lo, hi] by kind */
static int axis_count(const rr_PlanOptions *o, int a) {
  static const int n[4] = {RR_MAP_NA, RR_MAP_NW, RR_MAP_NB, RR_MAP_NG};
  return o->bounds[a][1] > o->bounds[a][0] ? n[a] : 1;
}

static double axis_value(const rr_PlanOptions *o, int a, int k) {
  const double lo = o->bounds[a][0], hi = o->bounds[a][1];
  if (!(hi > lo)) return lo;
  switch (a) {
    case 0: return lo + (hi - lo) * 0.35 * (k + 1);             /* 0.35, 0.7 of the range */
    case 1: return lo * pow(hi / lo, (5.0 + 2.0 * k) / 9.0);   /* 5/9, 7/9, 1 in log */
    case 2: return lo + (hi - lo) * (2.0 * k + 1.0) / 12.0;    /* cell centres of 6 */
    default: return lo + (hi - lo) * (0.2 + 0.3 * k);          /* 0.2, 0.5, 0.8 */
  }
}

/* Lagrange weights of x over nodes xs (n <= 3) */
static void lagrange(const double *xs, int n, double x, double *w) {
  for (int i = 0; i < n; i++) {
    w[i] = 1.0;
    for (int j = 0; j < n; j++)
      if (j != i) w[i] *= (x - xs[j]) / (xs[i] - xs[j]);
  }
}

static void consider(rr__GaitMap *map, const rr_PlanProblem *prob, const double start[2],
                     const rr_GaitParams *p, const double end[3], rr__MapGait *best) {
  double gap = rr__gait_map_gap(&prob->target, end, map->rho);
  double reach = hypot(end[0] - start[0], end[1] - start[1]);
  if (reach > map->best_reach) map->best_reach = reach;
  if (gap < best->gap) {
    best->gait = *p;
    memcpy(best->end, end, 3 * sizeof(double));
    best->gap = gap;
    best->reach = reach;
    best->exact = 0;
  }
}

/* one (A, omega, beta) family: its offsets sampled, then interpolated */
static rr_Status family(Ctx *c, rr__GaitMap *map, const rr_GaitParams *base, int screen,
                        rr__MapGait *best) {
  const rr_PlanOptions *o = c->opt;
  const int ng = screen ? 1 : axis_count(o, 3), n = cycles_after(base->frequency, o->horizon);
  Sample s[RR_MAP_NG];
  double gs[RR_MAP_NG], end[3];
  best->gap = INFINITY;
  for (int k = 0; k < ng; k++) {
    rr_GaitParams p = *base;
    p.offset = gs[k] = axis_value(o, 3, screen ? axis_count(o, 3) / 2 : k);
    double cost = 0;
    rr_Status st = run_sample(c, &p, &s[k], &cost);
    rr_SimStats ss;
    rr_sim_stats(c->sim, &ss);
    map->simulations += cost;
    map->rhs_evaluations += ss.rhs_evals + ss.tangent_evals;
    if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) return st;
    if (st != RR_OK) return RR_ERR_INTEGRATOR;
    if (n > 0) {
      double P = 2.0 * RR_PI / p.frequency;
      map->best_speed = fmax(map->best_speed, hypot(s[k].v[3], s[k].v[4]) / P);
    }
    predict(&s[k], n, end);
    consider(map, c->prob, c->start, &p, end, best);
  }
  /* offsets between and around the samples, within |A| + |gamma| <= q_max */
  for (int f = 0; ng > 1 && f < RR_MAP_NG_FINE; f++) {
    rr_GaitParams p = *base;
    p.offset = o->bounds[3][0] + (o->bounds[3][1] - o->bounds[3][0]) * f / (RR_MAP_NG_FINE - 1.0);
    if (p.amplitude + fabs(p.offset) > o->joint_limit) continue;
    double w[RR_MAP_NG];
    Sample q;
    lagrange(gs, ng, p.offset, w);
    for (int i = 0; i < 9; i++) {
      q.v[i] = 0;
      for (int k = 0; k < ng; k++) q.v[i] += w[k] * s[k].v[i];
    }
    predict(&q, n, end);
    consider(map, c->prob, c->start, &p, end, best);
  }
  return RR_OK;
}

static int by_gap(const void *a, const void *b) {
  const rr__MapGait *x = a, *y = b;
  return (x->gap > y->gap) - (x->gap < y->gap);
}

static double robot_length(const rr_Model *m) {
  const double *l = rr_model_length(m);
  double L = 0;
  for (int i = 0; i < rr_model_nlinks(m); i++) L += l[i];
  return L;
}

/* the target point of prob's initial state */
static rr_Status start_point(Ctx *c) {
  double frame[3], pt[3];
  rr_Gait g = rr_gait_constant(&c->prob->gait, c->prob->phase0);
  rr_Status st = rr_initial_state(c->prob->model, &g, 0.0, c->prob->head, c->prob->nominal_rates,
                                  c->y, NULL, 0);
  if (st == RR_OK) st = observe(c, &g, 0.0, frame, pt);
  c->start[0] = pt[0], c->start[1] = pt[1];
  return st;
}

void rr__gait_map_free(rr__GaitMap *map) {
  if (!map) return;
  free(map->gaits);
  map->gaits = NULL;
  map->n = 0;
}

rr_Status rr__gait_map_build(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             int screen, const volatile sig_atomic_t *interrupt, rr__GaitMap *map,
                             char *err, int errlen) {
  memset(map, 0, sizeof *map);
  map->length = robot_length(prob->model);
  map->rho = map->length / sqrt(12.0);
  const int na = axis_count(opt, 0), nw = axis_count(opt, 1), nb = axis_count(opt, 2);
  const int w0 = screen ? nw - 1 : 0; /* the screen: the fastest frequency only */
  map->gaits = calloc((size_t)(na * nw * nb), sizeof *map->gaits);
  if (!map->gaits) return RR_ERR_MEMORY;
  Ctx c;
  rr_Status st = ctx_open(&c, prob, opt, fmax(MAP_RTOL, opt->rtol), fmax(MAP_ATOL, opt->atol),
                          interrupt, err, errlen);
  if (st == RR_OK) st = start_point(&c);
  double gmax = fmax(fabs(axis_value(opt, 3, 0)), fabs(axis_value(opt, 3, axis_count(opt, 3) - 1)));
  for (int ia = 0; ia < na && st == RR_OK; ia++)
    for (int iw = w0; iw < nw && st == RR_OK; iw++)
      for (int ib = 0; ib < nb && st == RR_OK; ib++) {
        rr_GaitParams p = {axis_value(opt, 0, ia), axis_value(opt, 1, iw), axis_value(opt, 2, ib), 0};
        p.amplitude = fmax(opt->bounds[0][0], fmin(p.amplitude, opt->joint_limit - gmax));
        rr__MapGait best;
        rr_Status fs = family(&c, map, &p, screen, &best);
        if (fs == RR_OK && isfinite(best.gap)) map->gaits[map->n++] = best;
        /* a gait whose short run fails is left out of the map, not the plan */
        if (fs == RR_ERR_INTERRUPTED || fs == RR_ERR_MEMORY) st = fs;
      }
  if (st == RR_OK && map->n == 0) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "every gait of the gait-cycle map failed to simulate");
    st = RR_ERR_INTEGRATOR;
  }
  if (st == RR_OK) qsort(map->gaits, (size_t)map->n, sizeof *map->gaits, by_gap);
  if (c.sim) ctx_close(&c);
  if (st != RR_OK) rr__gait_map_free(map);
  return st;
}

rr_Status rr__gait_map_exact(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             const rr_GaitParams *p, double rho,
                             const volatile sig_atomic_t *interrupt, rr__MapGait *out,
                             double *sims, long *rhs, char *err, int errlen) {
  Ctx c;
  rr_Status st = ctx_open(&c, prob, opt, opt->rtol, opt->atol, interrupt, err, errlen);
  if (st != RR_OK) return st;
  st = start_point(&c);
  rr_Gait g = rr_gait_constant(p, prob->phase0);
  double frame[3], pt[3];
  if (st == RR_OK)
    st = rr_initial_state(prob->model, &g, 0.0, prob->head, prob->nominal_rates, c.y, NULL, 0);
  if (st == RR_OK) st = rr_sim_reset(c.sim, 0.0, c.y, &g);
  if (st == RR_OK) st = rr_sim_advance(c.sim, opt->horizon, c.y);
  if (st == RR_OK) st = observe(&c, &g, opt->horizon, frame, pt);
  rr_SimStats ss;
  rr_sim_stats(c.sim, &ss);
  *sims += 1.0;
  *rhs += ss.rhs_evals + ss.tangent_evals;
  if (st == RR_OK) {
    out->gait = *p;
    memcpy(out->end, pt, sizeof pt);
    out->gap = rr__gait_map_gap(&prob->target, pt, rho);
    out->reach = hypot(pt[0] - c.start[0], pt[1] - c.start[1]);
    out->exact = 1;
  } else if (err && errlen > 0 && st != RR_ERR_INTERRUPTED) {
    snprintf(err, (size_t)errlen, "%s", rr_sim_error(c.sim));
  }
  ctx_close(&c);
  return st;
}
