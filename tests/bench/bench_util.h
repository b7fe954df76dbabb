/* bench_util.h: timing and statistics shared by the benchmark's parts. */
#ifndef ROOTLESS_BENCH_UTIL_H
#define ROOTLESS_BENCH_UTIL_H

/* Monotonic wall clock (s). */
double bu_now(void);

/* This process's processor time (s): on a shared machine, less of other
 * programs' noise than the wall clock. */
double bu_cpu_now(void);

/* Least of x (n). */
double bu_min(const double *x, int n);

/* Median of x (n), reordering x. */
double bu_median(double *x, int n);

/* Least-squares slope and intercept of log(y) against log(x) (n points):
 * y ~ exp(b) x^a. Returns a, writes b if not NULL. */
double bu_powerlaw(const double *x, const double *y, int n, double *b);

/* A deterministic uniform draw in [lo, hi) (xorshift). */
double bu_uniform(unsigned *seed, double lo, double hi);

/* The pose error the whole-run comparisons use: max(|p - p_ref| (m),
 * |phi - phi_ref| (rad)) of two head poses (x, y, phi). */
double bu_pose_error(const double pose[3], const double ref[3]);

/* Cost of one call of each fn[i](arg[i]) (s) into cost[i], i < nfn: batches
 * long enough to read the clock well (about min_batch s each), taken in
 * turn so that the machine's noise falls on all of them alike, and the
 * median over reps rounds. Returns 0, or -1 when out of memory. */
typedef void (*bu_Fn)(void *arg);
int bu_time_calls(int nfn, const bu_Fn *fn, void *const *arg, int reps, double min_batch,
                  double *cost);

#endif
