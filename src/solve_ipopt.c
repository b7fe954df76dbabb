/* solve_ipopt.c: the shooting NLP solved by Ipopt through its C interface.
 *
 * Every Ipopt call is in this file (3.14 changes Bool and the option
 * keywords' constness: a port is this one file). The Hessian is Ipopt's
 * limited-memory quasi-Newton; eval_h exists only because 3.11 insists. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <IpStdCInterface.h>

#include "solve_ipopt.h"

typedef struct Ctx {
  rr_Shooting *sh;
  rr_PlanCallback cb;
  void *user;
  int start, starts;
  const volatile sig_atomic_t *interrupt;
  rr__History *hist;    /* every iteration, or NULL */
  int iterations;
  int stopped;          /* the callback or an interrupt asked to stop */
  rr_Status eval_status;/* the last failed evaluation */
  char eval_err[512];
  double t0;
  int stall;            /* the stall rule from this iteration on; 0: none */
  int stalled;
  double least[RR_IPOPT_STALL_WINDOW + 1]; /* the least violation so far, at the last iterations */
} Ctx;

static double now(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static Bool failed(Ctx *c, rr_Status st) {
  c->eval_status = st;
  snprintf(c->eval_err, sizeof c->eval_err, "%s", rr_shooting_error(c->sh));
  return FALSE;
}

static Bool eval_f(Index n, Number *x, Bool new_x, Number *f, UserDataPtr u) {
  (void)n;
  (void)new_x;
  Ctx *c = u;
  rr_Status st = rr_shooting_objective(c->sh, x, f);
  return st == RR_OK ? TRUE : failed(c, st);
}

static Bool eval_grad_f(Index n, Number *x, Bool new_x, Number *grad, UserDataPtr u) {
  (void)n;
  (void)new_x;
  Ctx *c = u;
  rr_Status st = rr_shooting_gradient(c->sh, x, grad);
  return st == RR_OK ? TRUE : failed(c, st);
}

static Bool eval_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr u) {
  (void)n;
  (void)new_x;
  (void)m;
  Ctx *c = u;
  rr_Status st = rr_shooting_constraints(c->sh, x, g);
  return st == RR_OK ? TRUE : failed(c, st);
}

static Bool eval_jac_g(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow,
                       Index *jCol, Number *values, UserDataPtr u) {
  (void)n;
  (void)new_x;
  (void)m;
  (void)nele;
  Ctx *c = u;
  if (!values) {
    rr_shooting_jacobian_structure(c->sh, iRow, jCol);
    return TRUE;
  }
  rr_Status st = rr_shooting_jacobian(c->sh, x, values);
  return st == RR_OK ? TRUE : failed(c, st);
}

/* never called with a limited-memory Hessian, but 3.11 needs the pointer */
static Bool eval_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda,
                   Bool new_lambda, Index nele, Index *iRow, Index *jCol, Number *values,
                   UserDataPtr u) {
  (void)n, (void)x, (void)new_x, (void)obj_factor, (void)m, (void)lambda, (void)new_lambda;
  (void)nele, (void)iRow, (void)jCol, (void)values, (void)u;
  return FALSE;
}

static Bool intermediate(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du,
                         Number mu, Number d_norm, Number reg, Number alpha_du, Number alpha_pr,
                         Index ls_trials, UserDataPtr u) {
  (void)alg_mod, (void)inf_du, (void)mu, (void)d_norm, (void)reg, (void)alpha_du;
  (void)alpha_pr, (void)ls_trials;
  Ctx *c = u;
  c->iterations = iter;
  rr__history_add(c->hist, iter, obj, inf_pr);
  if (c->interrupt && *c->interrupt) {
    c->stopped = 1;
    return FALSE;
  }
  if (c->cb) {
    rr_PlanProgress p = {c->start, c->starts, iter, obj, inf_pr, now() - c->t0};
    if (c->cb(&p, c->user)) {
      c->stopped = 1;
      return FALSE;
    }
  }
  if (c->stall > 0) {
    /* least[iter mod (W + 1)]: the least violation up to iter */
    const int W = RR_IPOPT_STALL_WINDOW, at = iter % (W + 1);
    const double prev = iter > 0 ? c->least[(iter - 1) % (W + 1)] : HUGE_VAL;
    c->least[at] = fmin(prev, inf_pr);
    if (iter >= c->stall && iter >= W &&
        !(c->least[at] < RR_IPOPT_STALL_RATIO * c->least[(iter - W) % (W + 1)])) {
      c->stalled = 1;
      return FALSE;
    }
  }
  return TRUE;
}

