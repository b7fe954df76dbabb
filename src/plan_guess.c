/* plan_guess.c: the planner's global first guess (plan_guess.h): which
 * gaits Ipopt starts from, and the verdict on targets beyond reach. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gait_map.h"
#include "plan_guess.h"
#include "plan_history.h"
#include "plan_impl.h"
#include "rootless/dynamics.h"
#include "rr_math.h"

/* the target's distance from where its point starts (m); 0 when x or y is free */
static rr_Status target_distance(const rr_PlanProblem *prob, double *dist) {
  *dist = 0;
  const double *t = prob->target.pose;
  if (isnan(t[0]) || isnan(t[1])) return RR_OK;
  double start[2] = {prob->head[0], prob->head[1]};
  if (prob->target.point == RR_TARGET_COM) {
    const rr_Model *m = prob->model;
    rr_Data *d = rr_data_create(m);
    const int nx = rr_model_nstates(m), n = rr_model_ncoords(m), nj = rr_model_njoints(m);
    double *y = malloc((size_t)(nx + n) * sizeof(double));
    rr_Gait g = rr_gait_constant(&prob->gait, prob->phase0);
    rr_Status st = d && y ? RR_OK : RR_ERR_MEMORY;
    if (st == RR_OK) st = rr_initial_state(m, &g, 0.0, prob->head, prob->nominal_rates, y, NULL, 0);
    if (st == RR_OK) {
      memcpy(y + nx, y, 3 * sizeof(double));
      rr_gait_reference(&g, 0.0, nj, y + nx + 3, NULL, NULL); /* on the reference at t = 0 */
      st = rr_center_of_mass(m, d, y + nx, start);
    }
    free(y);
    rr_data_destroy(d);
    if (st != RR_OK) return st;
  }
  *dist = hypot(t[0] - start[0], t[1] - start[1]);
  return RR_OK;
}

static int by_gap(const void *a, const void *b) {
  const rr__MapGait *x = a, *y = b;
  return (x->gap > y->gap) - (x->gap < y->gap);
}

/* what a guess candidate is (rr__MapGait.exact once simulated) */
enum { GUESS_MAP = 1, GUESS_PROBLEM = 2, GUESS_LIBRARY = 3 };

/* a map's work, and its reach in T and best speed, into g */
static void account(rr__PlanGuesses *g, const rr__GaitMap *map, double T) {
  g->simulations += map->simulations;
  g->map_simulations += map->simulations;
  g->rhs_evaluations += map->rhs_evaluations;
  g->best_reach = fmax(g->best_reach, rr__gait_map_reach(map, T));
  g->best_speed = fmax(g->best_speed, map->best_speed);
}

/* The best RR_GUESS_EXACT gaits of map simulated over the horizon onto
 * c[*n...] marked kind; the map's work and its own into g; map freed. */
static rr_Status from_map(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                          const volatile sig_atomic_t *interrupt, rr__GaitMap *map, int kind,
                          rr__PlanGuesses *g, rr__MapGait *c, int *n) {
  account(g, map, opt->horizon);
  rr_Status st = RR_OK;
  for (int i = 0; i < RR_GUESS_EXACT && i < map->n && st == RR_OK; i++) {
    char e[256] = "";
    const double before = g->simulations;
    rr_Status s = rr__gait_map_exact(prob, opt, &map->gaits[i].gait, map->rho, interrupt, &c[*n],
                                     &g->simulations, &g->rhs_evaluations, e, (int)sizeof e);
    g->map_simulations += g->simulations - before;
    if (s == RR_OK) c[(*n)++].exact = kind;
    else if (s == RR_ERR_INTERRUPTED || s == RR_ERR_MEMORY) st = s;
  }
  rr__gait_map_free(map);
  return st;
}

/* The map from prob->map_motions (gait_map.c), kept (g->map_library) when
 * a gait of it is inside plan.bounds and it does not put the target beyond
 * reach: a library's reach is its grid's, and the verdict is the simulated
 * map's to give. Otherwise g->map_note says why, and the map is simulated. */
