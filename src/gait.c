/* gait.c: the serpenoid reference theta_s(t) and its parameter derivatives
 * (MODEL.md section 7), for a constant gait or a smoothstep schedule. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rootless/gait.h"
#include "rr_math.h"

rr_GaitParams rr_default_gait_params(void) {
  rr_GaitParams p = {RR_PI / 6.0, RR_PI, 2.0 * RR_PI / 3.0, 0.0};
  return p;
}

double rr_default_gait_phase0(void) { return RR_PI / 3.0; }

rr_Gait rr_gait_constant(const rr_GaitParams *p, double phase0) {
  rr_Gait g;
  g.nnodes = 1;
  g.times = NULL;
  g.params = p;
  g.phase0 = phase0;
  g.node_phase = NULL;
  g.phase_param = 0;
  return g;
}

int rr_gait_nparams(const rr_Gait *g) {
  return RR_GAIT_NPARAMS * g->nnodes + (g->phase_param ? 1 : 0);
}

static int finite4(const rr_GaitParams *p) {
  return isfinite(p->amplitude) && isfinite(p->frequency) && isfinite(p->phase_lag) &&
         isfinite(p->offset);
}

rr_Status rr_gait_check(const rr_Gait *g, char *err, int errlen) {
  if (!g || g->nnodes < 1 || !g->params) {
    if (err) snprintf(err, (size_t)errlen, "gait: no parameters");
    return RR_ERR_INPUT;
  }
  if (!isfinite(g->phase0)) {
    if (err) snprintf(err, (size_t)errlen, "gait.phase0: not a finite number");
    return RR_ERR_INPUT;
  }
  for (int i = 0; i < g->nnodes; i++) {
    if (!finite4(&g->params[i])) {
      if (err) snprintf(err, (size_t)errlen, "gait node %d: parameter not finite", i);
      return RR_ERR_INPUT;
    }
    if (g->nnodes > 1 && (!g->times || !isfinite(g->times[i]) ||
                          (i > 0 && !(g->times[i] > g->times[i - 1])))) {
      if (err) snprintf(err, (size_t)errlen, "gait node %d: times must be finite and increasing", i);
      return RR_ERR_INPUT;
    }
  }
  return RR_OK;
}

void rr_gait_node_phases(const rr_Gait *g, double *phase) {
  phase[0] = g->phase0;
  for (int i = 1; i < g->nnodes; i++) {
    double h = g->times[i] - g->times[i - 1];
    phase[i] = phase[i - 1] + 0.5 * h * (g->params[i - 1].frequency + g->params[i].frequency);
  }
}

/* Where t falls: the blending weights of the two nodes around it.
 * P(t) = w0 P_a + w1 P_b, dP/dt = dw0 P_a + dw1 P_b, ...; psi(t) = psi_a +
 * omega_a Wa + omega_b Wb (the integrals of the weights from the node a). */
typedef struct Blend {
  int a, b;                 /* node indices (a == b outside the schedule) */
  double w[2], dw[2], ddw[2];
  double W[2];              /* integral of w from t_a to t (s) */
  double psi_a;             /* phase at node a */
  double tseg;              /* t - t_a (s) */
} Blend;

static double node_phase(const rr_Gait *g, int i) {
  if (g->node_phase) return g->node_phase[i];
  double psi = g->phase0;
  for (int k = 1; k <= i; k++)
    psi += 0.5 * (g->times[k] - g->times[k - 1]) *
           (g->params[k - 1].frequency + g->params[k].frequency);
  return psi;
}