static const char *status_name(int code) {
  switch (code) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Unrecoverable_Exception: return "Unrecoverable_Exception";
    case NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Insufficient_Memory: return "Insufficient_Memory";
    case Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

/* option keywords are char * in 3.11: copy them into writable buffers */
static int set_num(IpoptProblem p, const char *key, double v) {
  char k[64];
  snprintf(k, sizeof k, "%s", key);
  return AddIpoptNumOption(p, k, v);
}
static int set_int(IpoptProblem p, const char *key, long v) {
  char k[64];
  snprintf(k, sizeof k, "%s", key);
  return AddIpoptIntOption(p, k, (Int)v);
}
static int set_str(IpoptProblem p, const char *key, const char *v) {
  char k[64], s[64];
  snprintf(k, sizeof k, "%s", key);
  snprintf(s, sizeof s, "%s", v);
  return AddIpoptStrOption(p, k, s);
}

/* Options refused in plan.ipopt: they write or read files, or print to the
 * standard output the CLI writes results to, all outside the outputs the
 * user named (issue 12). Names by prefix or suffix catch the solver
 * packages' own (ma57_print_level, pardiso_msglvl, ...). And an exact
 * Hessian, which Ipopt would ask of eval_h, which computes none. */
static const char *refused_option(const rr_SolverOption *o) {
  static const char *const names[] = {"output_file", "option_file_name",
                                      "print_options_documentation", "print_user_options",
                                      "print_level", "file_print_level", "print_info_string",
                                      "print_timing_statistics", "print_frequency_iter",
                                      "print_frequency_time", "print_options_latex_mode",
                                      "derivative_test_print_all", "inf_pr_output", "sb",
                                      "suppress_all_output"};
  static const char *const suffixes[] = {"_file", "_file_name", "_print_level", "_msglvl", "lib"};
  const char *n = o->name;
  size_t len = strlen(n);
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (strcmp(n, names[i]) == 0 || strncmp(n, "print_", 6) == 0)
      return "Ipopt would read or write a file, or print, outside what rootless is given";
  for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; i++) {
    size_t k = strlen(suffixes[i]);
    if (len >= k && strcmp(n + len - k, suffixes[i]) == 0)
      return "Ipopt would read or write a file, or print, outside what rootless is given";
  }
  /* values that make Ipopt load a shared library from the library path */
  int str = o->type == RR_OPT_STRING;
  if (strcmp(n, "linear_solver") == 0 && (!str || strcmp(o->string, "mumps") != 0))
    return "only mumps, built in (the others load a shared library at run time)";
  if (strcmp(n, "linear_system_scaling") == 0 && str && strcmp(o->string, "mc19") == 0)
    return "mc19 loads HSL, a shared library, at run time";
  if (strcmp(n, "nlp_scaling_method") == 0 && str && strcmp(o->string, "equilibration-based") == 0)
    return "equilibration-based loads HSL, a shared library, at run time";
  /* not a hazard, but Ipopt would end Invalid_Option at the solve, far from the file */
  if (strcmp(n, "hessian_approximation") == 0 && (!str || strcmp(o->string, "limited-memory") != 0))
    return "only limited-memory (rootless gives Ipopt no Hessian of the Lagrangian)";
  return NULL;
}

