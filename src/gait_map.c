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
 * are simulated again at plan.rtol, and Ipopt and the verification follow).
 * 1e-4 against 1e-6 (results/BENCHMARKS.md, fourth round): every plan of
 * problems/far and problems/bench the same, the map's short runs 1.3 to 4
 * times cheaper (ahead-long-rod9's reach race 1.29e6 RHS evaluations to
 * 0.73e6) */
#define MAP_RTOL 1e-4
#define MAP_ATOL 1e-6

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
    memset(c, 0, sizeof *c); /* closed: nothing for the caller to close again */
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
    default: return lo + (hi - lo) * 0.5 * k;                  /* lo, middle, hi: no extrapolation */
  }
}

/* Interpolation weights at x over the n grid values xs of one axis: linear
 * for two, quadratic through the three nearest for more; first gets the
 * index of the first node used, and the return value how many. */
static int weights(const double *xs, int n, double x, int *first, double *w) {
  if (n == 1) {
    *first = 0;
    w[0] = 1;
    return 1;
  }
  int m = n == 2 ? 2 : 3, j = 0;
  while (j + 1 < n && fabs(xs[j + 1] - x) < fabs(xs[j] - x)) j++;
  int f = j - (m - 1) / 2;
  if (f < 0) f = 0;
  if (f + m > n) f = n - m;
  for (int i = 0; i < m; i++) {
    w[i] = 1.0;
    for (int k = 0; k < m; k++)
      if (k != i) w[i] *= (x - xs[f + k]) / (xs[f + i] - xs[f + k]);
  }
  *first = f;
  return m;
}

/* the samples of one build: RR_MAP_NA x RR_MAP_NW x RR_MAP_NB x RR_MAP_NG */
typedef struct Grid {
  int n[4];
  double x[4][RR_MAP_NB];
  Sample s[RR_MAP_NA][RR_MAP_NW][RR_MAP_NB][RR_MAP_NG];
  unsigned char ok[RR_MAP_NA][RR_MAP_NW][RR_MAP_NB][RR_MAP_NG];
} Grid;

/* the steady centre-of-mass speed of a motion per cycle at frequency w (m/s) */
static double steady_speed(const double motion[2], double w) {
  return hypot(motion[0], motion[1]) * w / (2.0 * RR_PI);
}

/* gait p's predicted end offered as the candidate *best (kept when nearer
 * the target), and its reach to the map's */
static void offer(const Ctx *c, rr__GaitMap *map, const rr_GaitParams *p, const double end[3],
                  rr__MapGait *best) {
  const double gap = rr__gait_map_gap(&c->prob->target, end, map->rho);
  const double reach = hypot(end[0] - c->start[0], end[1] - c->start[1]);
  map->best_reach = fmax(map->best_reach, reach);
  if (gap < best->gap) *best = (rr__MapGait){*p, {end[0], end[1], end[2]}, gap, reach, 0};
}

static rr_Status sample_at(Ctx *c, rr__GaitMap *map, Grid *G, int ia, int iw, int ib, int ig) {
  rr_GaitParams p = {G->x[0][ia], G->x[1][iw], G->x[2][ib], G->x[3][ig]};
  double cost = 0;
  rr_Status st = run_sample(c, &p, &G->s[ia][iw][ib][ig], &cost);
  rr_SimStats ss;
  rr_sim_stats(c->sim, &ss);
  map->simulations += cost;
  map->rhs_evaluations += ss.rhs_evals + ss.tangent_evals;
  if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) return st;
  /* a gait whose short run fails is left out of the map, not the plan */
  G->ok[ia][iw][ib][ig] = st == RR_OK;
  if (st == RR_OK && cycles_after(p.frequency, c->opt->horizon) > 0)
    map->best_speed = fmax(map->best_speed, steady_speed(G->s[ia][iw][ib][ig].v + 3, p.frequency));
  return RR_OK;
}

/* The predicted end of gait p at frequency node iw, interpolated over the
 * sampled amplitudes, phase lags and offsets (only those sampled, ng of the
 * offsets from g0): 0 when a sample it needs is missing. */
static int surrogate(const Grid *G, int iw, int g0, int ng, const rr_GaitParams *p, int n,
                     double end[3]) {
  int fa, fb, fg;
  double wa[3], wb[3], wg[3];
  int ma = weights(G->x[0], G->n[0], p->amplitude, &fa, wa);
  int mb = weights(G->x[2], G->n[2], p->phase_lag, &fb, wb);
  int mg = weights(G->x[3] + g0, ng, p->offset, &fg, wg);
  Sample q;
  memset(&q, 0, sizeof q);
  for (int a = 0; a < ma; a++)
    for (int b = 0; b < mb; b++)
      for (int g = 0; g < mg; g++) {
        if (!G->ok[fa + a][iw][fb + b][g0 + fg + g]) return 0;
        const double w = wa[a] * wb[b] * wg[g], *v = G->s[fa + a][iw][fb + b][g0 + fg + g].v;
        for (int i = 0; i < 9; i++) q.v[i] += w * v[i];
      }
  predict(&q, n, end);
  return 1;
}

