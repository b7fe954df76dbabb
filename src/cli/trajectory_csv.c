/* trajectory_csv.c: the trajectory file of `rootless simulate` (and of
 * `rootless plan --trajectory`): one row per output time. */
#include <math.h>
#include <stdlib.h>

#include "cli/cli.h"

static void cols(FILE *f, const char *prefix, int nj) {
  for (int j = 1; j <= nj; j++) fprintf(f, ",%s%d", prefix, j);
}

void rr_csv_robot(FILE *f, const rr_Problem *p) {
  fprintf(f, "# robot.links: %d\n# robot.length: ", p->links);
  for (int i = 0; i < p->links; i++) {
    /* the shortest of %.15g and %.17g that reads back exactly */
    char buf[32];
    snprintf(buf, sizeof buf, "%.15g", p->length[i]);
    if (strtod(buf, NULL) != p->length[i]) snprintf(buf, sizeof buf, "%.17g", p->length[i]);
    fprintf(f, "%s%s", i ? "," : "", buf);
  }
  fprintf(f, "\n# nominal.type: %s\n", rr_nominal_name(p->model.nominal));
}

void rr_csv_header(FILE *f, int nj) {
  fputs("t,x,y,phi", f);
  cols(f, "q", nj);
  fputs(",dx,dy,dphi", f);
  cols(f, "dq", nj);
  fputs(",ddx,ddy,ddphi,th1,d2,th3,dth1,dd2,dth3,ddth1,ddd2,ddth3,comx,comy,dcomx,dcomy", f);
  cols(f, "tau", nj);
  fputs(",ke\n", f);
}

/* Column col is not finite: say so in err; 1. */
static int report(const char *col, double v, double t, char *err, size_t errlen) {
  if (err && errlen) snprintf(err, errlen, "column %s is %g at t = %.6g s", col, v, t);
  return 1;
}

/* The first non-finite entry of v (n values, columns names[i]) into err; 0 when
 * all are finite. */
static int bad_named(const double *v, int n, const char *const *names, double t, char *err,
                     size_t errlen) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return report(names[i], v[i], t, err, errlen);
  return 0;
}

/* The same for the numbered columns prefix1 .. prefix{n}. */
static int bad_numbered(const double *v, int n, const char *prefix, double t, char *err,
                        size_t errlen) {
  for (int i = 0; i < n; i++) {
    if (isfinite(v[i])) continue;
    char col[32];
    snprintf(col, sizeof col, "%.8s%d", prefix, i + 1);
    return report(col, v[i], t, err, errlen);
  }
  return 0;
}

int rr_csv_check(const rr_Observation *o, int nj, char *err, size_t errlen) {
  static const char *const T[] = {"t"}, *const POSE[] = {"x", "y", "phi"},
                           *const RATE[] = {"dx", "dy", "dphi"},
                           *const ACC[] = {"ddx", "ddy", "ddphi"},
                           *const RPR[] = {"th1", "d2", "th3"},
                           *const RPRD[] = {"dth1", "dd2", "dth3"},
                           *const RPRA[] = {"ddth1", "ddd2", "ddth3"},
                           *const COM[] = {"comx", "comy"}, *const COMV[] = {"dcomx", "dcomy"},
                           *const KE[] = {"ke"};
  const double t = o->t;
  return bad_named(&o->t, 1, T, t, err, errlen) ||
         bad_named(o->pose, 3, POSE, t, err, errlen) ||
         bad_numbered(o->q, nj, "q", t, err, errlen) ||
         bad_named(o->pose_rate, 3, RATE, t, err, errlen) ||
         bad_numbered(o->qd, nj, "dq", t, err, errlen) ||
         bad_named(o->pose_acc, 3, ACC, t, err, errlen) ||
         (o->rpr_defined && (bad_named(o->rpr, 3, RPR, t, err, errlen) ||
                             bad_named(o->rpr_rate, 3, RPRD, t, err, errlen) ||
                             bad_named(o->rpr_acc, 3, RPRA, t, err, errlen))) ||
         bad_named(o->com, 2, COM, t, err, errlen) ||
         bad_named(o->com_vel, 2, COMV, t, err, errlen) ||
         bad_numbered(o->tau, nj, "tau", t, err, errlen) ||
         bad_named(&o->kinetic_energy, 1, KE, t, err, errlen);
}

static void vals(FILE *f, const double *v, int n) {
  for (int i = 0; i < n; i++) fprintf(f, ",%.15g", v[i]);
}

int rr_csv_row(FILE *f, const rr_Observation *o, int nj, char *err, size_t errlen) {
  /* the last line of defence: whatever let it through, no file holds inf or NaN */
  if (rr_csv_check(o, nj, err, errlen)) return RR_EXIT_NUMERIC;
  fprintf(f, "%.15g", o->t);
  vals(f, o->pose, 3);
  vals(f, o->q, nj);
  vals(f, o->pose_rate, 3);
  vals(f, o->qd, nj);
  vals(f, o->pose_acc, 3);
  if (o->rpr_defined) {
    vals(f, o->rpr, 3);
    vals(f, o->rpr_rate, 3);
    vals(f, o->rpr_acc, 3);
  } else {
    fputs(",,,,,,,,,", f); /* undefined on the base point: left empty, never NaN */
  }
  vals(f, o->com, 2);
  vals(f, o->com_vel, 2);
  vals(f, o->tau, nj);
  fprintf(f, ",%.15g\n", o->kinetic_energy);
  return 0;
}