static void blend_at(const rr_Gait *g, double t, Blend *b) {
  memset(b, 0, sizeof *b);
  int S = g->nnodes - 1;
  if (S == 0 || t <= g->times[0] || t >= g->times[S]) {
    /* a constant gait, or the end parameters held outside the schedule */
    int i = (S == 0 || t <= g->times[0]) ? 0 : S;
    double t0 = S == 0 ? 0.0 : g->times[i];
    b->a = b->b = i;
    b->w[0] = 1.0;
    b->W[0] = t - t0;
    b->psi_a = S == 0 ? g->phase0 : node_phase(g, i);
    b->tseg = t - t0;
    return;
  }
  int i = 0;
  while (i + 1 < S && t >= g->times[i + 1]) i++; /* schedules are short: a scan is enough */
  double h = g->times[i + 1] - g->times[i];
  double u = (t - g->times[i]) / h;
  double s = u * u * (3.0 - 2.0 * u);   /* smoothstep */
  double ds = 6.0 * u * (1.0 - u) / h;
  double dds = (6.0 - 12.0 * u) / (h * h);
  double Si = h * (u * u * u - 0.5 * u * u * u * u); /* integral of s from t_i */
  b->a = i;
  b->b = i + 1;
  b->w[0] = 1.0 - s;
  b->w[1] = s;
  b->dw[0] = -ds;
  b->dw[1] = ds;
  b->ddw[0] = -dds;
  b->ddw[1] = dds;
  b->W[0] = h * u - Si;
  b->W[1] = Si;
  b->psi_a = node_phase(g, i);
  b->tseg = t - g->times[i];
}

/* The blended parameters and their first two time derivatives. */
typedef struct Channels {
  double A, dA, ddA, beta, dbeta, ddbeta, gamma, dgamma, ddgamma, psi, dpsi, ddpsi;
} Channels;

static void channels_at(const rr_Gait *g, const Blend *b, Channels *c) {
  memset(c, 0, sizeof *c);
  c->psi = b->psi_a;
  int nb = b->a == b->b ? 1 : 2;
  for (int k = 0; k < nb; k++) {
    const rr_GaitParams *p = &g->params[k == 0 ? b->a : b->b];
    c->A += b->w[k] * p->amplitude;
    c->dA += b->dw[k] * p->amplitude;
    c->ddA += b->ddw[k] * p->amplitude;
    c->beta += b->w[k] * p->phase_lag;
    c->dbeta += b->dw[k] * p->phase_lag;
    c->ddbeta += b->ddw[k] * p->phase_lag;
    c->gamma += b->w[k] * p->offset;
    c->dgamma += b->dw[k] * p->offset;
    c->ddgamma += b->ddw[k] * p->offset;
    c->psi += b->W[k] * p->frequency;
    c->dpsi += b->w[k] * p->frequency;
    c->ddpsi += b->dw[k] * p->frequency;
  }
}

void rr_gait_reference(const rr_Gait *g, double t, int njoints, double *th, double *thd,
                       double *thdd) {
  Blend b;
  Channels c;
  blend_at(g, t, &b);
  channels_at(g, &b, &c);
  for (int j = 0; j < njoints; j++) {
    double phi = c.psi + j * c.beta;
    double dphi = c.dpsi + j * c.dbeta;
    double ddphi = c.ddpsi + j * c.ddbeta;
    double sn = sin(phi), cs = cos(phi);
    if (th) th[j] = c.A * sn + c.gamma;
    if (thd) thd[j] = c.dA * sn + c.A * cs * dphi + c.dgamma;
    if (thdd)
      thdd[j] = c.ddA * sn + 2.0 * c.dA * cs * dphi - c.A * sn * dphi * dphi +
                c.A * cs * ddphi + c.ddgamma;
  }
}

/* Partial derivatives of (theta, theta_dot, theta_ddot) of one joint with
 * respect to the channel values (X, X_dot, X_ddot) of amplitude, phase phi,
 * and offset. */
typedef struct JointPartials {
  double A[3][3];   /* [output][A, dA, ddA] */
  double phi[3][3]; /* [output][phi, dphi, ddphi] */
} JointPartials;

