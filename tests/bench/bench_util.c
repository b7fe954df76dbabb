/* bench_util.c: timing and statistics shared by the benchmark's parts. */
#include <math.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"

double bu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double bu_cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double bu_min(const double *x, int n) {
  double m = INFINITY;
  for (int i = 0; i < n; i++) m = fmin(m, x[i]);
  return m;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double bu_median(double *x, int n) {
  if (n <= 0) return NAN;
  qsort(x, (size_t)n, sizeof *x, cmp_double);
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

double bu_powerlaw(const double *x, const double *y, int n, double *b) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    double lx = log(x[i]), ly = log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  double a = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  if (b) *b = (sy - a * sx) / n;
  return a;
}

double bu_uniform(unsigned *seed, double lo, double hi) {
  unsigned x = *seed ? *seed : 2463534242u;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  *seed = x;
  return lo + (hi - lo) * ((double)x / 4294967296.0);
}

double bu_pose_error(const double pose[3], const double ref[3]) {
  double dp = hypot(pose[0] - ref[0], pose[1] - ref[1]);
  double da = fabs(pose[2] - ref[2]);
  return dp > da ? dp : da;
}

/* iterations of fn that last about min_batch s */
static long calibrate(bu_Fn fn, void *arg, double min_batch) {
  long iters = 1;
  for (;;) {
    double t0 = bu_now();
    for (long i = 0; i < iters; i++) fn(arg);
    if (bu_now() - t0 >= min_batch || iters > (1L << 30)) return iters;
    iters *= 2;
  }
}

int bu_time_calls(int nfn, const bu_Fn *fn, void *const *arg, int reps, double min_batch,
                  double *cost) {
  long *iters = malloc((size_t)nfn * sizeof *iters);
  double *per = malloc((size_t)nfn * (size_t)reps * sizeof *per);
  if (!iters || !per) {
    free(iters);
    free(per);
    return -1;
  }
  for (int f = 0; f < nfn; f++) iters[f] = calibrate(fn[f], arg[f], min_batch);
  for (int r = 0; r < reps; r++)
    for (int f = 0; f < nfn; f++) {
      double t0 = bu_now();
      for (long i = 0; i < iters[f]; i++) fn[f](arg[f]);
      per[f * reps + r] = (bu_now() - t0) / (double)iters[f];
    }
  for (int f = 0; f < nfn; f++) cost[f] = bu_median(per + f * reps, reps);
  free(iters);
  free(per);
  return 0;
}