/* Scan every sampled (A, omega, beta) over the offsets: its end pose at
 * the grid's offsets, and between them through the interpolation of the
 * samples (interpolating in A or beta as well was tried: over a grid this
 * coarse the predictions missed by metres). The nearest offset of each
 * (A, omega, beta) becomes that cell's candidate. */
static void scan(const Grid *G, const Ctx *c, int g0, int ng, rr__GaitMap *map) {
  const rr_PlanOptions *o = c->opt;
  for (int iw = 0; iw < G->n[1]; iw++) {
    const int n = cycles_after(G->x[1][iw], o->horizon);
    for (int ia = 0; ia < G->n[0]; ia++)
      for (int ib = 0; ib < G->n[2]; ib++)
        for (int ig = 0; ig < (ng > 1 ? RR_MAP_NG_FINE : 1); ig++) {
          rr_GaitParams p = {G->x[0][ia], G->x[1][iw], G->x[2][ib], G->x[3][g0]};
          if (ng > 1) p.offset = o->bounds[3][0] + (o->bounds[3][1] - o->bounds[3][0]) * ig / (RR_MAP_NG_FINE - 1.0);
          if (p.amplitude + fabs(p.offset) > o->joint_limit) continue;
          double end[3];
          if (surrogate(G, iw, g0, ng, &p, n, end))
            offer(c, map, &p, end, &map->gaits[(ia * G->n[1] + iw) * G->n[2] + ib]);
        }
  }
}

static int by_gap(const void *a, const void *b) {
  const rr__MapGait *x = a, *y = b;
  return (x->gap > y->gap) - (x->gap < y->gap);
}

double rr__gait_map_robot_length(const rr_Model *m) {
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
  if (st == RR_OK) c->start[0] = pt[0], c->start[1] = pt[1]; /* pt is unset on failure */
  return st;
}

double rr__gait_map_reach(const rr__GaitMap *map, double T) {
  return fmax(map->best_reach, map->best_speed * T);
}

void rr__gait_map_free(rr__GaitMap *map) {
  if (!map) return;
  free(map->gaits);
  map->gaits = NULL;
  map->n = 0;
}

/* the candidates found, nearest first, the empty cells dropped */
static void collect(rr__GaitMap *map, int cells) {
  int n = 0;
  for (int i = 0; i < cells; i++)
    if (isfinite(map->gaits[i].gap)) map->gaits[n++] = map->gaits[i];
  map->n = n;
  if (n > 1) qsort(map->gaits, (size_t)n, sizeof *map->gaits, by_gap);
}

rr_Status rr__gait_map_build(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             double stop_distance, const volatile sig_atomic_t *interrupt,
                             rr__GaitMap *map, char *err, int errlen) {
  memset(map, 0, sizeof *map);
  map->length = rr__gait_map_robot_length(prob->model);
  map->rho = map->length / sqrt(12.0);
  Grid *G = calloc(1, sizeof *G);
  for (int a = 0; G && a < 4; a++) {
    G->n[a] = axis_count(opt, a);
    for (int k = 0; k < G->n[a]; k++) G->x[a][k] = axis_value(opt, a, k);
  }
  const int cells = G ? G->n[0] * G->n[1] * G->n[2] : 0;
  map->gaits = G ? calloc((size_t)cells, sizeof *map->gaits) : NULL;
  if (!G || !map->gaits) {
    free(G);
    rr__gait_map_free(map);
    return RR_ERR_MEMORY;
  }
  for (int i = 0; i < cells; i++) map->gaits[i].gap = INFINITY;
  /* amplitudes within |A| + |gamma| <= q_max at every sampled offset */
  double gmax = fmax(fabs(G->x[3][0]), fabs(G->x[3][G->n[3] - 1]));
  for (int k = 0; k < G->n[0]; k++)
    G->x[0][k] = fmax(opt->bounds[0][0], fmin(G->x[0][k], opt->joint_limit - gmax));
  Ctx c;
  rr_Status st = ctx_open(&c, prob, opt, fmax(MAP_RTOL, opt->rtol), fmax(MAP_ATOL, opt->atol),
                          interrupt, err, errlen);
  if (st == RR_OK) st = start_point(&c);
  /* the screen: every (A, omega, beta) at the middle offset */
  const int gm = G->n[3] / 2;
  for (int ia = 0; ia < G->n[0] && st == RR_OK; ia++)
    for (int iw = 0; iw < G->n[1] && st == RR_OK; iw++)
      for (int ib = 0; ib < G->n[2] && st == RR_OK; ib++) st = sample_at(&c, map, G, ia, iw, ib, gm);
  if (st == RR_OK) scan(G, &c, gm, 1, map);
  if (st == RR_OK && stop_distance > RR_MAP_REACH_FACTOR * rr__gait_map_reach(map, opt->horizon) + map->length) {
    map->screened = 1;
  } else {
    /* the other offsets, then the whole surrogate */
    for (int ia = 0; ia < G->n[0] && st == RR_OK; ia++)
      for (int iw = 0; iw < G->n[1] && st == RR_OK; iw++)
        for (int ib = 0; ib < G->n[2] && st == RR_OK; ib++)
          for (int ig = 0; ig < G->n[3] && st == RR_OK; ig++)
            if (ig != gm) st = sample_at(&c, map, G, ia, iw, ib, ig);
    if (st == RR_OK) scan(G, &c, 0, G->n[3], map);
  }
  if (st == RR_OK) collect(map, cells);
  if (st == RR_OK && map->n == 0) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "every gait of the gait-cycle map failed to simulate");
    st = RR_ERR_INTEGRATOR;
  }
  if (c.sim) ctx_close(&c);
  free(G);
  if (st != RR_OK) rr__gait_map_free(map);
  return st;
}