static rr_Status library_map(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                             const volatile sig_atomic_t *interrupt, rr__PlanGuesses *g,
                             rr__GaitMap *map, char *err, int errlen) {
  memset(map, 0, sizeof *map);
  if (prob->nmap_motions <= 0) return RR_OK;
  rr_Status st = rr__gait_map_from_motions(prob, opt, interrupt, map, err, errlen);
  if (st != RR_OK) return st;
  const double reach = rr__gait_map_reach(map, opt->horizon);
  if (map->samples == 0)
    snprintf(g->map_note, sizeof g->map_note,
             "none of the library's %d gaits is inside plan.bounds (with |A| + |gamma| <= "
             "plan.joint_limit) with a finite motion: the gait-cycle map was simulated",
             prob->nmap_motions);
  else if (map->n == 0)
    snprintf(g->map_note, sizeof g->map_note,
             "none of the library's %d gaits inside plan.bounds gave a prediction (a shape the "
             "initial state cannot take): the gait-cycle map was simulated", map->samples);
  else if (g->distance > RR_MAP_REACH_FACTOR * reach + map->length)
    snprintf(g->map_note, sizeof g->map_note,
             "the library's %d gaits inside plan.bounds cover at most %.4g m in %.4g s, too "
             "little to judge a target %.4g m away: the gait-cycle map was simulated",
             map->samples, reach, opt->horizon, g->distance);
  else {
    g->map_library = 1;
    return RR_OK;
  }
  rr__gait_map_free(map); /* it simulated nothing */
  return RR_OK;
}

rr_Status rr__plan_guesses(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                           const volatile sig_atomic_t *interrupt, rr__PlanGuesses *g, char *err,
                           int errlen) {
  memset(g, 0, sizeof *g);
  g->own_heading = NAN;
  g->length = rr__gait_map_robot_length(prob->model);
  if (opt->guess == RR_GUESS_PROBLEM || prob->warm_params) return RR_OK;
  rr_Status st = target_distance(prob, &g->distance);
  if (st != RR_OK) return st;
  if (opt->guess == RR_GUESS_AUTO && g->distance < g->length) return RR_OK;
  /* auto: the problem's own gait first; one that ends near the target needs no map */
  rr__MapGait own;
  int have_own = 0;
  if (opt->guess == RR_GUESS_AUTO) {
    char e[256] = "";
    st = rr__gait_map_exact(prob, opt, &prob->gait, g->length / sqrt(12.0), interrupt, &own,
                            &g->simulations, &g->rhs_evaluations, e, (int)sizeof e);
    if (st == RR_ERR_INTERRUPTED || st == RR_ERR_MEMORY) return st;
    have_own = st == RR_OK;
    if (have_own) g->own_heading = own.end[2];
    if (have_own && own.gap <= RR_GUESS_NEAR * g->length) return RR_OK;
    /* any other failure of the own gait: the map below decides (st is reassigned) */
  }

  /* the map's best few (a library's, when one is given and serves) and the
   * problem's own gait, each simulated over the horizon: the predictions
   * rank, the simulations decide */
  rr__GaitMap map;
  rr__MapGait c[RR_GUESS_MAX];
  int n = 0;
  st = library_map(prob, opt, interrupt, g, &map, err, errlen);
  if (st == RR_OK && g->map_library) {
    st = from_map(prob, opt, interrupt, &map, GUESS_LIBRARY, g, c, &n);
  } else if (st == RR_OK) {
    st = rr__gait_map_build(prob, opt, g->distance, interrupt, &map, err, errlen);
    if (st == RR_OK && map.screened) {
      /* beyond reach: the nearest screened gait is what the result shows */
      account(g, &map, opt->horizon);
      g->used_map = g->beyond_reach = g->screened = 1;
      g->n = 1;
      g->gait[0] = map.gaits[0].gait;
      g->gap[0] = map.gaits[0].gap;
      snprintf(g->source[0], sizeof g->source[0], "map");
      rr__gait_map_free(&map);
      return RR_OK;
    }
    if (st == RR_OK) st = from_map(prob, opt, interrupt, &map, GUESS_MAP, g, c, &n);
    else account(g, &map, opt->horizon);
  }
  if (st != RR_OK) return st;
  g->used_map = 1;
  /* the problem's own gait among them */
  if (have_own) {
    c[n] = own;
    c[n++].exact = GUESS_PROBLEM;
  } else {
    char e[256] = "";
    rr_Status s = rr__gait_map_exact(prob, opt, &prob->gait, g->length / sqrt(12.0), interrupt,
                                     &c[n], &g->simulations, &g->rhs_evaluations, e, (int)sizeof e);
    if (s == RR_OK) c[n++].exact = GUESS_PROBLEM;
    else if (s == RR_ERR_INTERRUPTED || s == RR_ERR_MEMORY) return s;
  }
  qsort(c, (size_t)n, sizeof c[0], by_gap);
  static const char *const names[] = {"", "map", "problem", "library"};
  for (int i = 0; i < n; i++) {
    g->gait[i] = c[i].gait;
    g->gap[i] = c[i].gap;
    g->heading[i] = c[i].end[2];
    snprintf(g->source[i], sizeof g->source[i], "%s", names[c[i].exact]);
  }
  g->n = n;
  g->beyond_reach = g->distance > RR_MAP_REACH_FACTOR * g->best_reach + g->length;
  return RR_OK;
}

