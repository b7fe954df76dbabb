/* library_grid.c: what ties a database to the spec it was built for: the
 * spec and robot hashes and comparisons (derived from the schema's rows:
 * problem_write.c), a status's name, and the query metric's default scale.
 * The grid itself and its checks are below the loader (problem_grid.c). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "library_impl.h"
#include "rr_math.h"

const char *rr_library_status_str(rr_LibraryKind k, int status) {
  if (k == RR_LIBRARY_MOTION) return status == RR_MOTION_OK ? "ok" : "failed";
  return rr_plan_status_str((rr_PlanStatus)status);
}

double rr__library_wrap(double a) { return remainder(a, 2.0 * RR_PI); }

double rr_library_default_heading_scale(const rr_Problem *spec) {
  double L = 0;
  for (int i = 0; i < spec->links; i++) L += spec->length[i];
  return L / sqrt(12.0);
}

rr_Status rr_library_spec_hash(const rr_Problem *spec, char out[17]) {
  return rr__problem_hash(spec, RR_SPEC_ENTRIES, out);
}

rr_Status rr_library_robot_hash(const rr_Problem *spec, char out[17]) {
  return rr__problem_hash(spec, RR_SPEC_ROBOT, out);
}
