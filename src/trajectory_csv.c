/* trajectory_csv.c: the columns of a sampled trajectory (rootless/trajectory.h):
 * names, rows in memory and the trajectory CSV of `rootless simulate` and
 * `rootless plan --trajectory`, all from one table so they never drift. */
#include <math.h>
#include <string.h>

#include "rootless/trajectory.h"

/* A group of columns: named ones (n names), or numbered ones prefix1..prefix{nj}. */
typedef struct Group {
  const char *const *names;
  const char *prefix;
  int n;              /* 0: numbered, nj of them */
  int rpr;            /* defined only when o->rpr_defined */
} Group;

static const char *const T[] = {"t"}, *const POSE[] = {"x", "y", "phi"},
                         *const RATE[] = {"dx", "dy", "dphi"},
                         *const ACC[] = {"ddx", "ddy", "ddphi"},
                         *const RPR[] = {"th1", "d2", "th3"},
                         *const RPRD[] = {"dth1", "dd2", "dth3"},
                         *const RPRA[] = {"ddth1", "ddd2", "ddth3"},
                         *const COM[] = {"comx", "comy"}, *const COMV[] = {"dcomx", "dcomy"},
                         *const KE[] = {"ke"};

static const Group GROUPS[] = {
    {T, NULL, 1, 0},    {POSE, NULL, 3, 0}, {NULL, "q", 0, 0},  {RATE, NULL, 3, 0},
    {NULL, "dq", 0, 0}, {ACC, NULL, 3, 0},  {RPR, NULL, 3, 1},  {RPRD, NULL, 3, 1},
    {RPRA, NULL, 3, 1}, {COM, NULL, 2, 0},  {COMV, NULL, 2, 0}, {NULL, "tau", 0, 0},
    {KE, NULL, 1, 0}};
enum { NGROUPS = sizeof GROUPS / sizeof GROUPS[0] };

/* The values of group g in o (as many as the group has columns). */
static const double *values(const rr_Observation *o, int g) {
  const double *v[NGROUPS] = {&o->t,      o->pose,    o->q,   o->pose_rate, o->qd,
                              o->pose_acc, o->rpr,    o->rpr_rate, o->rpr_acc, o->com,
                              o->com_vel, o->tau,     &o->kinetic_energy};
  return v[g];
}

static int width(int g, int nj) { return GROUPS[g].n ? GROUPS[g].n : nj; }

static void name(int g, int i, char *buf, size_t len) {
  if (GROUPS[g].n) snprintf(buf, len, "%s", GROUPS[g].names[i]);
  else snprintf(buf, len, "%s%d", GROUPS[g].prefix, i + 1);
}

int rr_trajectory_ncols(int nj) {
  int n = 0;
  for (int g = 0; g < NGROUPS; g++) n += width(g, nj);
  return n;
}

rr_Status rr_trajectory_column_name(int nj, int i, char *buf, size_t len) {
  if (nj < 1 || i < 0 || !buf || len == 0) return RR_ERR_INPUT;
  for (int g = 0; g < NGROUPS; i -= width(g, nj), g++)
    if (i < width(g, nj)) {
      name(g, i, buf, len);
      return RR_OK;
    }
  return RR_ERR_INPUT;
}

rr_Status rr_csv_check(const rr_Observation *o, int nj, char *err, size_t errlen) {
  for (int g = 0; g < NGROUPS; g++) {
    if (GROUPS[g].rpr && !o->rpr_defined) continue;
    const double *v = values(o, g);
    for (int i = 0; i < width(g, nj); i++) {
      if (isfinite(v[i])) continue;
      if (err && errlen) {
        char col[32];
        name(g, i, col, sizeof col);
        snprintf(err, errlen, "column %s is %g at t = %.6g s", col, v[i], o->t);
      }
      return RR_ERR_NONFINITE;
    }
  }
  return RR_OK;
}

rr_Status rr_trajectory_fill_row(const rr_Observation *o, int nj, double *row, char *err,
                                 size_t errlen) {
  rr_Status st = rr_csv_check(o, nj, err, errlen);
  if (st != RR_OK) return st;
  for (int g = 0; g < NGROUPS; g++) {
    const double *v = values(o, g);
    for (int i = 0; i < width(g, nj); i++)
      *row++ = GROUPS[g].rpr && !o->rpr_defined ? NAN : v[i];
  }
  return RR_OK;
}

rr_Status rr_csv_header(FILE *f, int nj) {
  int bad = 0;
  for (int g = 0; g < NGROUPS; g++)
    for (int i = 0; i < width(g, nj); i++) {
      char col[32];
      name(g, i, col, sizeof col);
      bad |= fprintf(f, "%s%s", g || i ? "," : "", col) < 0;
    }
  bad |= fputc('\n', f) == EOF;
  return bad ? RR_ERR_IO : RR_OK;
}

rr_Status rr_csv_row(FILE *f, const rr_Observation *o, int nj, char *err, size_t errlen) {
  /* the last line of defence: whatever let it through, no file holds inf or NaN */
  rr_Status st = rr_csv_check(o, nj, err, errlen);
  if (st != RR_OK) return st;
  int bad = 0;
  for (int g = 0; g < NGROUPS; g++) {
    const double *v = values(o, g);
    for (int i = 0; i < width(g, nj); i++) {
      const char *sep = g || i ? "," : "";
      if (GROUPS[g].rpr && !o->rpr_defined) bad |= fputs(sep, f) == EOF; /* empty, never NaN */
      else bad |= fprintf(f, "%s%.15g", sep, v[i]) < 0;
    }
  }
  bad |= fputc('\n', f) == EOF;
  return bad ? RR_ERR_IO : RR_OK;
}