/* --- the map from given motions (a motion library) ---------------------------- */

/* m^f: the planar motion m (forward, lateral, turn) taken a fraction f of
 * the way along its arc (a rotation by f turn about m's fixed point) */
static void motion_power(const double m[3], double f, double out[3]) {
  const double th = m[2];
  /* no turn, or whole turns (no fixed point): the translation f times */
  if (fabs(th) < 1e-9 || 1.0 - cos(th) < 1e-12) {
    out[0] = f * m[0], out[1] = f * m[1], out[2] = f * th;
    return;
  }
  /* the fixed point c of m: (I - R(th)) c = d */
  const double a = 1.0 - cos(th), b = sin(th), det = 2.0 * a;
  const double cx = (a * m[0] - b * m[1]) / det, cy = (b * m[0] + a * m[1]) / det;
  const double ca = 1.0 - cos(f * th), sb = sin(f * th);
  out[0] = ca * cx + sb * cy;
  out[1] = -sb * cx + ca * cy;
  out[2] = f * th;
}

/* gait p within plan.bounds and |A| + |gamma| <= q_max */
static int in_bounds(const rr_PlanOptions *o, const rr_GaitParams *p) {
  const double v[4] = {p->amplitude, p->frequency, p->phase_lag, p->offset};
  for (int a = 0; a < 4; a++) {
    const double lo = o->bounds[a][0], hi = o->bounds[a][1], tol = 1e-12 * fmax(1.0, fabs(hi));
    if (!(v[a] >= lo - tol && v[a] <= hi + tol)) return 0;
  }
  return p->amplitude + fabs(p->offset) <= o->joint_limit + 1e-12;
}

/* The body frame and the target point of the robot at rest on gait g's
 * reference at time t (no simulation: the shape, placed at the problem's
 * initial head pose). */
static rr_Status rest_pose(Ctx *c, const rr_Gait *g, double t, double frame[3], double point[3]) {
  const rr_PlanProblem *prob = c->prob;
  rr_Status st = rr_initial_state(prob->model, g, t, prob->head, prob->nominal_rates, c->y, NULL, 0);
  return st == RR_OK ? observe(c, g, t, frame, point) : st;
}

/* The predicted end at T of gait p moving by motion[3] a cycle: the body
 * frame F0 at t = 0 composed with motion^(T/P), then the target point in
 * the body frame of the reference shape at T's gait phase. The motion of
 * the first cycles is not the one the library measured after its
 * transient: it is taken as steady from t = 0 (the map's short runs see
 * only their first 1.5 to 2.5 cycles either), and the best few are
 * simulated over the horizon. */
static rr_Status predict_motion(Ctx *c, const rr_GaitParams *p, const double motion[3],
                                double end[3]) {
  const double T = c->opt->horizon, P = 2.0 * RR_PI / p->frequency;
  /* a motion the library could not have measured, or more cycles than a
   * horizon of any robot holds: no prediction */
  if (!(p->frequency > 0) || !(T / P < 1e6) || !isfinite(motion[0]) || !isfinite(motion[1]) ||
      !isfinite(motion[2]))
    return RR_ERR_INPUT;
  rr_Gait g = rr_gait_constant(p, c->prob->phase0);
  double F[3], pt[3], BT[3], h[3], step[3];
  rr_Status st = rest_pose(c, &g, 0.0, F, pt);
  if (st == RR_OK) st = rest_pose(c, &g, T, BT, pt);
  if (st != RR_OK) return st;
  relative(BT, pt, h);
  const int n = (int)floor(T / P);
  for (int i = 0; i < n; i++) compose(F, motion, F);
  motion_power(motion, T / P - n, step);
  compose(F, step, F);
  compose(F, h, end);
  return RR_OK;
}

