/* replay.c: one verified run of a gait (rootless/replay.h): from the
 * initial state over [0, T], with the end pose, the quadratures, the peak
 * joint torque at the torque times and, when asked, samples at the sample
 * times; both time grids are merged into one run. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rootless/dynamics.h"
#include "rootless/replay.h"

typedef struct Replay {
  const rr_Model *m;
  const rr_Gait *g;
  rr_Sim *sim;
  rr_Data *d;
  double *y;     /* (nstates) */
  double *theta; /* (n) */
  double *ref;   /* (3 nj) the reference and its rates */
  double *acc;   /* (3) nominal accelerations of the prescribed drive */
  double *tau;   /* (nj) */
  rr_Observation ob; /* q, qd, tau: (3 nj) */
  double th1;    /* the last RPR theta_1, to unwrap the next */
  int have_th1;
  rr_ReplaySampleFn fn;
  void *user;
} Replay;

/* joint torques at (t, y): the compliant drive's, or for the prescribed drive
 * the torques that hold the joints on the reference (as rr_observe) */
static rr_Status torques_at(Replay *r, double t) {
  const int nj = rr_model_njoints(r->m), n = nj + 3;
  const double *y = r->y;
  rr_gait_reference(r->g, t, nj, r->ref, r->ref + nj, r->ref + 2 * nj);
  if (rr_model_drive(r->m) == RR_DRIVE_COMPLIANT) {
    rr_drive_torques(r->m, y + 3, y + n + 3, r->ref, r->ref + nj, r->tau);
    return RR_OK;
  }
  return rr_forward_dynamics_prescribed(r->m, r->d, y, y + 3, r->ref, r->ref + nj,
                                        r->ref + 2 * nj, r->acc, r->tau);
}

static rr_Status peak_torque(Replay *r, double t, rr_ReplayResult *out) {
  rr_Status st = torques_at(r, t);
  for (int j = 0; j < rr_model_njoints(r->m) && st == RR_OK; j++)
    if (fabs(r->tau[j]) > out->peak_torque || out->peak_torque_joint == 0) {
      out->peak_torque = fabs(r->tau[j]);
      out->peak_torque_time = t;
      out->peak_torque_joint = j + 1;
    }
  return st;
}

static void replay_free(Replay *r) {
  rr_sim_destroy(r->sim);
  rr_data_destroy(r->d);
  free(r->y);
}

static rr_Status replay_init(Replay *r, const rr_Model *m, const rr_Gait *g,
                             const rr_ReplayOptions *o, char *err, size_t errlen) {
  memset(r, 0, sizeof *r);
  r->m = m;
  r->g = g;
  const size_t nx = (size_t)rr_model_nstates(m), n = (size_t)rr_model_ncoords(m);
  const size_t nj = (size_t)rr_model_njoints(m);
  char msg[512] = "";
  r->sim = rr_sim_create(m, &o->sim, msg, sizeof msg);
  if (!r->sim) {
    if (err && errlen) snprintf(err, errlen, "%s", msg);
    return RR_ERR_INPUT;
  }
  r->d = rr_data_create(m);
  r->y = malloc((nx + n + 3 * nj + 3 + nj + 3 * nj) * sizeof(double));
  if (!r->d || !r->y) {
    if (err && errlen) snprintf(err, errlen, "out of memory");
    return RR_ERR_MEMORY;
  }
  r->theta = r->y + nx;
  r->ref = r->theta + n;
  r->acc = r->ref + 3 * nj;
  r->tau = r->acc + 3;
  r->ob.q = r->tau + nj;
  r->ob.qd = r->ob.q + nj;
  r->ob.tau = r->ob.qd + nj;
  rr_Status st = rr_sim_set_energy_smoothing(r->sim, o->energy_smoothing);
  if (st != RR_OK && err && errlen)
    snprintf(err, errlen, "energy smoothing: %s", rr_sim_error(r->sim));
  return st;
}

/* the sample at time t to the sample function */
static rr_Status deliver(Replay *r, double t, char *err, size_t errlen) {
  rr_Status st = rr_observe(r->m, r->d, r->g, t, r->y, r->have_th1 ? &r->th1 : NULL, &r->ob);
  if (st != RR_OK) {
    if (err && errlen) snprintf(err, errlen, "at t = %.6g s: %s", t, rr_data_error(r->d));
    return st;
  }
  if (r->ob.rpr_defined) {
    r->th1 = r->ob.rpr[0];
    r->have_th1 = 1;
  }
  if (r->fn(&r->ob, r->y, r->user)) {
    if (err && errlen) snprintf(err, errlen, "stopped by the sample function at t = %.6g s", t);
    return RR_ERR_INTERRUPTED;
  }
  return RR_OK;
}