/* the throwaway problem of rr__ipopt_options_check: min x^2 on [-1, 1] */
static Bool tf(Index n, Number *x, Bool new_x, Number *f, UserDataPtr u) {
  (void)n, (void)new_x, (void)u;
  *f = x[0] * x[0];
  return TRUE;
}
static Bool tgradf(Index n, Number *x, Bool new_x, Number *g, UserDataPtr u) {
  (void)n, (void)new_x, (void)u;
  g[0] = 2 * x[0];
  return TRUE;
}
static Bool tg(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr u) {
  (void)n, (void)x, (void)new_x, (void)m, (void)g, (void)u;
  return TRUE;
}
static Bool tjac(Index n, Number *x, Bool new_x, Index m, Index nele, Index *r, Index *c,
                 Number *v, UserDataPtr u) {
  (void)n, (void)x, (void)new_x, (void)m, (void)nele, (void)r, (void)c, (void)v, (void)u;
  return TRUE;
}
static Bool th(Index n, Number *x, Bool new_x, Number of, Index m, Number *l, Bool new_l,
               Index nele, Index *r, Index *c, Number *v, UserDataPtr u) {
  (void)n, (void)x, (void)new_x, (void)m, (void)l, (void)new_l, (void)nele, (void)u;
  if (r) {
    r[0] = c[0] = 0;
  } else {
    v[0] = 2 * of;
  }
  return TRUE;
}

static int set_option(IpoptProblem p, const rr_SolverOption *s) {
  return s->type == RR_OPT_NUMBER    ? set_num(p, s->name, s->number)
         : s->type == RR_OPT_INTEGER ? (set_int(p, s->name, s->integer) ||
                                        set_num(p, s->name, (double)s->integer))
                                     : set_str(p, s->name, s->string);
}

int rr__ipopt_options_check(rr_SolverOptions *opts, int *bad, char *msg, size_t len) {
  *bad = -1;
  for (int i = 0; i < opts->n; i++) {
    const char *why = refused_option(&opts->items[i]);
    if (why) {
      *bad = i;
      snprintf(msg, len, "refused: %s", why);
      return 1;
    }
  }
  if (opts->n == 0) return 0;
  /* Ipopt prints a rejected option's documentation through its console
   * journal, at set time; the journal's level follows print_level only
   * once a solve has initialised the application: so one silent solve of
   * a one-variable problem first */
  Number lo = -1, hi = 1, x = 0.5;
  IpoptProblem p = CreateIpoptProblem(1, &lo, &hi, 0, NULL, NULL, 0, 1, 0, tf, tg, tgradf, tjac, th);
  if (!p) {
    snprintf(msg, len, "out of memory");
    return 1;
  }
  set_str(p, "option_file_name", "");
  set_str(p, "sb", "yes");
  set_int(p, "print_level", 0);
  set_int(p, "max_iter", 0);
  IpoptSolve(p, &x, NULL, NULL, NULL, NULL, NULL, NULL);
  for (int i = 0; i < opts->n && *bad < 0; i++) {
    rr_SolverOption *o = &opts->items[i];
    /* an integer-looking value of a real option (obj_scaling_factor: 2) is
     * a number from here on: set_option tries it as an integer first, and in
     * a solve's fresh application that refusal is printed, documentation and
     * all, on the standard output the CLI writes its result to */
    int ok = o->type == RR_OPT_INTEGER ? set_int(p, o->name, o->integer) : set_option(p, o);
    if (!ok && o->type == RR_OPT_INTEGER && set_num(p, o->name, (double)o->integer)) {
      o->number = (double)o->integer;
      o->type = RR_OPT_NUMBER;
      ok = 1;
    }
    if (!ok) *bad = i;
  }
  FreeIpoptProblem(p);
  if (*bad < 0) return 0;
  snprintf(msg, len, "not accepted by Ipopt: no such option, a value of the wrong type, or out "
                     "of its range (see Ipopt's options reference)");
  return 1;
}

