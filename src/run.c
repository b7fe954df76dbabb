/* run.c: one simulation sampled at the output step, into a callback or a
 * caller's array (rootless/run.h); the loop behind `rootless simulate`,
 * `analyze` and `plan --trajectory`. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rootless/run.h"
#include "rootless/trajectory.h"

static double now(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

long rr_run_nsamples(double duration, double output_step) {
  if (!(duration > 0) || !(output_step > 0) || !isfinite(duration)) return 0;
  double n = ceil(duration / output_step - 1e-9);
  if (!(n < (double)(LONG_MAX / 2))) return -1;
  return (long)n + 1;
}

rr_Status rr_run_sim(rr_Sim *sim, const rr_Model *m, const rr_Gait *g, const double *y0,
                     double duration, double output_step, rr_SampleFn fn, void *user,
                     const volatile sig_atomic_t *interrupt, rr_RunResult *res) {
  const double t0 = now();
  memset(res, 0, sizeof *res);
  const long n = rr_run_nsamples(duration, output_step);
  if (n <= 0) {
    res->status = RR_ERR_INPUT;
    snprintf(res->message, sizeof res->message,
             "a run of %g s sampled every %g s: %s", duration, output_step,
             n == 0 ? "both must be finite and > 0" : "too many samples");
    return res->status;
  }
  const int nx = rr_model_nstates(m), nj = rr_model_njoints(m);
  double *y = malloc((size_t)(nx + 3 * nj) * sizeof(double));
  rr_Data *d = rr_data_create(m);
  rr_Observation o;
  double th1 = 0;
  int have_th1 = 0, started = 0;
  rr_Status st = RR_OK;
  if (!y || !d) {
    st = RR_ERR_MEMORY;
    snprintf(res->message, sizeof res->message, "out of memory");
    goto done;
  }
  o.q = y + nx;
  o.qd = o.q + nj;
  o.tau = o.qd + nj;
  memcpy(y, y0, (size_t)nx * sizeof(double));
  if (interrupt) rr_sim_set_interrupt(sim, interrupt);
  if ((st = rr_sim_reset(sim, 0.0, y, g)) != RR_OK) {
    snprintf(res->message, sizeof res->message, "%s", rr_sim_error(sim));
    goto done;
  }
  started = 1;
  for (long k = 0; k < n; k++) {
    const double t = k == n - 1 ? duration : (double)k * output_step;
    /* here too, not only in the right-hand side: between close output times
     * CVODES interpolates without calling it */
    if (interrupt && *interrupt) {
      st = RR_ERR_INTERRUPTED;
      snprintf(res->message, sizeof res->message, "interrupted at t = %.6g s", res->t_end);
      break;
    }
    if (k > 0 && (st = rr_sim_advance(sim, t, y)) != RR_OK) {
      snprintf(res->message, sizeof res->message, "%s", rr_sim_error(sim));
      break;
    }
    st = rr_observe(m, d, g, t, y, have_th1 ? &th1 : NULL, &o);
    if (st != RR_OK) {
      snprintf(res->message, sizeof res->message, "at t = %.6g s: %s", t, rr_data_error(d));
      break;
    }
    if (o.rpr_defined) {
      th1 = o.rpr[0];
      have_th1 = 1;
    }
    res->t_end = t;
    res->samples++;
    if (fn && fn(&o, y, user)) {
      st = RR_ERR_INTERRUPTED;
      snprintf(res->message, sizeof res->message, "stopped by the sample callback at t = %.6g s", t);
      break;
    }
  }
done:
  if (started) {
    rr_sim_quadratures(sim, res->quad, NULL);
    rr_sim_stats(sim, &res->stats);
  }
  rr_data_destroy(d);
  free(y);
  res->wall_time = now() - t0;
  return res->status = st;
}

rr_Status rr_run(const rr_Model *m, const rr_Gait *g, const rr_SimOptions *opt,
                 const double head[3], rr_NominalRates rates, rr_SampleFn fn, void *user,
                 const volatile sig_atomic_t *interrupt, rr_RunResult *res) {
  memset(res, 0, sizeof *res);
  double *y0 = malloc((size_t)rr_model_nstates(m) * sizeof(double));
  rr_Sim *sim = y0 ? rr_sim_create(m, opt, res->message, sizeof res->message) : NULL;
  if (!sim) {
    free(y0);
    if (!y0) snprintf(res->message, sizeof res->message, "out of memory");
    return res->status = y0 ? RR_ERR_INPUT : RR_ERR_MEMORY;
  }
  rr_Status st = rr_initial_state(m, g, 0.0, head, rates, y0, res->message, sizeof res->message);
  if (st == RR_OK)
    st = rr_run_sim(sim, m, g, y0, opt->duration, opt->output_step, fn, user, interrupt, res);
  rr_sim_destroy(sim);
  free(y0);
  return res->status = st;
}