/* advance to t; max_steps bounds the whole run, not each advance */
static rr_Status advance(Replay *r, double t, long max_steps, char *err, size_t errlen) {
  rr_Status st = rr_sim_advance(r->sim, t, r->y);
  if (st != RR_OK && strstr(rr_sim_error(r->sim), "CV_TOO_MUCH_WORK") && err && errlen)
    snprintf(err, errlen, "%s (more than simulation.max_steps = %ld steps)", rr_sim_error(r->sim),
             max_steps);
  rr_SimStats ss;
  rr_sim_stats(r->sim, &ss);
  if (st == RR_OK && ss.steps > max_steps) {
    if (err && errlen)
      snprintf(err, errlen, "the run took more than %ld steps (simulation.max_steps) by t = %.6g s",
               max_steps, t);
    st = RR_ERR_INTEGRATOR;
  }
  return st;
}

/* the k-th of n evenly spaced times over (0, T], the last T exactly */
static double grid_time(long k, long n, double T) {
  return k == n ? T : T * (double)k / (double)n;
}

rr_Status rr_replay(const rr_Model *m, const rr_Gait *g, double T, const double head0[3],
                    rr_NominalRates rates, const rr_ReplayOptions *o, rr_ReplaySampleFn fn,
                    void *user, const volatile sig_atomic_t *interrupt, rr_ReplayResult *out,
                    char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  if (err && errlen) err[0] = '\0';
  if (!(T > 0) || !isfinite(T) || (fn && !(o->sample_step > 0))) {
    if (err && errlen)
      snprintf(err, errlen, "replay: needs a horizon > 0 s and, with samples, a sample step > 0 s");
    return RR_ERR_INPUT;
  }
  Replay r;
  rr_Status st = replay_init(&r, m, g, o, err, errlen);
  r.fn = fn;
  r.user = user;
  if (st == RR_OK) st = rr_initial_state_data(m, r.d, g, 0.0, head0, rates, r.y, err, errlen);
  if (st == RR_OK) {
    rr_state_coordinates(m, g, 0.0, r.y, r.theta);
    st = rr_center_of_mass(m, r.d, r.theta, out->com_start);
  }
  if (st == RR_OK) {
    rr_sim_set_interrupt(r.sim, interrupt);
    st = rr_sim_reset(r.sim, 0.0, r.y, g);
  }
  /* the torque times: torque_samples evenly spaced, or torque_step apart
   * where that is finer; the sample times sample_step apart, then T */
  long ntq = 0, nsm = 0;
  if (o->torque_samples > 0 || o->torque_step > 0) {
    ntq = o->torque_samples > 0 ? o->torque_samples : 1;
    if (o->torque_step > 0 && T / o->torque_step > (double)ntq) ntq = (long)ceil(T / o->torque_step);
  }
  const double dt = fn ? fmin(o->sample_step, T) : 0.0;
  if (fn) nsm = (long)ceil(T / dt - 1e-9);
  if (st == RR_OK && ntq > 0) st = peak_torque(&r, 0.0, out);
  if (st == RR_OK && fn) st = deliver(&r, 0.0, err, errlen);
  if (st == RR_OK && ntq == 0 && nsm == 0) st = advance(&r, T, o->sim.max_steps, err, errlen);
  for (long ki = 0, ks = 0; st == RR_OK && (ki < ntq || ks < nsm);) {
    double ti = ki < ntq ? grid_time(ki + 1, ntq, T) : INFINITY;
    double ts = ks < nsm ? (ks + 1 == nsm ? T : (double)(ks + 1) * dt) : INFINITY;
    /* a torque and a sample time within round-off of each other are one
     * time, the sample's: its row carries its exact time */
    int both = fabs(ti - ts) <= 1e-12 * fmax(1.0, T);
    double t = both ? ts : fmin(ti, ts);
    int torque = both || t == ti, sample = both || t == ts;
    st = advance(&r, t, o->sim.max_steps, err, errlen);
    ki += torque;
    ks += sample;
    if (st == RR_OK && torque) st = peak_torque(&r, t, out);
    if (st == RR_OK && sample) st = deliver(&r, t, err, errlen);
  }
  if (st != RR_OK && r.sim && err && errlen && err[0] == '\0')
    snprintf(err, errlen, "%s", rr_sim_error(r.sim));
  if (st == RR_OK) {
    rr_state_coordinates(m, g, T, r.y, r.theta);
    rr_head_pose(m, r.theta, out->head);
    st = rr_center_of_mass(m, r.d, r.theta, out->com);
  }
  if (st == RR_OK) rr_sim_quadratures(r.sim, out->quad, NULL);
  if (st != RR_OK) out->peak_torque = out->peak_torque_time = 0.0, out->peak_torque_joint = 0;
  if (r.sim) rr_sim_stats(r.sim, &out->stats);
  replay_free(&r);
  return st;
}
