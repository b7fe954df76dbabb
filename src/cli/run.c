/* run.c: one simulation of a problem from its initial state, sampled at the
 * output step, shared by simulate, analyze and plan --trajectory. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

void rr_cli_run(const rr_Problem *p, const rr_Model *m, const rr_Gait *g, rr_SampleFn fn,
                void *user, rr_Progress *progress, rr_RunResult *res) {
  memset(res, 0, sizeof *res);
  const int nx = rr_model_nstates(m), nj = rr_model_njoints(m);
  double *y = malloc((size_t)nx * sizeof(double));
  double *buf = malloc((size_t)(3 * nj) * sizeof(double));
  rr_Data *d = rr_data_create(m);
  rr_Sim *sim = NULL;
  rr_Observation o;
  double th1 = 0, t0 = rr_cli_now();
  int have_th1 = 0;
  if (!y || !buf || !d) {
    res->status = RR_ERR_MEMORY;
    snprintf(res->message, sizeof res->message, "out of memory");
    goto done;
  }
  o.q = buf;
  o.qd = buf + nj;
  o.tau = buf + 2 * nj;
  sim = rr_sim_create(m, &p->sim, res->message, sizeof res->message);
  if (!sim) {
    res->status = RR_ERR_INPUT;
    goto done;
  }
  rr_sim_set_interrupt(sim, &rr_cli_interrupted);
  res->status = rr_initial_state(m, g, 0.0, p->head, p->nominal_rates, y, res->message,
                                 sizeof res->message);
  if (res->status != RR_OK) goto done;
  if ((res->status = rr_sim_reset(sim, 0.0, y, g)) != RR_OK) {
    snprintf(res->message, sizeof res->message, "%s", rr_sim_error(sim));
    goto done;
  }
  const double T = p->sim.duration, dt = p->sim.output_step;
  const long nsteps = (long)ceil(T / dt - 1e-9);
  for (long k = 0; k <= nsteps; k++) {
    double t = k == nsteps ? T : (double)k * dt;
    if (k > 0 && (res->status = rr_sim_advance(sim, t, y)) != RR_OK) {
      snprintf(res->message, sizeof res->message, "%s", rr_sim_error(sim));
      break;
    }
    res->status = rr_observe(m, d, g, t, y, k > 0 && have_th1 ? &th1 : NULL, &o);
    if (res->status != RR_OK) {
      snprintf(res->message, sizeof res->message, "at t = %.6g s: %s", t, rr_data_error(d));
      break;
    }
    if (o.rpr_defined) {
      th1 = o.rpr[0];
      have_th1 = 1;
    }
    res->t_end = t;
    if (fn && fn(&o, y, user)) break;
    if (progress) {
      char detail[64];
      snprintf(detail, sizeof detail, "t = %.3g / %.3g s", t, T);
      rr_progress_update(progress, t / T, detail);
    }
  }
  if (progress) rr_progress_end(progress);
  if (res->status == RR_OK) rr_sim_quadratures(sim, res->quad, NULL);
done:
  if (sim) rr_sim_stats(sim, &res->stats);
  res->wall_time = rr_cli_now() - t0;
  rr_sim_destroy(sim);
  rr_data_destroy(d);
  free(y);
  free(buf);
}
