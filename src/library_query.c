/* library_query.c: the k entries of a gait library nearest to a target
 * pose or to a wanted motion per cycle (the metrics of rootless/library.h),
 * through the (x, y) or (forward, lateral) index: a window grown until it
 * holds the k nearest. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "library_db_impl.h"

/* a query must be numbers (NaN: free, for poses) that a distance can take */
static rr_Status check_query(rr_Library *L, const double q[3], double rho, int free_ok) {
  for (int i = 0; i < 3; i++)
    if (isinf(q[i]) || (isnan(q[i]) && !free_ok)) {
      snprintf(L->err, sizeof L->err, "query component %d is %s", i + 1, isnan(q[i]) ? "NaN" : "infinite");
      return RR_ERR_INPUT;
    }
  if (!isfinite(rho)) {
    snprintf(L->err, sizeof L->err, "the heading scale is not finite");
    return RR_ERR_INPUT;
  }
  return RR_OK;
}

/* keep the k best hits sorted by (distance, idx) */
static void offer(rr_LibraryHit *hits, int k, int *n, double d, const rr_LibraryEntry *e) {
  int pos = *n;
  while (pos > 0 && (hits[pos - 1].distance > d ||
                     (hits[pos - 1].distance == d && hits[pos - 1].entry.idx > e->idx)))
    pos--;
  if (pos >= k) return;
  int last = *n < k ? *n : k - 1;
  memmove(hits + pos + 1, hits + pos, (size_t)(last - pos) * sizeof *hits);
  hits[pos].distance = d;
  hits[pos].entry = *e;
  if (*n < k) (*n)++;
}

/* a difference, 0 when either side is free (NaN) */
static double diff(double a, double b) { return isnan(a) || isnan(b) ? 0.0 : a - b; }

/* hypot, not sqrt of squares: no overflow before the distance itself does */
static double pose_distance(const double q[3], const double t[3], double rho) {
  double dphi = isnan(q[2]) || isnan(t[2]) ? 0.0 : rho * rr__library_wrap(q[2] - t[2]);
  return hypot(hypot(diff(q[0], t[0]), diff(q[1], t[1])), dphi);
}

static double motion_distance(const double q[3], const rr_MotionResult *m, double rho) {
  return hypot(hypot(diff(q[0], m->forward), diff(q[1], m->lateral)), rho * (q[2] - m->turn));
}

/* The window columns must hold numbers (or NULL) in every row: a row whose
 * cx or cy holds text would never fall in a window, so it is looked for
 * here, through the covering index, rather than silently left out. */
static rr_Status window_columns(rr_Library *L, const char *cx, const char *cy) {
  char sql[400];
  snprintf(sql, sizeof sql,
           "SELECT idx, typeof(%s) NOT IN ('real', 'integer', 'null') FROM %s WHERE typeof(%s) NOT IN "
           "('real', 'integer', 'null') OR typeof(%s) NOT IN ('real', 'integer', 'null') LIMIT 1",
           cx, rr__db_table(L->kind), cx, cy);
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return rr__db_fail(L, RR_ERR_IO, "query");
  int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW)
    snprintf(L->err, sizeof L->err, "%s: entry %lld is malformed: column %s does not hold a number",
             L->path, (long long)sqlite3_column_int64(s, 0), sqlite3_column_int(s, 1) ? cx : cy);
  sqlite3_finalize(s);
  if (rc == SQLITE_ROW) return RR_ERR_INPUT;
  return rc == SQLITE_DONE ? RR_OK : rr__db_fail(L, RR_ERR_IO, "query");
}

/* Scan rows of `where` (with ?1..?4 the window when windowed) into the k best. */
static rr_Status scan(rr_Library *L, const char *where, const double win[4], const double q[3],
                      double rho, int k, rr_LibraryHit *hits, int *n) {
  char sql[1400];
  snprintf(sql, sizeof sql, "SELECT %s FROM %s WHERE %s", rr__db_cols(L->kind), rr__db_table(L->kind), where);
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return rr__db_fail(L, RR_ERR_IO, "query");
  if (win)
    for (int i = 0; i < 4; i++) sqlite3_bind_double(s, i + 1, win[i]);
  rr_LibraryEntry e;
  char why[200];
  int rc;
  *n = 0;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (rr__db_row(L, s, &e, why, sizeof why) != 0) {
      sqlite3_finalize(s);
      snprintf(L->err, sizeof L->err, "%s: entry %ld is malformed: %s", L->path, e.idx, why);
      return RR_ERR_INPUT;
    }
    double d = L->kind == RR_LIBRARY_MOTION ? motion_distance(q, &e.motion, rho)
                                            : pose_distance(q, e.target, rho);
    if (!isfinite(d)) {
      sqlite3_finalize(s);
      snprintf(L->err, sizeof L->err,
               "the query is too far from entry %ld to measure (its distance overflows)", e.idx);
      return RR_ERR_INPUT;
    }
    offer(hits, k, n, d, &e);
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? RR_OK : rr__db_fail(L, RR_ERR_IO, "query");
}

/* The k nearest by a metric whose first two terms are plain differences in
 * the columns cx, cy: a window |dx| <= r, |dy| <= r holds every entry within
 * r, so once it holds k of them with d <= r those are the k nearest. The
 * window starts at r0 and doubles until then, or until it covers the
 * extent [lo, hi] of the data, when it holds everything. */
