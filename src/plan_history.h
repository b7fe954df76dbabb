/* plan_history.h: a plan's solver history recorded (plan_history.c; internal).
 *
 * Each solve records into an rr__History of its own, sized once for
 * RR_PLAN_HISTORY_MAX entries (rootless/plan.h; nothing is allocated while
 * the solver iterates), then moves what it kept onto its result's history.
 * The starts' results are gathered into the plan's one history at the end. */
#ifndef ROOTLESS_PLAN_HISTORY_H
#define ROOTLESS_PLAN_HISTORY_H

#include "rootless/plan.h"

typedef struct rr__History {
  rr_PlanIterate *items; /* (RR_PLAN_HISTORY_MAX + 1) */
  int n;                 /* entries kept */
  long offered;          /* entries offered to rr__history_add */
  long stride;           /* every stride-th offered entry is kept */
  rr_PlanIterate last;   /* the last one offered */
  int start;
} rr__History;

/* A recorder for start `start`; 0 when out of memory. */
int rr__history_init(rr__History *h, int start);
void rr__history_free(rr__History *h);
/* Offer an iterate (phase 0); one with a non-finite value is left out. */
void rr__history_add(rr__History *h, int iteration, double objective, double infeasibility);
/* Move what h kept (and its last iterate) onto the end of r's history, h
 * freed; 0 when out of memory (r unchanged). */
int rr__history_into(rr_PlanResult *r, rr__History *h);

/* One entry onto the end of r's history (a Gauss-Newton landing); 0 when
 * out of memory. */
int rr__history_push(rr_PlanResult *r, int iteration, double objective, double infeasibility);
/* Move src's history onto the end of dst's; 0 when out of memory. */
int rr__history_append(rr_PlanResult *dst, rr_PlanResult *src);
/* Reach first's minimizing solve: its entries get start k, phase 1 and
 * iteration numbers from `offset` on. */
void rr__history_as_polish(rr_PlanResult *r, int k, int offset);
/* The histories of results[0..n-1] moved, in that order, into *out (nout
 * entries, to free); 0 when out of memory (nothing moved). */
int rr__history_gather(rr_PlanResult *results, int n, rr_PlanIterate **out, int *nout);

#endif
