/* library_grid.c: a library spec's grid (axes, entries, their numbering),
 * its checks, and the hashes and comparisons that keep a database tied to
 * the spec it was built for. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "library_impl.h"
#include "rr_math.h"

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

const char *rr_library_status_str(rr_LibraryKind k, int status) {
  if (k == RR_LIBRARY_MOTION) return status == RR_MOTION_OK ? "ok" : "failed";
  return rr_plan_status_str((rr_PlanStatus)status);
}

double rr__library_wrap(double a) { return remainder(a, 2.0 * RR_PI); }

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

double rr_library_default_heading_scale(const rr_Problem *spec) {
  double L = 0;
  for (int i = 0; i < spec->links; i++) L += spec->length[i];
  return L / sqrt(12.0);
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
    int K = o->mode != RR_PLAN_SCHEDULE ? 1 : o->segments == 1 ? (o->nodes >= 2 ? o->nodes : 2)
                                                               : o->segments + 1;
    if (K > RR_LIBRARY_MAX_NODES)
      FAIL_AT(o->segments == 1 ? "plan.nodes" : "plan.segments",
              "a targets library stores schedules of at most %d nodes, this plan has %d",
              RR_LIBRARY_MAX_NODES, K);
  }
  double total = 1;
  for (int a = first_axis(k); a < end_axis(k); a++) total *= axis_countd(&spec->library.axis[a]);
  if (total > RR_LIBRARY_MAX_ENTRIES)
    FAIL_AT("library.grid", "%.0f entries, more than %ld", total, RR_LIBRARY_MAX_ENTRIES);
  return RR_OK;
}

/* --- the resolved spec as text: hashes and comparisons ------------------------------------ */

char *rr__library_yaml(const rr_Problem *spec, size_t *len) {
  FILE *f = tmpfile();
  if (!f) return NULL;
  char *text = NULL;
  long n = -1;
  if (rr_problem_write_yaml(spec, f) == RR_OK && fflush(f) == 0) n = ftell(f);
  if (n >= 0 && (text = malloc((size_t)n + 1)) != NULL) {
    rewind(f);
    if (fread(text, 1, (size_t)n, f) != (size_t)n) {
      free(text);
      text = NULL;
    } else {
      text[n] = '\0';
      if (len) *len = (size_t)n;
    }
  }
  fclose(f);
  return text;
}

/* One line of resolved YAML: its dotted key and its value. */
typedef struct Line {
  char path[160];
  const char *value; /* into the text: after "key: " (or "" for a section) */
  size_t vlen;
} Line;

typedef struct Reader {
  const char *at;
  char stack[8][64]; /* key names by depth */
} Reader;

/* the next key line, 0 at the end */
static int next_line(Reader *r, Line *ln) {
  while (*r->at) {
    const char *s = r->at, *e = strchr(s, '\n');
    if (!e) e = s + strlen(s);
    r->at = *e ? e + 1 : e;
    size_t ind = 0;
    while (s + ind < e && s[ind] == ' ') ind++;
    const char *k = s + ind, *colon = memchr(k, ':', (size_t)(e - k));
    if (k == e || *k == '#' || !colon) continue;
    size_t depth = ind / 2;
    if (depth >= 8) continue;
    snprintf(r->stack[depth], sizeof r->stack[depth], "%.*s", (int)(colon - k), k);
    size_t at = 0;
    ln->path[0] = '\0';
    for (size_t d = 0; d <= depth && at < sizeof ln->path; d++) {
      int w = snprintf(ln->path + at, sizeof ln->path - at, "%s%s", d ? "." : "", r->stack[d]);
      if (w < 0) break;
      at += (size_t)w;
    }
    const char *v = colon + 1;
    while (v < e && *v == ' ') v++;
    ln->value = v;
    ln->vlen = (size_t)(e - v);
    return 1;
  }
  return 0;
}

static int starts(const char *path, const char *section) {
  size_t n = strlen(section);
  return strncmp(path, section, n) == 0 && (path[n] == '\0' || path[n] == '.');
}

/* Does the line at path take part? Entries depend on neither the labels nor
 * the thread count (nor plan.newton: an entry is planned cold); a motion entry not on the plan, the target or the bench
 * expectation (nor the target axes, which follow target.pose); a targets
 * entry not on the simulation settings (the plan has its own tolerances;
 * simulation.duration is resolved into plan.horizon) nor on the motion keys
 * (the gait axes follow gait.*, which stays as the initial guess). */