static rr_Status windowed(rr_Library *L, const char *filter, const char *cx, const char *cy,
                          const double q[3], double rho, double r0, const double lo[2],
                          const double hi[2], int k, rr_LibraryHit *hits, int *n) {
  char where[400];
  snprintf(where, sizeof where, "%s%s%s BETWEEN ?1 AND ?2 AND %s BETWEEN ?3 AND ?4", filter,
           filter[0] ? " AND " : "", cx, cy);
  double reach = 0;
  for (int c = 0; c < 2; c++) reach = fmax(reach, fmax(fabs(q[c] - lo[c]), fabs(q[c] - hi[c])));
  for (double r = r0 > 0 ? r0 : 1e-9;; r *= 2) {
    double win[4] = {q[0] - r, q[0] + r, q[1] - r, q[1] + r};
    rr_Status st = scan(L, where, win, q, rho, k, hits, n);
    if (st != RR_OK) return st;
    if ((*n == k && hits[k - 1].distance <= r) || r >= reach) return RR_OK;
  }
}

static double axis_min(const rr_Problem *p, int a) {
  int n = rr_library_axis_count(p, a);
  return fmin(rr_library_axis_value(p, a, 0), rr_library_axis_value(p, a, n - 1));
}
static double axis_max(const rr_Problem *p, int a) {
  int n = rr_library_axis_count(p, a);
  return fmax(rr_library_axis_value(p, a, 0), rr_library_axis_value(p, a, n - 1));
}
static double axis_spacing(const rr_Problem *p, int a) {
  int n = rr_library_axis_count(p, a);
  return n > 1 ? (axis_max(p, a) - axis_min(p, a)) / (n - 1) : 0.0;
}

/* What both queries check first: the library's kind, the query (a free
 * component only for poses), the window columns; and the default rho. */
static rr_Status begin_query(rr_Library *L, rr_LibraryKind want, const double q[3], double *rho) {
  int targets = want == RR_LIBRARY_TARGETS;
  if (L->kind != want) {
    snprintf(L->err, sizeof L->err, "%s is a %s library: query it with %s", L->path,
             rr_library_kind_str(L->kind), targets ? "--motion" : "--target");
    return RR_ERR_INPUT;
  }
  if (check_query(L, q, *rho, targets) != RR_OK) return RR_ERR_INPUT;
  rr_Status st = window_columns(L, targets ? "x" : "forward", targets ? "y" : "lateral");
  if (st == RR_OK && !(*rho > 0)) *rho = rr_library_default_heading_scale(L->spec);
  return st;
}

rr_Status rr_library_nearest_target(rr_Library *L, const double pose[3], double rho,
                                    int reached_only, int k, rr_LibraryHit *hits, int *nhits) {
  *nhits = 0;
  rr_Status st = begin_query(L, RR_LIBRARY_TARGETS, pose, &rho);
  if (st != RR_OK || k < 1) return st;
  const rr_Problem *p = L->spec;
  const char *filter = reached_only ? "status = 'reached'" : "";
  /* a free x or y (in the query or the library) leaves nothing to window on */
  if (isnan(pose[0]) || isnan(pose[1]) || isnan(p->library.axis[RR_AXIS_X].from) ||
      isnan(p->library.axis[RR_AXIS_Y].from))
    return scan(L, reached_only ? filter : "1", NULL, pose, rho, k, hits, nhits);
  double lo[2] = {axis_min(p, RR_AXIS_X), axis_min(p, RR_AXIS_Y)};
  double hi[2] = {axis_max(p, RR_AXIS_X), axis_max(p, RR_AXIS_Y)};
  double r0 = fmax(axis_spacing(p, RR_AXIS_X), axis_spacing(p, RR_AXIS_Y));
  return windowed(L, filter, "x", "y", pose, rho, r0, lo, hi, k, hits, nhits);
}

rr_Status rr_library_nearest_motion(rr_Library *L, const double motion[3], double rho, int k,
                                    rr_LibraryHit *hits, int *nhits) {
  *nhits = 0;
  rr_Status st = begin_query(L, RR_LIBRARY_MOTION, motion, &rho);
  if (st != RR_OK || k < 1) return st;
  sqlite3_stmt *s = NULL;
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  long count = 0;
  if (sqlite3_prepare_v2(L->db,
                         "SELECT min(forward), max(forward), min(lateral), max(lateral), count(*) "
                         "FROM motion WHERE status = 'ok'",
                         -1, &s, NULL) != SQLITE_OK || sqlite3_step(s) != SQLITE_ROW) {
    sqlite3_finalize(s);
    return rr__db_fail(L, RR_ERR_IO, "query");
  }
  lo[0] = rr__db_real(s, 0);
  hi[0] = rr__db_real(s, 1);
  lo[1] = rr__db_real(s, 2);
  hi[1] = rr__db_real(s, 3);
  count = (long)sqlite3_column_int64(s, 4);
  sqlite3_finalize(s);
  if (count == 0) return RR_OK;
  double r0 = fmax(hi[0] - lo[0], hi[1] - lo[1]) / sqrt((double)count);
  return windowed(L, "status = 'ok'", "forward", "lateral", motion, rho, r0, lo, hi, k, hits, nhits);
}
