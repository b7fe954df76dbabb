/* rootless/trajectory.h: the columns of a sampled trajectory, as rows of
 * numbers in memory and as the trajectory CSV of `rootless simulate`.
 *
 * One row per output time, these columns in this order (nj = links - 1):
 *   t, x, y, phi, q1..q{nj}           time (s), head pose (m, rad), joint angles (rad)
 *   dx, dy, dphi, dq1..dq{nj}         their rates
 *   ddx, ddy, ddphi                   head accelerations
 *   th1, d2, th3, dth1, dd2, dth3,    RPR coordinates about nominal.base, rates,
 *   ddth1, ddd2, ddth3                accelerations (undefined on the base point:
 *                                     an empty CSV cell, NaN in memory)
 *   comx, comy, dcomx, dcomy          centre of mass (m) and its velocity (m/s)
 *   tau1..tau{nj}                     joint torques (N m)
 *   ke                                kinetic energy (J)
 * Every other value is finite: a row that is not is refused, never written. */
#ifndef ROOTLESS_TRAJECTORY_H
#define ROOTLESS_TRAJECTORY_H

#include <stddef.h>
#include <stdio.h>

#include "rootless/observe.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Number of columns for a robot of nj joints: 3 nj + 24. */
int rr_trajectory_ncols(int nj);

/* Name of column i (0-based, < rr_trajectory_ncols(nj)) into buf (len bytes;
 * 16 always suffice). RR_ERR_INPUT when i or nj is out of range. */
rr_Status rr_trajectory_column_name(int nj, int i, char *buf, size_t len);

/* RR_OK when every value of o is finite (the RPR part only when defined);
 * else RR_ERR_NONFINITE with err naming the first column that is not and the
 * time ("column d2 is inf at t = 0 s"). err may be NULL. */
rr_Status rr_csv_check(const rr_Observation *o, int nj, char *err, size_t errlen);

/* o as a row of rr_trajectory_ncols(nj) numbers into row (caller's storage),
 * NaN in the RPR columns where they are undefined. RR_ERR_NONFINITE (row
 * untouched, err as from rr_csv_check) when a value is not finite. */
rr_Status rr_trajectory_fill_row(const rr_Observation *o, int nj, double *row, char *err,
                                 size_t errlen);

/* Write the CSV header row for nj joints. RR_ERR_IO when writing fails. */
rr_Status rr_csv_header(FILE *f, int nj);

/* Write o as one CSV row (%.15g, which reads back to 15 significant digits;
 * empty RPR cells where undefined). RR_ERR_NONFINITE with nothing written
 * (err as from rr_csv_check) when a value is not finite; RR_ERR_IO when
 * writing fails. */
rr_Status rr_csv_row(FILE *f, const rr_Observation *o, int nj, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