static int apply_options(IpoptProblem p, const rr_PlanOptions *o, double viol, char *err,
                         size_t errlen) {
  /* our defaults first, the problem file's plan.ipopt over them */
  set_str(p, "option_file_name", ""); /* never read an ipopt.opt from the working directory */
  set_str(p, "sb", "yes");
  set_int(p, "print_level", 0);
  set_str(p, "hessian_approximation", "limited-memory");
  /* measured on the shipped problems (results/BENCHMARKS.md): the monotone
   * barrier update is steadier than the adaptive one on these nonconvex
   * gait problems, and a tolerance near the integration noise (rtol 1e-7
   * while iterating) stops where further digits are noise; the terminal
   * constraint itself is held to a tenth of the target tolerance */
  set_str(p, "mu_strategy", "monotone");
  set_num(p, "tol", 1e-4);
  set_num(p, "acceptable_tol", 1e-3);
  set_num(p, "constr_viol_tol", viol);
  set_int(p, "max_iter", 200);
  for (int i = 0; i < o->ipopt.n; i++) {
    const rr_SolverOption *s = &o->ipopt.items[i];
    if (!set_option(p, s)) {
      snprintf(err, errlen,
               "plan.ipopt.%s: Ipopt does not accept this option or value (see Ipopt's "
               "options reference)",
               s->name);
      return 0;
    }
  }
  return 1;
}

rr_Status rr_solve_ipopt(rr_Shooting *sh, const rr_PlanOptions *opt, double viol, double *z,
                         int stall, rr_PlanCallback cb, void *user, int start, int starts,
                         const volatile sig_atomic_t *interrupt, rr__History *hist,
                         rr_IpoptOutcome *out,
                         char *err, size_t errlen) {
  const int n = rr_shooting_nvar(sh), m = rr_shooting_ncon(sh);
  memset(out, 0, sizeof *out);
  double *buf = malloc((size_t)(4 * n + 4 * m) * sizeof(double));
  if (!buf) {
    snprintf(err, errlen, "out of memory");
    return RR_ERR_MEMORY;
  }
  double *zl = buf, *zu = zl + n, *gl = zu + n, *gu = gl + m, *g = gu + m, *mult_g = g + m;
  double *mult_zl = mult_g + m, *mult_zu = mult_zl + n;
  rr_shooting_bounds(sh, zl, zu, gl, gu);
  /* the guess inside the bounds */
  for (int v = 0; v < n; v++) z[v] = fmin(fmax(z[v], zl[v]), zu[v]);
  IpoptProblem p = CreateIpoptProblem(n, zl, zu, m, gl, gu, rr_shooting_nnz(sh), 0, 0, eval_f,
                                      eval_g, eval_grad_f, eval_jac_g, eval_h);
  if (!p) {
    free(buf);
    snprintf(err, errlen, "Ipopt could not create the problem");
    return RR_ERR_SOLVER;
  }
  if (!apply_options(p, opt, viol, err, errlen)) {
    FreeIpoptProblem(p);
    free(buf);
    return RR_ERR_INPUT;
  }
  Ctx c = {sh, cb, user, start, starts, interrupt, hist, 0, 0, RR_OK, "", now(), stall, 0, {0}};
  SetIntermediateCallback(p, intermediate);
  double obj = 0;
  enum ApplicationReturnStatus code = IpoptSolve(p, z, g, &obj, mult_g, mult_zl, mult_zu, &c);
  FreeIpoptProblem(p);
  free(buf);
  out->code = (int)code;
  out->infeasible = code == Infeasible_Problem_Detected;
  out->stalled = c.stalled && code == User_Requested_Stop;
  snprintf(out->status, sizeof out->status, "%s", out->stalled ? "Stalled" : status_name((int)code));
  out->iterations = c.iterations;
  out->objective = obj;
  out->interrupted = c.stopped && interrupt && *interrupt;
  out->eval_status = c.eval_status;
  snprintf(out->eval_error, sizeof out->eval_error, "%s", c.eval_err);
  if (code == Invalid_Option) {
    snprintf(err, errlen, "Ipopt rejected the options of plan.ipopt together, at the solve "
                          "(each was accepted alone; see Ipopt's options reference)");
    return RR_ERR_INPUT;
  }
  return RR_OK;
}