/* The sampling of a problem's run: its own, or for a plan's gait over the
 * plan's horizon (the output step at most the horizon, as rr_replay does). */
static void run_times(const rr_Problem *p, const rr_PlanResult *plan, double *T, double *dt) {
  *T = plan ? plan->horizon : p->sim.duration;
  *dt = plan && p->sim.output_step > plan->horizon ? plan->horizon : p->sim.output_step;
}

long rr_problem_nsamples(const rr_Problem *p, const rr_PlanResult *plan) {
  double T, dt;
  run_times(p, plan, &T, &dt);
  return rr_run_nsamples(T, dt);
}

/* a plan's samples through rr_replay, counted as rr_run_sim counts them */
typedef struct Counted {
  rr_SampleFn fn;
  void *user;
  rr_RunResult *res;
} Counted;

static int counted(const rr_Observation *o, const double *y, void *user) {
  Counted *c = user;
  c->res->t_end = o->t;
  c->res->samples++;
  return c->fn ? c->fn(o, y, c->user) : 0;
}

/* A plan's gait: the planner's verification run itself (rr_replay with
 * rr_plan_replay_options), sampled at the output step. */
static rr_Status plan_run(const rr_Problem *p, const rr_Model *m, const rr_PlanResult *plan,
                          rr_SampleFn fn, void *user, const volatile sig_atomic_t *interrupt,
                          rr_RunResult *res) {
  const double t0 = now();
  rr_PlanProblem prob;
  rr_problem_plan_input(p, m, &prob);
  rr_ReplayOptions ro = rr_plan_replay_options(&prob, &p->plan);
  ro.sample_step = p->sim.output_step;
  rr_Gait g = rr_plan_result_gait(plan);
  Counted c = {fn, user, res};
  rr_ReplayResult v;
  rr_Status st = rr_replay(m, &g, plan->horizon, p->head, p->nominal_rates, &ro, counted, &c,
                           interrupt, &v, res->message, sizeof res->message);
  memcpy(res->quad, v.quad, sizeof res->quad);
  res->stats = v.stats;
  res->wall_time = now() - t0;
  return res->status = st;
}

rr_Status rr_problem_run(const rr_Problem *p, const rr_PlanResult *plan, rr_SampleFn fn,
                         void *user, const volatile sig_atomic_t *interrupt, rr_RunResult *res) {
  memset(res, 0, sizeof *res);
  if (plan && (!plan->params || plan->nnodes < 1)) {
    snprintf(res->message, sizeof res->message, "the plan result holds no gait");
    return res->status = RR_ERR_INPUT;
  }
  rr_Model *m = rr_model_create(&p->model, res->message, sizeof res->message);
  if (!m) return res->status = RR_ERR_INPUT;
  rr_Status st;
  if (plan) {
    st = plan_run(p, m, plan, fn, user, interrupt, res);
  } else {
    rr_Gait g = rr_gait_constant(&p->gait, p->phase0);
    st = rr_run(m, &g, &p->sim, p->head, p->nominal_rates, fn, user, interrupt, res);
  }
  rr_model_destroy(m);
  return st;
}

typedef struct Rows {
  double *rows;
  int nj, ncols;
  long at;
  rr_SampleFn fn;
  void *user;
  rr_Status st;
  char err[160];
} Rows;

static int row(const rr_Observation *o, const double *y, void *user) {
  Rows *r = user;
  r->st = rr_trajectory_fill_row(o, r->nj, r->rows + (size_t)r->at * (size_t)r->ncols, r->err,
                                 sizeof r->err);
  if (r->st != RR_OK) return 1;
  r->at++;
  return r->fn ? r->fn(o, y, r->user) : 0;
}

rr_Status rr_problem_simulate(const rr_Problem *p, const rr_PlanResult *plan, double *rows,
                              long maxrows, rr_SampleFn fn, void *user,
                              const volatile sig_atomic_t *interrupt, rr_RunResult *res) {
  memset(res, 0, sizeof *res);
  long n = rr_problem_nsamples(p, plan);
  if (n <= 0 || !rows || maxrows < n) {
    snprintf(res->message, sizeof res->message,
             "the array holds %ld rows; the run gives %ld samples", rows ? maxrows : 0, n);
    return res->status = RR_ERR_INPUT;
  }
  Rows r = {rows, p->links - 1, rr_trajectory_ncols(p->links - 1), 0, fn, user, RR_OK, ""};
  rr_Status st = rr_problem_run(p, plan, row, &r, interrupt, res);
  if (r.st != RR_OK) {
    snprintf(res->message, sizeof res->message, "the trajectory is not finite: %s", r.err);
    st = res->status = r.st;
  }
  return st;
}
