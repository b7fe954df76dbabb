/* cmd_analyze.c: `rootless analyze PROBLEM.yaml [--at T]`: the position-
 * orientation constraint (Eq. 6-11) at one time, and how well its forms
 * agree with the full forward dynamics along the whole run. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "rootless/decompose.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: rootless analyze PROBLEM.yaml [--set KEY=VALUE]... [--at T] [--quiet]\n\n"
          "Simulate the problem and print, to standard output:\n"
          "  - at time T (default: the end of the run) the decomposition of MODEL.md\n"
          "    section 5: M_vv, M_va, M_aa, c_v, c_a, tau_vf, tau_af, tau_a, the Schur\n"
          "    complement S, M_cr (Eq. 10), theta_dot^T C_VA theta_dot (Eq. 11), and\n"
          "    theta_v_ddot from the forward dynamics, Eq. 11's general form and Eq. 11\n"
          "    as printed in the paper;\n"
          "  - along the run (every output step) the largest Eq. 7 residual and the\n"
          "    largest differences between Eq. 11 and the forward dynamics.\n"
          "Eq. 11 as printed neglects ground forces and joint damping: it agrees to\n"
          "round-off only with friction.model none and drive.damping 0. It does not\n"
          "apply to drive.type prescribed (K -> infinity: M_cr is unbounded, theta_s -\n"
          "theta_a zero); there Eq. 7 with the joints on the reference, theta_v_ddot =\n"
          "M_vv^-1 (tau_vf - c_v - M_va theta_s_ddot), is compared instead.\n\n"
          "options:\n"
          "  --at T            time of the decomposition (s), 0 <= T <= simulation.duration\n"
          "  --set KEY=VALUE   override a problem key (repeatable)\n"
          "  --quiet           no progress line\n"
          "  --help            this text\n\n"
          "exit codes: 0 ok, 2 bad input, 3 numerical failure, 130 interrupted\n");
}

static void print_matrix(const char *name, const double *A, int rows, int cols) {
  printf("  %s (%d x %d):\n", name, rows, cols);
  for (int i = 0; i < rows; i++) {
    printf("   ");
    for (int j = 0; j < cols; j++) printf(" %12.5e", A[i * cols + j]);
    printf("\n");
  }
}

static double norm(const double *v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += v[i] * v[i];
  return sqrt(s);
}

static double diff3(const double *a, const double *b) {
  double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  return norm(d, 3);
}

typedef struct Checks {
  const rr_Model *m;
  const rr_Gait *g;
  rr_Data *d;
  rr_Decomposition *dec;
  rr_Status status;
  char message[512];
  long samples;
  double eq7, eq11_general, eq11_paper; /* largest relative values */
  double eq7_t, general_t, paper_t;      /* eq11_paper, paper_t: the prescribed form
                                          * for a prescribed drive */
} Checks;

/* the decomposition of state y at time t */
static rr_Status decompose_at(const rr_Model *m, const rr_Gait *g, rr_Data *d, double t,
                              const double *y, rr_Decomposition *dec) {
  const int nj = rr_model_njoints(m), n = rr_model_ncoords(m);
  double *ref = malloc((size_t)(3 * nj) * sizeof(double));
  if (!ref) return RR_ERR_MEMORY;
  rr_gait_reference(g, t, nj, ref, ref + nj, ref + 2 * nj);
  const int compliant = rr_model_drive(m) == RR_DRIVE_COMPLIANT;
  rr_Status st = rr_decompose(m, d, y, y + (compliant ? n : 3), ref, ref + nj, ref + 2 * nj, dec);
  free(ref);
  return st;
}