void rr__plan_guess_report(const rr__PlanGuesses *g, const rr_PlanProblem *prob,
                           const rr_PlanOptions *opt, rr_PlanResult *r) {
  snprintf(r->map, sizeof r->map, "%s", !g->used_map ? "" : g->map_library ? "library" : "grid");
  r->map_simulations = g->map_simulations;
  if (g->map_note[0] || prob->nmap_motions <= 0 || g->used_map)
    snprintf(r->map_note, sizeof r->map_note, "%s", g->map_note);
  else
    snprintf(r->map_note, sizeof r->map_note,
             "the plan needed no gait-cycle map (%s)",
             opt->guess == RR_GUESS_PROBLEM ? "plan.guess: problem"
             : prob->warm_params            ? "a warm start"
                                            : "plan.guess auto: the target is near, or the problem's gait ends near it");
}

void rr__plan_guess_aim(const rr__PlanGuesses *g, int k, rr_PlanProblem *prob) {
  double *t = &prob->target.pose[2];
  if (!g || isnan(*t) || (k == 0 && prob->warm_params)) return;
  /* start k's guess: the k-th; without guesses, start 0 is the problem's gait */
  const double h = k < g->n ? g->heading[k] : g->n == 0 && k == 0 ? g->own_heading : NAN;
  if (isfinite(h)) *t += 2.0 * RR_PI * round((h - *t) / (2.0 * RR_PI));
}

void rr__plan_guess_start(const rr__PlanGuesses *g, const rr_PlanProblem *prob,
                          const rr_PlanOptions *opt, int k, rr_GaitParams *out,
                          const char **source) {
  if (g && k < g->n) {
    *out = g->gait[k];
    *source = g->source[k];
    return;
  }
  /* past the guesses: the spread, whose start 0 (the problem's gait) is among them */
  int j = g && g->n > 0 ? k - g->n + 1 : k;
  rr__plan_guess(prob, opt, j, out);
  *source = j == 0 ? "problem" : "spread";
}

rr_Status rr__plan_beyond_reach(const rr_PlanProblem *prob, const rr_PlanOptions *opt,
                                const rr__PlanGuesses *g, const volatile sig_atomic_t *interrupt,
                                rr_PlanResult *r, char *err, int errlen) {
  if (!rr__plan_result_alloc(r, 1)) return RR_ERR_MEMORY;
  r->params[0] = g->n > 0 ? g->gait[0] : prob->gait;
  r->phases[0] = r->phase0 = prob->phase0;
  r->horizon = opt->horizon;
  r->mode = opt->mode;
  snprintf(r->solver, sizeof r->solver, "ipopt");
  snprintf(r->solver_status, sizeof r->solver_status, "Not_Started");
  snprintf(r->guess, sizeof r->guess, "%s", g->n > 0 ? g->source[0] : "problem");
  r->guess_gait = r->params[0];
  r->simulations = g->simulations;
  r->rhs_evaluations = g->rhs_evaluations;
  rr__plan_guess_report(g, prob, opt, r);
  rr_Status st;
  if (!rr__plan_verified(prob, opt, r, interrupt, "nearest gait", NULL, NULL, 0, &st)) {
    if (st != RR_OK) rr_plan_result_free(r); /* interrupted: no gait was verified */
    return st;
  }
  (void)err, (void)errlen;
  r->status = RR_PLAN_NOT_REACHED;
  const double factor = RR_MAP_REACH_FACTOR;
  snprintf(r->message, sizeof r->message,
           "beyond reach: the target is %.4g m from the start, and the %s gaits cover at most "
           "%.4g m in %.4g s (steady speed up to %.3g m/s): no gait within plan.bounds is "
           "expected to get there (the verdict needs more than %g times that plus one body "
           "length, %.4g m); the nearest of them, verified, misses by %.4g m",
           g->distance, g->screened ? "gait-cycle map's screened" : "gait-cycle map's", g->best_reach,
           opt->horizon, g->best_speed, factor, factor * g->best_reach + g->length, r->err_position);
  return RR_OK;
}

/* opt with Ipopt's max_iter at most cap: plan.ipopt's options, then
 * max_iter (the last setting wins in solve_ipopt.c); the items returned
 * (to free) back out->ipopt */