static int in_part(const char *path, rr__SpecPart part, const char *kind) {
  if (part == RR_SPEC_ROBOT) return starts(path, "robot") || starts(path, "friction") || starts(path, "drive");
  if (!strcmp(path, "name") || !strcmp(path, "description") || !strcmp(path, "plan.threads") ||
      !strcmp(path, "plan.newton") || !strcmp(path, "expect"))
    return 0;
  if (!strcmp(kind, "motion"))
    return !starts(path, "plan") && !starts(path, "target") && !starts(path, "library.grid.x") &&
           !starts(path, "library.grid.y") && !starts(path, "library.grid.phi");
  if (!strcmp(kind, "targets"))
    return !starts(path, "simulation") && !starts(path, "library.transient") &&
           !starts(path, "library.max_transient") && !starts(path, "library.settle") &&
           !starts(path, "library.cycles") && !starts(path, "library.grid.amplitude") &&
           !starts(path, "library.grid.frequency") && !starts(path, "library.grid.phase_lag") &&
           !starts(path, "library.grid.offset");
  return 1;
}

/* the value of library.kind in a resolved text ("" when absent) */
static void kind_of(const char *yaml, char *kind, size_t n) {
  Reader r;
  Line ln;
  memset(&r, 0, sizeof r);
  r.at = yaml;
  kind[0] = '\0';
  while (next_line(&r, &ln))
    if (!strcmp(ln.path, "library.kind")) {
      snprintf(kind, n, "%.*s", (int)ln.vlen, ln.value);
      return;
    }
}

static int next_in(Reader *r, Line *ln, rr__SpecPart part, const char *kind) {
  while (next_line(r, ln))
    if (in_part(ln->path, part, kind)) return 1;
  return 0;
}

void rr__library_hash_text(const char *yaml, rr__SpecPart part, char out[17]) {
  uint64_t h = 14695981039346656037ull;
  Reader r;
  memset(&r, 0, sizeof r);
  r.at = yaml;
  Line ln;
  char kind[32];
  kind_of(yaml, kind, sizeof kind);
  while (next_in(&r, &ln, part, kind)) {
    const char *pieces[3] = {ln.path, ": ", ln.value};
    size_t lens[3] = {strlen(ln.path), 2, ln.vlen};
    for (int p = 0; p < 3; p++)
      for (size_t i = 0; i < lens[p]; i++) {
        h ^= (unsigned char)pieces[p][i];
        h *= 1099511628211ull;
      }
    h ^= '\n';
    h *= 1099511628211ull;
  }
  snprintf(out, 17, "%016llx", (unsigned long long)h);
}

/* the hash of one part of the spec's resolved text */
static rr_Status part_hash(const rr_Problem *spec, rr__SpecPart part, char out[17]) {
  char *y = rr__library_yaml(spec, NULL);
  if (!y) return RR_ERR_MEMORY;
  rr__library_hash_text(y, part, out);
  free(y);
  return RR_OK;
}

rr_Status rr_library_spec_hash(const rr_Problem *spec, char out[17]) {
  return part_hash(spec, RR_SPEC_ENTRIES, out);
}

rr_Status rr_library_robot_hash(const rr_Problem *spec, char out[17]) {
  return part_hash(spec, RR_SPEC_ROBOT, out);
}

int rr__library_compare(const char *a, const char *b, rr__SpecPart part, const char *label_a,
                        const char *label_b, char *why, size_t whylen) {
  Reader ra, rb;
  memset(&ra, 0, sizeof ra);
  memset(&rb, 0, sizeof rb);
  ra.at = a;
  rb.at = b;
  Line la, lb;
  char ka[32], kb[32];
  kind_of(a, ka, sizeof ka);
  kind_of(b, kb, sizeof kb);
  if (part == RR_SPEC_ENTRIES && strcmp(ka, kb) != 0) {
    snprintf(why, whylen, "library.kind: %s in %s, %s in %s", ka[0] ? ka : "none", label_a,
             kb[0] ? kb : "none", label_b);
    return 1;
  }
  for (;;) {
    int ha = next_in(&ra, &la, part, ka), hb = next_in(&rb, &lb, part, kb);
    if (!ha && !hb) return 0;
    if (ha && hb && strcmp(la.path, lb.path) == 0) {
      if (la.vlen == lb.vlen && memcmp(la.value, lb.value, la.vlen) == 0) continue;
      snprintf(why, whylen, "%s: %.*s in %s, %.*s in %s", la.path, (int)(la.vlen > 60 ? 60 : la.vlen),
               la.value, label_a, (int)(lb.vlen > 60 ? 60 : lb.vlen), lb.value, label_b);
      return 1;
    }
    if (ha && (!hb || strcmp(la.path, lb.path) != 0))
      snprintf(why, whylen, "%s: in %s only", la.path, label_a);
    else
      snprintf(why, whylen, "%s: in %s only", lb.path, label_b);
    return 1;
  }
}
