/* library_db_impl.h: what the database files of the gait library share:
 * library_db.c opens, creates and checks a database; library_rows.c stores,
 * reads, exports and validates its entries; library_query.c answers
 * nearest-entry queries. Not installed. */
#ifndef ROOTLESS_LIBRARY_DB_IMPL_H
#define ROOTLESS_LIBRARY_DB_IMPL_H

#include <sqlite3.h>

#include "library_impl.h"

struct rr_Library {
  sqlite3 *db;
  char *path;
  rr_Problem *spec;          /* the stored spec, as loaded */
  rr_LibraryKind kind;
  long size;                 /* grid entries */
  sqlite3_stmt *insert, *select_one, *select_idx, *count;
  char err[1024];
};

/* the columns, in the order of the INSERT and of every SELECT that reads entries */
#define RR__MOTION_COLS                                                                        \
  "idx, i_amplitude, i_frequency, i_phase_lag, i_offset, amplitude, frequency, phase_lag, "   \
  "offset, status, forward, lateral, turn, speed, distance, period, energy, drive_work, "     \
  "effort, cot, spread, transient, settled, wall_time, message"
#define RR__MOTION_NCOLS 25
#define RR__TARGETS_COLS                                                                       \
  "idx, i_x, i_y, i_phi, x, y, phi, status, reached_x, reached_y, reached_phi, err_position, " \
  "err_heading, objective, energy, cot, horizon, amplitude, frequency, phase_lag, offset, "    \
  "nnodes, schedule, phase0, iterations, simulations, solver_status, wall_time, message"
#define RR__TARGETS_NCOLS 29

static inline const char *rr__db_table(rr_LibraryKind k) {
  return k == RR_LIBRARY_MOTION ? "motion" : "targets";
}
static inline const char *rr__db_cols(rr_LibraryKind k) {
  return k == RR_LIBRARY_MOTION ? RR__MOTION_COLS : RR__TARGETS_COLS;
}

/* L->err = "PATH: what: sqlite's message"; returns st */
rr_Status rr__db_fail(rr_Library *L, rr_Status st, const char *what);

/* A column as a double, NULL as NaN. */
double rr__db_real(sqlite3_stmt *s, int c);

/* A row (columns in rr__db_cols order) into e, checked against the
 * library's grid and the columns' types: 0, or -1 with why (n bytes) saying
 * what is wrong ("column forward holds text"). */
int rr__db_row(rr_Library *L, sqlite3_stmt *s, rr_LibraryEntry *e, char *why, size_t n);

/* The status named by text for kind k, or -1. */
int rr__db_status_of(rr_LibraryKind k, const char *t);

#endif