/* motions ordered by (A, omega, beta), then gamma: families of one offset axis */
static int by_family(const void *a, const void *b) {
  const rr_GaitParams *x = &((const rr_MapMotion *)a)->gait, *y = &((const rr_MapMotion *)b)->gait;
  const double u[4] = {x->amplitude, x->frequency, x->phase_lag, x->offset};
  const double v[4] = {y->amplitude, y->frequency, y->phase_lag, y->offset};
  for (int i = 0; i < 4; i++)
    if (u[i] != v[i]) return (u[i] > v[i]) - (u[i] < v[i]);
  return 0;
}

static int same_family(const rr_GaitParams *x, const rr_GaitParams *y) {
  return x->amplitude == y->amplitude && x->frequency == y->frequency && x->phase_lag == y->phase_lag;
}

/* One family (A, omega, beta) of ns motions at increasing offsets (xs:
 * (ns) scratch): scanned
 * over RR_MAP_NG_FINE offsets between its first and last, its motion
 * interpolated in gamma as the map's samples are (weights()); the nearest
 * end is the family's candidate in *out (gap INFINITY when none). */
static void scan_family(Ctx *c, const rr_MapMotion *fam, int ns, double *xs, rr__GaitMap *map,
                        rr__MapGait *out) {
  const int nx = ns; /* offsets sampled */
  for (int i = 0; i < nx; i++) xs[i] = fam[i].gait.offset;
  out->gap = INFINITY;
  const int nf = nx > 1 ? RR_MAP_NG_FINE : 1;
  for (int k = 0; k < nf; k++) {
    rr_GaitParams p = fam[0].gait;
    if (nx > 1) p.offset = xs[0] + (xs[nx - 1] - xs[0]) * k / (RR_MAP_NG_FINE - 1.0);
    if (p.amplitude + fabs(p.offset) > c->opt->joint_limit) continue;
    int f;
    double w[3], motion[3] = {0, 0, 0}, end[3];
    const int m = weights(xs, nx, p.offset, &f, w);
    for (int i = 0; i < m; i++)
      for (int a = 0; a < 3; a++) motion[a] += w[i] * fam[f + i].motion[a];
    /* a gait whose shape cannot be placed is left out, as a failed short run */
    if (predict_motion(c, &p, motion, end) == RR_OK) offer(c, map, &p, end, out);
  }
  for (int i = 0; i < ns; i++)
    map->best_speed = fmax(map->best_speed, steady_speed(fam[i].motion, fam[i].gait.frequency));
}

rr_Status rr__gait_map_from_motions(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                    const volatile sig_atomic_t *interrupt, rr__GaitMap *map,
                                    char *err, int errlen) {
  memset(map, 0, sizeof *map);
  map->length = rr__gait_map_robot_length(prob->model);
  map->rho = map->length / sqrt(12.0);
  const int n = prob->nmap_motions > 0 ? prob->nmap_motions : 0;
  if (n == 0 || !prob->map_motions) return RR_OK; /* no motions: an empty map */
  /* the gaits inside the bounds, by family */
  rr_MapMotion *mm = malloc((size_t)n * sizeof *mm);
  double *xs = malloc((size_t)n * sizeof *xs);
  map->gaits = calloc((size_t)n, sizeof *map->gaits);
  if (!mm || !xs || !map->gaits) {
    free(mm);
    free(xs);
    rr__gait_map_free(map);
    return RR_ERR_MEMORY;
  }
  int k = 0;
  for (int i = 0; i < n; i++) {
    const double *v = prob->map_motions[i].motion;
    if (in_bounds(opt, &prob->map_motions[i].gait) && isfinite(v[0]) && isfinite(v[1]) &&
        isfinite(v[2]))
      mm[k++] = prob->map_motions[i];
  }
  if (k > 1) qsort(mm, (size_t)k, sizeof *mm, by_family);
  map->samples = k;
  Ctx c;
  rr_Status st = ctx_open(&c, prob, opt, opt->rtol, opt->atol, interrupt, err, errlen);
  if (st == RR_OK) st = start_point(&c);
  for (int i = 0; i < k && st == RR_OK;) {
    int j = i + 1;
    while (j < k && same_family(&mm[j].gait, &mm[i].gait)) j++;
    scan_family(&c, mm + i, j - i, xs, map, &map->gaits[map->n]);
    if (isfinite(map->gaits[map->n].gap)) map->n++;
    i = j;
  }
  if (c.sim) ctx_close(&c);
  free(mm);
  free(xs);
  if (st != RR_OK) {
    rr__gait_map_free(map);
    return st;
  }
  collect(map, map->n);
  return RR_OK;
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