static void joint_partials(const Channels *c, int j, JointPartials *P) {
  double phi = c->psi + j * c->beta;
  double dphi = c->dpsi + j * c->dbeta;
  double ddphi = c->ddpsi + j * c->ddbeta;
  double sn = sin(phi), cs = cos(phi);
  double A = c->A, dA = c->dA, ddA = c->ddA;
  memset(P, 0, sizeof *P);
  /* theta = A sin phi + gamma */
  P->A[0][0] = sn;
  P->phi[0][0] = A * cs;
  /* theta_dot = dA sin phi + A cos phi dphi + dgamma */
  P->A[1][0] = cs * dphi;
  P->A[1][1] = sn;
  P->phi[1][0] = dA * cs - A * sn * dphi;
  P->phi[1][1] = A * cs;
  /* theta_ddot = ddA sin + 2 dA cos dphi - A sin dphi^2 + A cos ddphi + ddgamma */
  P->A[2][0] = -sn * dphi * dphi + cs * ddphi;
  P->A[2][1] = 2.0 * cs * dphi;
  P->A[2][2] = sn;
  P->phi[2][0] = ddA * cs - 2.0 * dA * sn * dphi - A * cs * dphi * dphi - A * sn * ddphi;
  P->phi[2][1] = 2.0 * dA * cs - 2.0 * A * sn * dphi;
  P->phi[2][2] = A * cs;
}

void rr_gait_reference_dp(const rr_Gait *g, double t, int njoints, double *dth, double *dthd,
                          double *dthdd, int *first, int *count) {
  int np = rr_gait_nparams(g);
  Blend b;
  Channels c;
  blend_at(g, t, &b);
  channels_at(g, &b, &c);
  double *out[3] = {dth, dthd, dthdd};
  for (int o = 0; o < 3; o++)
    if (out[o]) memset(out[o], 0, (size_t)njoints * (size_t)np * sizeof(double));

  /* d psi / d omega_m: trapezoid weights of every complete segment before a,
   * then the current blend's integrals */
  int last = b.a == b.b ? b.a : b.b;
  for (int j = 0; j < njoints; j++) {
    JointPartials P;
    joint_partials(&c, j, &P);
    for (int m = 0; m <= last; m++) {
      /* weights of node m in the blend: value, rate, acceleration */
      double w = 0, dw = 0, ddw = 0;
      int k = m == b.a ? 0 : (m == b.b ? 1 : -1);
      if (k >= 0) {
        w = b.w[k];
        dw = b.dw[k];
        ddw = b.ddw[k];
      }
      /* phase sensitivity to omega_m: through every complete segment before
       * a when the node phases are integrals, and through this one */
      double Psi = 0;
      if (g->nnodes > 1 && !g->node_phase) {
        for (int l = 0; l < b.a; l++) {
          double h = g->times[l + 1] - g->times[l];
          if (m == l) Psi += 0.5 * h;
          if (m == l + 1) Psi += 0.5 * h;
        }
      }
      if (k >= 0) Psi += b.W[k];
      for (int o = 0; o < 3; o++) {
        if (!out[o]) continue;
        double *row = out[o] + (size_t)j * (size_t)np + (size_t)(RR_GAIT_NPARAMS * m);
        const double *pa = P.A[o], *pp = P.phi[o];
        /* amplitude */
        row[0] = pa[0] * w + pa[1] * dw + pa[2] * ddw;
        /* frequency: psi, psi_dot = omega(t), psi_ddot = omega_dot(t) */
        row[1] = pp[0] * Psi + pp[1] * w + pp[2] * dw;
        /* phase lag: phi = psi + j beta */
        row[2] = j * (pp[0] * w + pp[1] * dw + pp[2] * ddw);
        /* offset: theta^(o) has gamma^(o) with unit coefficient */
        row[3] = o == 0 ? w : o == 1 ? dw : ddw;
      }
    }
  }
  int lo = g->node_phase ? RR_GAIT_NPARAMS * b.a : 0;
  if (g->phase_param) {
    /* psi(t) = phase0 + ...: d/d phase0 of (theta, theta_dot, theta_ddot) */
    for (int j = 0; j < njoints; j++) {
      JointPartials P;
      joint_partials(&c, j, &P);
      for (int o = 0; o < 3; o++)
        if (out[o]) out[o][(size_t)j * (size_t)np + (size_t)(np - 1)] = P.phi[o][0];
    }
  }
  if (first) *first = lo;
  if (count) *count = (g->phase_param ? np : RR_GAIT_NPARAMS * (last + 1)) - lo;
}
