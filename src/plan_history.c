/* plan_history.c: a plan's solver history (plan_history.h): a bounded
 * recorder per solve, and the moves that build a plan's one history. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plan_history.h"

/* an entry with its padding zeroed (see rr__history_init) */
static rr_PlanIterate iterate(int start, int iteration, double objective, double infeasibility) {
  rr_PlanIterate e;
  memset(&e, 0, sizeof e);
  e.start = start;
  e.iteration = iteration;
  e.objective = objective;
  e.infeasibility = infeasibility;
  return e;
}

int rr__history_init(rr__History *h, int start) {
  memset(h, 0, sizeof *h);
  h->stride = 1;
  h->start = start;
  /* zeroed: whether an entry's copy writes its padding or not, none is
   * uninitialised when the entries cross as bytes (plan_starts.c) */
  h->items = calloc(RR_PLAN_HISTORY_MAX + 1, sizeof *h->items);
  return h->items != NULL;
}

void rr__history_free(rr__History *h) {
  free(h->items);
  h->items = NULL;
  h->n = 0;
}

void rr__history_add(rr__History *h, int iteration, double objective, double infeasibility) {
  if (!h || !h->items || !isfinite(objective) || !isfinite(infeasibility)) return;
  rr_PlanIterate e = iterate(h->start, iteration, objective, infeasibility);
  h->last = e;
  if (h->offered++ % h->stride != 0) return;
  if (h->n == RR_PLAN_HISTORY_MAX) {
    /* full: keep every other entry, and every other one of those to come
     * (this one, offered at RR_PLAN_HISTORY_MAX * stride, even, is kept) */
    for (int i = 0; 2 * i < h->n; i++) h->items[i] = h->items[2 * i];
    h->n = (h->n + 1) / 2;
    h->stride *= 2;
  }
  h->items[h->n++] = e;
}

int rr__history_into(rr_PlanResult *r, rr__History *h) {
  /* the last iterate, unless it was kept (the room for it is the +1) */
  if (h->items && h->offered > 0 && (h->offered - 1) % h->stride != 0) h->items[h->n++] = h->last;
  rr_PlanResult from;
  memset(&from, 0, sizeof from);
  from.history = h->items;
  from.nhistory = h->items ? h->n : 0;
  int ok = rr__history_append(r, &from);
  free(from.history);
  h->items = NULL;
  h->n = 0;
  return ok;
}

int rr__history_push(rr_PlanResult *r, int iteration, double objective, double infeasibility) {
  if (!isfinite(objective) || !isfinite(infeasibility)) return 1;
  rr_PlanIterate *all = realloc(r->history, (size_t)(r->nhistory + 1) * sizeof *all);
  if (!all) return 0;
  memset(&all[r->nhistory], 0, sizeof *all);
  all[r->nhistory++] = iterate(r->start, iteration, objective, infeasibility);
  r->history = all;
  return 1;
}

int rr__history_append(rr_PlanResult *dst, rr_PlanResult *src) {
  if (src->nhistory <= 0) return 1;
  rr_PlanIterate *all = realloc(dst->history, (size_t)(dst->nhistory + src->nhistory) * sizeof *all);
  if (!all) return 0;
  memcpy(all + dst->nhistory, src->history, (size_t)src->nhistory * sizeof *all);
  dst->history = all;
  dst->nhistory += src->nhistory;
  free(src->history);
  src->history = NULL;
  src->nhistory = 0;
  return 1;
}

void rr__history_as_polish(rr_PlanResult *r, int k, int offset) {
  for (int i = 0; i < r->nhistory; i++) {
    r->history[i].start = k;
    r->history[i].phase = 1;
    r->history[i].iteration += offset;
  }
}

int rr__history_gather(rr_PlanResult *results, int n, rr_PlanIterate **out, int *nout) {
  size_t total = 0;
  for (int k = 0; k < n; k++) total += (size_t)(results[k].nhistory > 0 ? results[k].nhistory : 0);
  *out = NULL;
  *nout = 0;
  if (total == 0) return 1;
  rr_PlanIterate *all = malloc(total * sizeof *all);
  if (!all) return 0;
  for (int k = 0; k < n; k++) {
    if (results[k].nhistory > 0)
      memcpy(all + *nout, results[k].history, (size_t)results[k].nhistory * sizeof *all);
    *nout += results[k].nhistory > 0 ? results[k].nhistory : 0;
    free(results[k].history);
    results[k].history = NULL;
    results[k].nhistory = 0;
  }
  *out = all;
  return 1;
}