static int check_sample(const rr_Observation *o, const double *y, void *user) {
  Checks *c = user;
  rr_Decomposition *dec = c->dec;
  c->status = decompose_at(c->m, c->g, c->d, o->t, y, dec);
  if (c->status != RR_OK) {
    snprintf(c->message, sizeof c->message, "at t = %g s: %s", o->t, rr_data_error(c->d));
    return 1;
  }
  /* Eq. 7 relative to the size of its terms, Eq. 11 relative to theta_v_ddot */
  double scale = norm(dec->cv, 3) + norm(dec->tau_vf, 3) + 1e-300;
  double Mt[3];
  for (int i = 0; i < 3; i++)
    Mt[i] = dec->Mvv[3 * i] * dec->thetaddot_v[0] + dec->Mvv[3 * i + 1] * dec->thetaddot_v[1] +
            dec->Mvv[3 * i + 2] * dec->thetaddot_v[2];
  scale += norm(Mt, 3);
  double r7 = norm(dec->eq7_residual, 3) / scale;
  double acc = norm(dec->thetaddot_v, 3) + 1e-300;
  double rg = diff3(dec->eq11_general, dec->thetaddot_v) / acc;
  double rp = diff3(dec->spring_form ? dec->eq11_paper : dec->prescribed_v, dec->thetaddot_v) / acc;
  if (r7 > c->eq7) { c->eq7 = r7; c->eq7_t = o->t; }
  if (rg > c->eq11_general) { c->eq11_general = rg; c->general_t = o->t; }
  if (rp > c->eq11_paper) { c->eq11_paper = rp; c->paper_t = o->t; }
  c->samples++;
  return 0;
}

static void print_decomposition(const rr_Decomposition *dec, double t, const double *y) {
  int nj = dec->nj;
  printf("decomposition at t = %.9g s\n", t);
  printf("  theta_v       = (%.9g, %.9g, %.9g)\n", y[0], y[1], y[2]);
  print_matrix("M_vv", dec->Mvv, 3, 3);
  print_matrix("M_va", dec->Mva, 3, nj);
  print_matrix("M_aa", dec->Maa, nj, nj);
  print_matrix("c_v", dec->cv, 1, 3);
  print_matrix("c_a", dec->ca, 1, nj);
  print_matrix("tau_vf", dec->tau_vf, 1, 3);
  print_matrix("tau_af", dec->tau_af, 1, nj);
  print_matrix("tau_a", dec->tau_a, 1, nj);
  print_matrix("S = M_vv - M_va M_aa^-1 M_av", dec->S, 3, 3);
  if (dec->spring_form)
    print_matrix("M_cr = -S^-1 M_va M_aa^-1 K_a (Eq. 10)", dec->Mcr, 3, nj);
  else
    printf("  M_cr (Eq. 10): not defined for a prescribed drive (K -> infinity)\n");
  print_matrix("theta_dot^T C_VA theta_dot (Eq. 11)", dec->cva, 1, 3);
  printf("  theta_v_ddot:\n");
  printf("    forward dynamics (Eq. 1)  %14.7e %14.7e %14.7e\n", dec->thetaddot_v[0],
         dec->thetaddot_v[1], dec->thetaddot_v[2]);
  printf("    Eq. 11, general form      %14.7e %14.7e %14.7e\n", dec->eq11_general[0],
         dec->eq11_general[1], dec->eq11_general[2]);
  if (dec->spring_form)
    printf("    Eq. 11 as printed         %14.7e %14.7e %14.7e%s\n", dec->eq11_paper[0],
           dec->eq11_paper[1], dec->eq11_paper[2],
           dec->paper_applies ? "" : "   (neglects tau_f and D here)");
  else
    printf("    Eq. 7, theta_a = theta_s  %14.7e %14.7e %14.7e   (prescribed: M_vv^-1 (tau_vf - "
           "c_v - M_va theta_s_ddot))\n"
           "    Eq. 11 as printed         does not apply to a prescribed drive\n",
           dec->prescribed_v[0], dec->prescribed_v[1], dec->prescribed_v[2]);
  print_matrix("Eq. 7 residual", dec->eq7_residual, 1, 3);
}

static int on_opt(int val, const char *arg, void *user) {
  (void)val;
  if (rr_cli_parse_double(arg, (double *)user) != 0) {
    rr_cli_error("analyze", "--at: '%s' is not a finite number", arg);
    return RR_EXIT_INPUT;
  }
  return -1;
}