static rr_SolverOption *capped(const rr_PlanOptions *opt, long cap, rr_PlanOptions *out) {
  *out = *opt;
  rr_SolverOption *items = malloc((size_t)(opt->ipopt.n + 1) * sizeof *items);
  if (!items) return NULL;
  for (int i = 0; i < opt->ipopt.n; i++) {
    items[i] = opt->ipopt.items[i];
    if (!strcmp(items[i].name, "max_iter") && items[i].type == RR_OPT_INTEGER && items[i].integer < cap)
      cap = items[i].integer;
  }
  items[opt->ipopt.n] = (rr_SolverOption){"max_iter", RR_OPT_INTEGER, 0, cap, ""};
  out->ipopt.items = items;
  out->ipopt.n = opt->ipopt.n + 1;
  return items;
}

int rr__plan_guess_fallbacks(const rr__PlanGuesses *g, const rr_PlanOptions *opt, int tries) {
  if (!g->used_map || opt->starts >= tries) return opt->starts;
  return g->n < tries ? (g->n > opt->starts ? g->n : opt->starts) : tries;
}

int rr__plan_reach_first_applies(const rr__PlanGuesses *g, const rr_PlanProblem *prob, int k) {
  return g && g->used_map && k < g->n && !(k == 0 && prob->warm_params);
}

/* r becomes *won, a later solve of the same start k: the history of both
 * (won's numbered on from r's), the work of both, the start's guess kept;
 * 0 when out of memory for the history (r becomes won all the same) */
static int adopt(rr_PlanResult *r, rr_PlanResult *won, int k) {
  rr__history_as_polish(won, k, r->iterations);
  int ok = rr__history_append(r, won);
  free(won->history);
  won->history = r->history;
  won->nhistory = r->nhistory;
  r->history = NULL;
  r->nhistory = 0;
  won->simulations += r->simulations;
  won->rhs_evaluations += r->rhs_evaluations;
  won->iterations += r->iterations;
  won->start = k;
  memcpy(won->guess, r->guess, sizeof won->guess);
  won->guess_gait = r->guess_gait;
  rr_plan_result_free(r);
  *r = *won;
  return ok;
}

/* a later solve's work and history onto r (it lost) */
static int absorb(rr_PlanResult *r, rr_PlanResult *lost, int k) {
  rr__history_as_polish(lost, k, r->iterations);
  int ok = rr__history_append(r, lost);
  r->simulations += lost->simulations;
  r->rhs_evaluations += lost->rhs_evaluations;
  r->iterations += lost->iterations;
  return ok;
}

/* a later solve that lost: its work and history onto r, then freed; st, or
 * RR_ERR_MEMORY when the history could not grow */
static rr_Status absorb_lost(rr_PlanResult *r, rr_PlanResult *lost, int k, rr_Status st) {
  int ok = absorb(r, lost, k);
  rr_plan_result_free(lost);
  return st == RR_OK && !ok ? RR_ERR_MEMORY : st;
}

/* prob warm-started from res's gait */
static rr_PlanProblem warm_from(const rr_PlanProblem *prob, const rr_PlanResult *res) {
  rr_PlanProblem warm = *prob;
  warm.warm_params = res->params;
  warm.warm_nnodes = res->nnodes;
  warm.warm_horizon = res->horizon;
  return warm;
}

/* The polish *second stopped (its iteration cap) before it was feasible
 * again: its last gait corrected onto the constraints by Gauss-Newton, no
 * Ipopt iteration after it, and kept when it verifies at a lower objective
 * than the reach's gait r. *done: r is final (verified, or the correction's). */
static rr_Status land_polish(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                             const rr_PlanOptions *opt, int k,
                             const volatile sig_atomic_t *interrupt, const rr_PlanResult *second,
                             rr_PlanResult *r, int *done, int *minimized) {
  rr_PlanProblem warm = warm_from(prob, second);
  rr_PlanOptions fix;
  rr_SolverOption *fix_items = capped(opt, 0, &fix);
  if (!fix_items) return RR_ERR_MEMORY;
  rr_PlanResult third;
  memset(&third, 0, sizeof third);
  rr_Status st = solve(ctx, &warm, &fix, 0, RR_SOLVE_FULL, &third);
  free(fix_items);
  *done = 0;
  if (st == RR_OK && third.status == RR_PLAN_REACHED) {
    *done = 1;
    rr__plan_verified(prob, opt, r, interrupt, "returned gait", NULL, NULL, 0, &st);
    if (st == RR_OK && !(r->status == RR_PLAN_REACHED && r->objective <= third.objective)) {
      if (minimized) *minimized = 1;
      return adopt(r, &third, k) ? RR_OK : RR_ERR_MEMORY;
    }
  }
  return absorb_lost(r, &third, k, st);
}

