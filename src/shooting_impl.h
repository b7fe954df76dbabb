/* shooting_impl.h: the shooting transcription's internals, shared by
 * the public face shooting.c, the lift shooting_lift.c (the variables the
 * NLP sees) and the absolute transcription shooting_abs.c (segments,
 * sensitivities), which depend on each other in that order only. Not
 * installed. */
#ifndef ROOTLESS_SHOOTING_IMPL_H
#define ROOTLESS_SHOOTING_IMPL_H

#include "data_impl.h"
#include "rootless/dynamics.h"
#include "schedule_impl.h"
#include "shooting.h"

#define BIG 1e19      /* Ipopt's infinity */

typedef struct Segment {
  int npl;                 /* local gait parameters */
  int *map;                /* (maxl) local parameter -> index in z (-1: not a variable) */
  rr_GaitParams *gp;       /* (2, or K for a single-shooting schedule) the local gait's nodes */
  double *gt;              /* and their times */
  rr_Gait gait;
  double t0, t1;
  double *ystart, *yend;   /* (nx) */
  double *fstart, *fend;   /* (nx) right-hand sides at both ends (free horizon) */
  double *S;               /* ((nx + npl) x nx) end sensitivities, one row per direction */
  double *dq;              /* ((nx + npl) x RR_NQUAD) */
  double q[RR_NQUAD];
  rr_Status status;
  char err[512];
  long rhs;
} Segment;

typedef struct Thread {
  rr_Sim *sim;
  double *S0, *dp;         /* direction set-up scratch */
} Thread;

struct rr_Shooting {
  const rr_Model *m;
  rr_PlanProblem prob;
  rr_PlanOptions opt;
  int S, nx, n, nj;
  int schedule, time_free, compliant;
  int quads;               /* the objective is a quadrature (effort, energy): integrate them */
  int single;              /* a schedule in one segment: K nodes, no phase variables */
  int K;                   /* schedule nodes (1 for a constant gait) */
  int maxl;                /* the most local gait parameters of any segment */
  int differences;         /* derivatives by central differences, not sensitivities */
  double *zd, *gd;         /* (nvar), (2 ncon) difference scratch */
  int *drow;               /* (2 nnz) the structure, rows then columns (differences only) */
  int ngp;                 /* gait variables */
  int iT;                  /* index of T in z, or -1 */
  int is0;                 /* index of s_1 in z */
  int nvar, ncon, nnz;
  int ncon0, nnz0;         /* rows and nonzeros of the absolute transcription */
  int nterm, term[3];      /* constrained pose components */
  int r_term, r_phase, r_amp, r_qend, r_torque; /* first row of each block */
  int nnodes_amp;
  Segment *seg;
  int nthreads;
  Thread *th;
  rr_Data *d;
  double *x0dp;            /* (npl0 x nx) d x0 / d local parameters */
  double *zc;              /* (nvar) z of the cached evaluation */
  int level;               /* 0 none, 1 values, 2 sensitivities */
  rr_ShootingWork work;
  const volatile sig_atomic_t *interrupt;
  rr_Status status;
  char err[768];
  /* node joints relative to the reference (see "the lift" below) */
  int lift;                /* compliant multiple shooting: the node joints are lifted */
  int ndep;                /* columns of a node's reference derivative: maxl */
  int *dep;                /* ((S-1) x ndep) the z column of each (-1: none) */
  double *D;               /* ((S-1) x 2nj x ndep) d (theta_s, theta_s_dot)(t_i) / d dep */
  double *za;              /* (nvar) the absolute z of the last lift */
  double *ga;              /* (nvar) the absolute gradient */
  double *ja;              /* (nnz0 + nlim) absolute Jacobian values, the limit rows' ones */
  int *lrow, *lcol;        /* (nnz) the lifted structure */
  int *pos0;               /* (nnz0 + nlim) each absolute entry's place in it */
  int nprod;               /* chain-rule products: */
  int *prod_src, *prod_pos, *prod_d; /* absolute entry, lifted place, index in D */
  /* evaluation scratch, one block (rr_shooting_create sizes it and says what for) */
  double *wk, *wk_walk, *wk_pose;
  double *lw;              /* (2 nj + 2 nj maxl) the lift's reference scratch, in that block */
  rr_GaitParams *gpw;      /* (max(K, 2)) perturbed gait nodes of the initial state */
  /* condensing (shooting_condense.c): q = ngait + 1 directions per node */
  int condense;            /* rr__shooting_condense_choice, at creation */
  double *cW;              /* ((S + 1) x q x nx) node i's d s_i / d gait and a_i; the end's */
  double *cdp;             /* (q x maxl) a segment's parameter seeds */
  double *cS0, *cSo;       /* (q x nx each) its packed state seeds and results */
  int *cact;               /* (q) the directions packed */
};

