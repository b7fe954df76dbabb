/* trajectory_csv.c: the trajectory file of `rootless simulate` (and of
 * `rootless plan --trajectory`): one row per output time. */
#include "cli/cli.h"

static void cols(FILE *f, const char *prefix, int nj) {
  for (int j = 1; j <= nj; j++) fprintf(f, ",%s%d", prefix, j);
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

static void vals(FILE *f, const double *v, int n) {
  for (int i = 0; i < n; i++) fprintf(f, ",%.15g", v[i]);
}

void rr_csv_row(FILE *f, const rr_Observation *o, int nj) {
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
}
