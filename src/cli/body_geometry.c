/* body_geometry.c: where the links are, from a head pose and joint angles
 * (MODEL.md section 1), for plots and animations. */
#include <math.h>

#include "cli/cli.h"

void rr_body_points(const double pose[3], const double *q, int nj, const double *length,
                    double *xy) {
  /* the head tip, then each link running back from its front end */
  double phi = pose[2];
  xy[0] = pose[0];
  xy[1] = pose[1];
  for (int i = 1; i <= nj + 1; i++) {
    xy[2 * i] = xy[2 * i - 2] - length[i - 1] * cos(phi);
    xy[2 * i + 1] = xy[2 * i - 1] - length[i - 1] * sin(phi);
    if (i <= nj) phi += q[i - 1];
  }
}

void rr_trajectory_body(const rr_Trajectory *tr, long r, const double *length, double *xy) {
  /* the pose and joint columns need not be adjacent: look them up */
  const double *row = tr->v + (size_t)r * (size_t)tr->ncols;
  double pose[3] = {row[rr_trajectory_col(tr, "x")], row[rr_trajectory_col(tr, "y")],
                    row[rr_trajectory_col(tr, "phi")]};
  int q1 = rr_trajectory_col(tr, "q1");
  rr_body_points(pose, row + q1, tr->nj, length, xy);
}