rr_Status rr__plan_reach_first(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                               const rr_PlanOptions *opt, int k,
                               const volatile sig_atomic_t *interrupt, rr_PlanResult *r) {
  rr_PlanOptions reach;
  rr_SolverOption *items = capped(opt, RR_GUESS_REACH_MAX_ITER, &reach);
  if (!items) return RR_ERR_MEMORY;
  reach.objective = RR_OBJECTIVE_NONE;
  rr_Status st = solve(ctx, prob, &reach, k, RR_SOLVE_REACH, r);
  free(items);
  /* a plan without an objective is done: the capped reach was all of it */
  if (st != RR_OK || r->status == RR_PLAN_FAILED || opt->objective == RR_OBJECTIVE_NONE) return st;
  return rr__plan_polish(solve, ctx, prob, opt, k, interrupt, r);
}

/* rr__plan_polish; *minimized (when not NULL): r became a minimizing solve's
 * plan (the polish, or its correction onto the constraints) */
static rr_Status polish(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                        const rr_PlanOptions *opt, int k, const volatile sig_atomic_t *interrupt,
                        rr_PlanResult *r, int *minimized) {
  rr_Status st = RR_OK;
  if (minimized) *minimized = 0;
  if (r->status == RR_PLAN_REACHED) {
    /* minimize from the feasible gait: a warm start of the same problem */
    rr_PlanProblem warm = warm_from(prob, r);
    rr_PlanOptions polish;
    rr_SolverOption *polish_items = capped(opt, RR_GUESS_POLISH_ITER, &polish);
    if (!polish_items) return RR_ERR_MEMORY;
    /* no Gauss-Newton correction first: the start is feasible already, and a
     * correction that lands at once would return it unminimized */
    polish.newton = 0;
    rr_PlanResult second;
    memset(&second, 0, sizeof second);
    st = solve(ctx, &warm, &polish, 0, RR_SOLVE_POLISH, &second);
    free(polish_items);
    if (st == RR_OK && second.status == RR_PLAN_REACHED) {
      if (minimized) *minimized = 1;
      return adopt(r, &second, k) ? RR_OK : RR_ERR_MEMORY;
    }
    if (!absorb(r, &second, k) && st == RR_OK) st = RR_ERR_MEMORY;
    int done = 0;
    if (st == RR_OK && opt->newton && second.status == RR_PLAN_NOT_REACHED && second.nnodes > 0)
      st = land_polish(solve, ctx, prob, opt, k, interrupt, &second, r, &done, minimized);
    rr_plan_result_free(&second);
    if (st != RR_OK || done) return st;
  }
  /* the first solve's gait, its objective verified as the plan defines it */
  rr__plan_verified(prob, opt, r, interrupt, "returned gait", NULL, NULL, 0, &st);
  return st;
}

rr_Status rr__plan_polish(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                          const rr_PlanOptions *opt, int k, const volatile sig_atomic_t *interrupt,
                          rr_PlanResult *r) {
  return polish(solve, ctx, prob, opt, k, interrupt, r, NULL);
}

rr_Status rr__plan_reach_fallback(rr__PlanSolveFn solve, void *ctx, const rr_PlanProblem *prob,
                                  const rr_PlanOptions *opt, int k,
                                  const volatile sig_atomic_t *interrupt, rr_PlanResult *r) {
  if (interrupt && *interrupt) return RR_OK; /* stopped: the first result stands */
  rr_PlanOptions reach = *opt, again = *opt;
  reach.objective = RR_OBJECTIVE_NONE;
  reach.derivative_check = again.derivative_check = 0; /* the first solve checked */
  rr_PlanResult second;
  rr__plan_result_blank(&second);
  rr_Status st = solve(ctx, prob, &reach, k, RR_SOLVE_FULL, &second);
  int minimized = 0;
  if (st == RR_OK && second.status == RR_PLAN_REACHED)
    st = polish(solve, ctx, prob, &again, k, interrupt, &second, &minimized);
  if (st == RR_OK && second.status == RR_PLAN_REACHED) {
    const size_t used = strlen(second.message);
    snprintf(second.message + used, sizeof second.message - used,
             "; the start's solve with the objective ended infeasible, so it reached the target "
             "first (objective none)%s",
             minimized ? " and minimized from there"
                       : "; minimizing from there found no better verified gait, so this is the "
                         "reach's gait, its objective verified");
    return adopt(r, &second, k) ? RR_OK : RR_ERR_MEMORY;
  }
  /* a failure of the second attempt is reported with its own message */
  if (st != RR_OK) snprintf(r->message, sizeof r->message, "%s", second.message);
  return absorb_lost(r, &second, k, st);
}