int rr_cmd_analyze(int argc, char **argv) {
  static const struct option extra[] = {{"at", required_argument, NULL, 256},
                                        {NULL, 0, NULL, 0}};
  rr_CommonArgs a;
  double at = NAN;
  int code = rr_cli_parse("analyze", argc, argv, extra, on_opt, &at, usage, &a);
  if (code >= 0) {
    rr_cli_args_free(&a);
    return code;
  }
  rr_Problem *p = rr_cli_load_problem("analyze", &a, &code);
  int quiet = a.quiet;
  rr_cli_args_free(&a);
  if (!p) return code;
  if (isnan(at)) at = p->sim.duration;
  if (at < 0 || at > p->sim.duration) {
    rr_cli_error("analyze", "--at %g is outside the run [0, %g] s", at, p->sim.duration);
    rr_problem_free(p);
    return RR_EXIT_INPUT;
  }
  char err[512];
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  if (!m) {
    rr_cli_error("analyze", "%s: %s", p->source, err);
    rr_problem_free(p);
    return RR_EXIT_INPUT;
  }
  rr_Gait g = rr_gait_constant(&p->gait, p->phase0);
  Checks c = {.m = m, .g = &g, .d = rr_data_create(m), .dec = rr_decomposition_create(m)};
  double *y = malloc((size_t)rr_model_nstates(m) * sizeof(double));
  rr_Sim *sim = rr_sim_create(m, &p->sim, err, sizeof err);
  rr_Status st = (!c.d || !c.dec || !y || !sim) ? RR_ERR_MEMORY : RR_OK;
  code = RR_EXIT_OK;

  /* the decomposition at T, from a run that stops exactly there */
  if (st == RR_OK) st = rr_initial_state(m, &g, 0, p->head, p->nominal_rates, y, err, sizeof err);
  if (st == RR_OK) {
    rr_sim_set_interrupt(sim, &rr_cli_interrupted);
    st = rr_sim_reset(sim, 0, y, &g);
    if (st == RR_OK && at > 0) st = rr_sim_advance(sim, at, y);
    if (st != RR_OK) snprintf(err, sizeof err, "%s", rr_sim_error(sim));
  }
  if (st == RR_OK && (st = decompose_at(m, &g, c.d, at, y, c.dec)) != RR_OK)
    snprintf(err, sizeof err, "%s", rr_data_error(c.d));
  if (st != RR_OK) {
    rr_cli_error("analyze", "%s: %s", p->source, err);
    code = rr_cli_exit_code(st);
    goto done;
  }
  printf("rootless analyze: %s (%d links, %s, %s friction, %s drive)\n", p->source,
         rr_model_nlinks(m), rr_nominal_name(rr_model_nominal(m)),
         rr_friction_name(rr_model_friction(m)->model), rr_drive_name(rr_model_drive(m)));
  print_decomposition(c.dec, at, y);

  /* the checks along the whole run */
  rr_Progress prog;
  rr_progress_start(&prog, "analyze", quiet);
  rr_RunResult res;
  c.status = RR_OK;
  rr_cli_run(p, m, &g, check_sample, &c, &prog, &res);
  if (c.status != RR_OK) { /* the check stopped the run: its reason, not "stopped" */
    res.status = c.status;
    snprintf(res.message, sizeof res.message, "%s", c.message);
  }
  if (res.status != RR_OK) {
    rr_cli_error("analyze", "%s: %s", p->source, res.message);
    code = rr_cli_exit_code(res.status);
    goto done;
  }
  printf("along the run (%ld samples, 0 to %g s):\n", c.samples, p->sim.duration);
  printf("  max |Eq. 7 residual| / |terms|                    %.3e  (t = %g s)\n", c.eq7, c.eq7_t);
  printf("  max |Eq. 11 general - forward| / |theta_v_ddot|    %.3e  (t = %g s)\n",
         c.eq11_general, c.general_t);
  if (c.dec->spring_form)
    printf("  max |Eq. 11 as printed - forward| / |theta_v_ddot| %.3e  (t = %g s)%s\n",
           c.eq11_paper, c.paper_t,
           c.dec->paper_applies ? "" : "  [a model difference: Eq. 11 omits tau_f and D]");
  else
    printf("  max |Eq. 7 (theta_a = theta_s) - forward| / |theta_v_ddot| %.3e  (t = %g s)\n"
           "  Eq. 11 as printed: does not apply to a prescribed drive (its spring term M_cr\n"
           "  (theta_s - theta_a) is unbounded times zero); Eq. 7 with the joints on the\n"
           "  reference is compared instead\n",
           c.eq11_paper, c.paper_t);
done:
  free(y);
  rr_sim_destroy(sim);
  rr_decomposition_destroy(c.dec);
  rr_data_destroy(c.d);
  rr_model_destroy(m);
  rr_problem_free(p);
  return code;
}
