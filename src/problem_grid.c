/* problem_grid.c: a library spec's grid (axes, entries, their numbering) and
 * its checks. Below the loader, which runs the checks on every library spec
 * it reads, and below the library (library_*.c), which numbers its entries
 * by the grid. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rootless/library.h"

static const char *const AXIS_NAMES[RR_NAXES] = {"amplitude", "frequency", "phase_lag", "offset",
                                                 "x",         "y",         "phi"};
enum { AXIS_MAX = 1000000 };

const char *rr_library_kind_str(rr_LibraryKind k) {
  switch (k) {
    case RR_LIBRARY_MOTION: return "motion";
    case RR_LIBRARY_TARGETS: return "targets";
    case RR_LIBRARY_NONE: return "none";
  }
  return "?";
}

/* --- axes -------------------------------------------------------------------------- */

/* the number of values as a double, so that a huge step count cannot overflow */
static double axis_countd(const rr_LibraryAxis *x) {
  if (x->step > 0 && !isnan(x->from)) return floor((x->to - x->from) / x->step + 1e-9) + 1.0;
  return x->count > 0 ? (double)x->count : 1.0;
}

int rr_library_axis_count(const rr_Problem *spec, int a) {
  if (a < 0 || a >= RR_NAXES) return 0;
  double n = axis_countd(&spec->library.axis[a]);
  return n > AXIS_MAX ? AXIS_MAX : n < 1 ? 1 : (int)n;
}

double rr_library_axis_value(const rr_Problem *spec, int a, int i) {
  if (a < 0 || a >= RR_NAXES) return NAN;
  const rr_LibraryAxis *x = &spec->library.axis[a];
  int n = rr_library_axis_count(spec, a);
  if (x->step > 0) return x->from + i * x->step;
  if (n <= 1) return x->from;
  return i == n - 1 ? x->to : x->from + (x->to - x->from) * ((double)i / (n - 1));
}

static int first_axis(rr_LibraryKind k) { return k == RR_LIBRARY_TARGETS ? RR_AXIS_X : 0; }
static int end_axis(rr_LibraryKind k) { return k == RR_LIBRARY_TARGETS ? RR_NAXES : RR_AXIS_X; }

long rr_library_size(const rr_Problem *spec) {
  if (spec->library.kind == RR_LIBRARY_NONE) return 0;
  double n = 1;
  for (int a = first_axis(spec->library.kind); a < end_axis(spec->library.kind); a++)
    n *= rr_library_axis_count(spec, a);
  return n > RR_LIBRARY_MAX_ENTRIES ? RR_LIBRARY_MAX_ENTRIES + 1 : (long)n;
}

rr_Status rr_library_point(const rr_Problem *spec, long idx, rr_GaitParams *gait,
                           double target[3], int index[RR_NAXES]) {
  rr_LibraryKind k = spec->library.kind;
  if (k == RR_LIBRARY_NONE || idx < 0 || idx >= rr_library_size(spec)) return RR_ERR_INPUT;
  int at[RR_NAXES] = {0};
  long rest = idx;
  for (int a = end_axis(k) - 1; a >= first_axis(k); a--) {
    int n = rr_library_axis_count(spec, a);
    at[a] = (int)(rest % n);
    rest /= n;
  }
  double v[RR_NAXES];
  for (int a = 0; a < RR_NAXES; a++) v[a] = rr_library_axis_value(spec, a, at[a]);
  if (gait) {
    gait->amplitude = v[RR_AXIS_AMPLITUDE];
    gait->frequency = v[RR_AXIS_FREQUENCY];
    gait->phase_lag = v[RR_AXIS_PHASE_LAG];
    gait->offset = v[RR_AXIS_OFFSET];
  }
  if (target)
    for (int c = 0; c < 3; c++) target[c] = v[RR_AXIS_X + c];
  if (index) memcpy(index, at, sizeof at);
  return RR_OK;
}

/* --- checks ------------------------------------------------------------------------------ */

#define FAIL_AT(k, ...)                                          \
  do {                                                           \
    if (key && keylen > 0) snprintf(key, (size_t)keylen, "%s", (k)); \
    if (msg && msglen > 0) snprintf(msg, (size_t)msglen, __VA_ARGS__); \
    return RR_ERR_INPUT;                                         \
  } while (0)

rr_Status rr_library_spec_check(const rr_Problem *spec, char *key, int keylen, char *msg,
                                int msglen) {
  char path[64];
  rr_LibraryKind k = spec->library.kind;
  if (k == RR_LIBRARY_NONE)
    FAIL_AT("library.kind", "not a library spec: library.kind must be motion or targets");
  for (int a = 0; a < RR_NAXES; a++) {
    snprintf(path, sizeof path, "library.grid.%s", AXIS_NAMES[a]);
    double n = axis_countd(&spec->library.axis[a]);
    if (n > AXIS_MAX) FAIL_AT(path, "%.0f values, more than %d on one axis", n, AXIS_MAX);
    int mine = a >= first_axis(k) && a < end_axis(k);
    if (!mine && n > 1)
      FAIL_AT(path, "a %s library's grid is over %s, not %s", rr_library_kind_str(k),
              k == RR_LIBRARY_MOTION ? "gait parameters (amplitude, frequency, phase_lag, offset)"
                                     : "target poses (x, y, phi)",
              AXIS_NAMES[a]);
  }
  if (k == RR_LIBRARY_MOTION) {
    const rr_LibraryAxis *f = &spec->library.axis[RR_AXIS_FREQUENCY];
    int n = rr_library_axis_count(spec, RR_AXIS_FREQUENCY);
    double last = rr_library_axis_value(spec, RR_AXIS_FREQUENCY, n - 1);
    if (!(f->from > 0) || !(last > 0))
      FAIL_AT("library.grid.frequency",
              "a motion library needs frequencies > 0 (a cycle lasts 2 pi / omega), got %.15g .. %.15g",
              f->from, last);
  } else {
    int constrained = 0;
    for (int c = 0; c < 3; c++) constrained += !isnan(spec->library.axis[RR_AXIS_X + c].from);
    if (!constrained)
      FAIL_AT("library.grid", "a targets library needs at least one of x, y, phi that is not free");
    const rr_PlanOptions *o = &spec->plan;
    const int S = rr_plan_resolved(o).segments, K = rr_plan_nodes(o);
    if (K > RR_LIBRARY_MAX_NODES)
      FAIL_AT(S == 1 ? "plan.nodes" : "plan.segments",
              "a targets library stores schedules of at most %d nodes, this plan has %d",
              RR_LIBRARY_MAX_NODES, K);
  }
  double total = 1;
  for (int a = first_axis(k); a < end_axis(k); a++) total *= axis_countd(&spec->library.axis[a]);
  if (total > RR_LIBRARY_MAX_ENTRIES)
    FAIL_AT("library.grid", "%.0f entries, more than %ld", total, RR_LIBRARY_MAX_ENTRIES);
  return RR_OK;
}