/* The rows of a condensed linearization (shooting_condense.c): W the node
 * directions (as cW), Jc (ncon x ngait) and gc (ncon) accumulated into. */
typedef struct rr_Condense {
  const rr_Shooting *sh;
  const double *W;
  int ngait;
  double *Jc, *gc;
} rr_Condense;

/* the layout of z (shooting.h) */

static inline double horizon(const rr_Shooting *sh, const double *z) {
  return sh->iT >= 0 ? z[sh->iT] : sh->opt.horizon;
}

static inline int node_var(const rr_Shooting *sh, int node, int k) {
  return sh->schedule ? 4 * node + k : k;
}

static inline int phase_var(const rr_Shooting *sh, int node) { /* node >= 1, multiple shooting */
  return 4 * (sh->S + 1) + node - 1;
}

static inline int state_var(const rr_Shooting *sh, int node) { /* node >= 1 */
  return sh->is0 + (node - 1) * sh->nx;
}

/* The absolute transcription: node states as they are (shooting_abs.c). */
void rr__shooting_seg_gait(rr_Shooting *sh, int i, const double *z);
int rr__shooting_nnz_abs(rr_Shooting *sh); /* its Jacobian's nonzeros */
void rr__shooting_bounds_abs(const rr_Shooting *sh, double *zl, double *zu, double *gl,
                             double *gu);
rr_Status rr__shooting_objective_abs(rr_Shooting *sh, const double *z, double *f);
rr_Status rr__shooting_gradient_abs(rr_Shooting *sh, const double *z, double *grad);
rr_Status rr__shooting_constraints_abs(rr_Shooting *sh, const double *z, double *g);
void rr__shooting_structure_abs(rr_Shooting *sh, int *row, int *col);
rr_Status rr__shooting_jacobian_abs(rr_Shooting *sh, const double *z, double *values);
rr_Status rr__shooting_guess_abs(rr_Shooting *sh, const rr_GaitParams *params, int nnodes,
                                 double T, double *z);

/* Segment i from its ystart on thread tid with ns sensitivity directions
 * seeded by S0 (ns x nx) and dp (ns x npl); their end values into Sout, the
 * quadratures' into dq (may be NULL); failures in the segment's status. */
void rr__shooting_integrate(rr_Shooting *sh, int i, int tid, int ns, const double *S0,
                            const double *dp, double *Sout, double *dq);
/* The initial state x0 of gait g into y, and with dydp its derivatives by
 * the npl local parameters (npl x nx). */
rr_Status rr__shooting_initial_state(rr_Shooting *sh, const rr_Gait *g, double *y, double *dydp,
                                     int npl);
/* Every segment's gait and start state (the node states) from z. */
void rr__shooting_load(rr_Shooting *sh, const double *z);
/* Segment i's work (T the horizon) into sh's counters; first, or, when first
 * is RR_OK, the segment's status (its message then in sh->err). */
rr_Status rr__shooting_account(rr_Shooting *sh, int i, double T, rr_Status first);
/* Whether condensing sh pays (at creation: the segments laid out). */
int rr__shooting_condense_choice(const rr_Shooting *sh);
/* Every row but continuity's, differentiated in z and the end state as it
 * stands (not through the segments), condensed into cd (z absolute, the
 * segments evaluated there). */
rr_Status rr__shooting_condense_rows(rr_Shooting *sh, const double *z, const rr_Condense *cd);

/* The lift (shooting_lift.c), used by the public face when sh->lift. */
int rr__shooting_lift_create(rr_Shooting *sh); /* the lifted structure; 0 when out of memory */
/* z_abs of the lifted z (z itself when not lifted); with deriv, D at z too */
const double *rr__shooting_lift_abs(rr_Shooting *sh, const double *z, int deriv);
/* the node joints' bounds on z_abs moved to the limit rows */
void rr__shooting_lift_bounds(const rr_Shooting *sh, double *zl, double *zu, double *gl,
                              double *gu);
void rr__shooting_lift_limit_rows(const rr_Shooting *sh, const double *za, double *g);
/* the lifted gradient from the absolute one in sh->ga, the Jacobian from sh->ja */
void rr__shooting_lift_gradient(const rr_Shooting *sh, double *grad);
void rr__shooting_lift_jacobian(const rr_Shooting *sh, double *values);
/* absolute z -> lifted, in place */
void rr__shooting_lift_relative(rr_Shooting *sh, double *z);

#endif
