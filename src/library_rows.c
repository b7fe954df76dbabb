/* library_rows.c: a gait library's entries: stored (one transaction each),
 * read back and checked, exported as CSV, validated.
 *
 * Every row read is checked before it is used, by query, export and get
 * alike: each column holds the type its table declares (SQLite stores text
 * in a REAL column when it does not look like a number), the grid index is
 * the grid's and the row's axis indices and grid values are those of that
 * index, a schedule is what it claims. A database edited behind rootless's
 * back is refused with the entry and the column at fault, never read as
 * numbers it does not hold.
 *
 * A schedule (a targets entry with nnodes > 1) is stored as JSON text,
 * written and read by cJSON: [[t, A, omega, beta, gamma, psi], ...], one
 * array of six numbers per node, so SQLite's JSON functions can query it
 * (`SELECT json_extract(schedule, '$[1][0]') FROM targets`). Libraries
 * written before cJSON did this hold the same text (the hand-made writer
 * printed exactly this JSON), and read unchanged. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "json_number.h"
#include "library_db_impl.h"

int rr__db_status_of(rr_LibraryKind k, const char *t) {
  for (int v = 0; v < 4; v++)
    if (t && strcmp(t, rr_library_status_str(k, v)) == 0 && (k != RR_LIBRARY_MOTION || v < 2)) return v;
  return -1;
}

double rr__db_real(sqlite3_stmt *s, int c) {
  return sqlite3_column_type(s, c) == SQLITE_NULL ? NAN : sqlite3_column_double(s, c);
}

/* --- entries ------------------------------------------------------------------------ */

rr_Status rr_library_count(rr_Library *L, long *n, long by_status[4]) {
  sqlite3_reset(L->count);
  if (sqlite3_step(L->count) != SQLITE_ROW) return rr__db_fail(L, RR_ERR_IO, "cannot count entries");
  *n = (long)sqlite3_column_int64(L->count, 0);
  sqlite3_reset(L->count);
  if (!by_status) return RR_OK;
  char sql[128];
  snprintf(sql, sizeof sql, "SELECT status, count(*) FROM %s GROUP BY status", rr__db_table(L->kind));
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return rr__db_fail(L, RR_ERR_IO, "count");
  for (int i = 0; i < 4; i++) by_status[i] = 0;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    int v = rr__db_status_of(L->kind, (const char *)sqlite3_column_text(s, 0));
    if (v >= 0) by_status[v] = (long)sqlite3_column_int64(s, 1);
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? RR_OK : rr__db_fail(L, RR_ERR_IO, "count");
}


rr_Status rr_library_done(rr_Library *L, unsigned char *done) {
  memset(done, 0, (size_t)L->size);
  sqlite3_reset(L->select_idx);
  int rc;
  while ((rc = sqlite3_step(L->select_idx)) == SQLITE_ROW) {
    sqlite3_int64 i = sqlite3_column_int64(L->select_idx, 0);
    if (i < 0 || i >= L->size) {
      sqlite3_reset(L->select_idx);
      snprintf(L->err, sizeof L->err, "%s: entry %lld is outside the grid (0 .. %ld)", L->path,
               (long long)i, L->size - 1);
      return RR_ERR_INPUT;
    }
    done[i] = 1;
  }
  sqlite3_reset(L->select_idx);
  return rc == SQLITE_DONE ? RR_OK : rr__db_fail(L, RR_ERR_IO, "cannot read the entries");
}

/* a double, NaN as NULL (SQLite binds NaN as NULL anyway; this says so) */
static void bind_real(sqlite3_stmt *s, int i, double v) {
  if (isnan(v)) sqlite3_bind_null(s, i);
  else sqlite3_bind_double(s, i, v);
}

/* the schedule as JSON text (malloc'd), or NULL when out of memory */
static char *schedule_json(const rr_TargetResult *r) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < r->nnodes; i++) {
    const rr_GaitParams *g = &r->params[i];
    const double v[6] = {r->times[i], g->amplitude, g->frequency, g->phase_lag, g->offset, r->phases[i]};
    cJSON *node = cJSON_CreateArray();
    for (int c = 0; node && c < 6; c++) cJSON_AddItemToArray(node, rr__json_number(v[c]));
    if (!node || cJSON_GetArraySize(node) != 6 || !cJSON_AddItemToArray(a, node)) {
      cJSON_Delete(node);
      cJSON_Delete(a);
      a = NULL;
    }
  }
  char *text = a ? cJSON_PrintUnformatted(a) : NULL;
  cJSON_Delete(a);
  return text;
}

/* [[t, A, omega, beta, gamma, psi], ...] of nnodes finite numbers each into r; 0 or -1 */
static int parse_schedule(const char *s, rr_TargetResult *r, int nnodes) {
  cJSON *a = cJSON_Parse(s);
  int ok = cJSON_IsArray(a) && cJSON_GetArraySize(a) == nnodes;
  for (int i = 0; ok && i < nnodes; i++) {
    const cJSON *node = cJSON_GetArrayItem(a, i);
    double v[6];
    ok = cJSON_IsArray(node) && cJSON_GetArraySize(node) == 6;
    for (int c = 0; ok && c < 6; c++) {
      const cJSON *x = cJSON_GetArrayItem(node, c);
      ok = cJSON_IsNumber(x) && isfinite(x->valuedouble);
      v[c] = ok ? x->valuedouble : 0.0;
    }
    if (ok) {
      r->times[i] = v[0];
      r->params[i] = (rr_GaitParams){v[1], v[2], v[3], v[4]};
      r->phases[i] = v[5];
    }
  }
  cJSON_Delete(a);
  return ok ? 0 : -1;
}

rr_Status rr_library_put(rr_Library *L, const rr_LibraryEntry *e) {
  if (e->kind != L->kind || e->idx < 0 || e->idx >= L->size) {
    snprintf(L->err, sizeof L->err, "%s: entry %ld is not one of this %s library's (0 .. %ld)",
             L->path, e->idx, rr_library_kind_str(L->kind), L->size - 1);
    return RR_ERR_INPUT;
  }
  sqlite3_stmt *s = L->insert;
  char *sched = NULL;
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  int i = 1;
  sqlite3_bind_int64(s, i++, e->idx);
  const char *status = rr_library_status_str(L->kind, e->status);
  if (L->kind == RR_LIBRARY_MOTION) {
    const rr_MotionResult *m = &e->motion;
    for (int a = 0; a < 4; a++) sqlite3_bind_int(s, i++, e->index[a]);
    bind_real(s, i++, e->gait.amplitude);
    bind_real(s, i++, e->gait.frequency);
    bind_real(s, i++, e->gait.phase_lag);
    bind_real(s, i++, e->gait.offset);
    sqlite3_bind_text(s, i++, status, -1, SQLITE_STATIC);
    int ok = e->status == RR_MOTION_OK;
    const double v[11] = {m->forward, m->lateral, m->turn, m->speed, m->distance, m->period,
                          m->energy, m->drive_work, m->effort, m->cot, m->spread};
    for (int c = 0; c < 11; c++) bind_real(s, i++, ok || c == 5 ? v[c] : NAN);
    bind_real(s, i++, ok ? m->transient : NAN);
    if (ok) sqlite3_bind_int(s, i++, m->settled);
    else sqlite3_bind_null(s, i++);
  } else {
    const rr_TargetResult *r = &e->plan;
    for (int a = RR_AXIS_X; a < RR_NAXES; a++) sqlite3_bind_int(s, i++, e->index[a]);
    for (int c = 0; c < 3; c++) bind_real(s, i++, e->target[c]);
    sqlite3_bind_text(s, i++, status, -1, SQLITE_STATIC);
    for (int c = 0; c < 3; c++) bind_real(s, i++, r->reached[c]);
    const double v[6] = {r->err_position, r->err_heading, r->objective, r->energy, r->cot, r->horizon};
    for (int c = 0; c < 6; c++) bind_real(s, i++, v[c]);
    int has = r->nnodes > 0;
    bind_real(s, i++, has ? e->gait.amplitude : NAN);
    bind_real(s, i++, has ? e->gait.frequency : NAN);
    bind_real(s, i++, has ? e->gait.phase_lag : NAN);
    bind_real(s, i++, has ? e->gait.offset : NAN);
    sqlite3_bind_int(s, i++, r->nnodes);
    if (r->nnodes > 1) {
      sched = schedule_json(r);
      if (!sched) {
        snprintf(L->err, sizeof L->err, "out of memory");
        return RR_ERR_MEMORY;
      }
      sqlite3_bind_text(s, i++, sched, -1, SQLITE_STATIC);
    } else {
      sqlite3_bind_null(s, i++);
    }
    bind_real(s, i++, has ? r->phase0 : NAN);
    sqlite3_bind_int(s, i++, r->iterations);
    bind_real(s, i++, r->simulations);
    sqlite3_bind_text(s, i++, r->solver_status, -1, SQLITE_TRANSIENT);
  }
  bind_real(s, i++, e->wall_time);
  sqlite3_bind_text(s, i++, e->message, -1, SQLITE_TRANSIENT);
  int rc = sqlite3_step(s);
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  free(sched);
  if (rc == SQLITE_DONE) return RR_OK;
  if ((rc & 0xff) == SQLITE_CONSTRAINT) {
    snprintf(L->err, sizeof L->err, "%s: entry %ld is already stored (%s)", L->path, e->idx,
             sqlite3_errmsg(L->db));
    return RR_ERR_INPUT;
  }
  return rr__db_fail(L, RR_ERR_IO, "cannot store an entry");
}

/* same value, to a few ulps (the grid is recomputed, not read) */
static int same(double a, double b) {
  if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
  return fabs(a - b) <= 1e-12 * fmax(1.0, fmax(fabs(a), fabs(b)));
}

/* one row against the grid: its point and indices, and finite values where required */
static int check_grid(rr_Library *L, const rr_LibraryEntry *e, char *why, size_t n) {
  rr_GaitParams g;
  double t[3];
  int at[RR_NAXES];
  if (rr_library_point(L->spec, e->idx, &g, t, at) != RR_OK)
    return snprintf(why, n, "outside the grid"), -1;
  int a0 = L->kind == RR_LIBRARY_MOTION ? 0 : RR_AXIS_X, a1 = L->kind == RR_LIBRARY_MOTION ? RR_AXIS_X : RR_NAXES;
  for (int a = a0; a < a1; a++)
    if (e->index[a] != at[a]) return snprintf(why, n, "axis index %d, the grid says %d", e->index[a], at[a]), -1;
  if (!(e->wall_time >= 0)) return snprintf(why, n, "wall_time is not a time"), -1;
  if (L->kind == RR_LIBRARY_MOTION) {
    if (!same(e->gait.amplitude, g.amplitude) || !same(e->gait.frequency, g.frequency) ||
        !same(e->gait.phase_lag, g.phase_lag) || !same(e->gait.offset, g.offset))
      return snprintf(why, n, "its gait is not the grid's"), -1;
    const rr_MotionResult *m = &e->motion;
    if (e->status == RR_MOTION_OK &&
        !(isfinite(m->forward) && isfinite(m->lateral) && isfinite(m->turn) && isfinite(m->speed) &&
          isfinite(m->distance) && isfinite(m->energy)))
      return snprintf(why, n, "status ok with a missing or non-finite result"), -1;
    return 0;
  }
  for (int c = 0; c < 3; c++)
    if (!same(e->target[c], t[c])) return snprintf(why, n, "its target is not the grid's"), -1;
  if (e->status != RR_PLAN_FAILED && e->plan.nnodes < 1)
    return snprintf(why, n, "a plan without a gait"), -1;
  if (e->status == RR_PLAN_REACHED && !(isfinite(e->plan.err_position) && isfinite(e->plan.horizon)))
    return snprintf(why, n, "reached with a missing error or horizon"), -1;
  return 0;
}

/* the type each column must hold, in rr__db_cols order: I integer, R real
 * (an integer is a real), T text; lower case: or NULL */
static const char MOTION_TYPES[] = "IIIIIRRRRTrrrrrrrrrrrriRT";
static const char TARGETS_TYPES[] = "IIIIrrrTrrrrrrrrrrrrrItrirtRT";

/* the name of column c of kind k into buf */
static const char *col_name(rr_LibraryKind k, int c, char *buf, size_t n) {
  const char *p = rr__db_cols(k);
  for (int i = 0; i < c && p; i++) p = strchr(p, ','), p = p ? p + 2 : NULL;
  size_t len = p ? strcspn(p, ",") : 1;
  snprintf(buf, n, "%.*s", (int)len, p ? p : "?");
  return buf;
}

static int check_types(rr_LibraryKind k, sqlite3_stmt *s, char *why, size_t n) {
  const char *types = k == RR_LIBRARY_MOTION ? MOTION_TYPES : TARGETS_TYPES;
  static const char *names[] = {"", "an integer", "a real", "text", "a blob", "NULL"};
  for (int c = 0; types[c]; c++) {
    int t = sqlite3_column_type(s, c), want = types[c] & ~0x20; /* upper case */
    int ok = (t == SQLITE_NULL && types[c] != want) || (want == 'I' && t == SQLITE_INTEGER) ||
             (want == 'R' && (t == SQLITE_FLOAT || t == SQLITE_INTEGER)) ||
             (want == 'T' && t == SQLITE_TEXT);
    if (!ok) {
      char name[32];
      snprintf(why, n, "column %s holds %s, not %s", col_name(k, c, name, sizeof name),
               t >= 1 && t <= 5 ? names[t] : "?", want == 'I' ? "an integer" : want == 'R' ? "a number" : "text");
      return -1;
    }
  }
  return 0;
}

/* an integer column that must fit an int */
static int col_int(sqlite3_stmt *s, int c, int *out) {
  sqlite3_int64 v = sqlite3_column_int64(s, c);
  *out = (int)v;
  return v >= -2147483647 - 1 && v <= 2147483647 ? 0 : -1;
}

int rr__db_row(rr_Library *L, sqlite3_stmt *s, rr_LibraryEntry *e, char *why, size_t n) {
  memset(e, 0, sizeof *e);
  e->kind = L->kind;
  e->idx = (long)sqlite3_column_int64(s, 0);
  if (check_types(L->kind, s, why, n) != 0) return -1;
  int c = 1, bad = 0;
  if (L->kind == RR_LIBRARY_MOTION) {
    rr_MotionResult *m = &e->motion;
    for (int a = 0; a < 4; a++) bad |= col_int(s, c++, &e->index[a]);
    e->gait.amplitude = rr__db_real(s, c++);
    e->gait.frequency = rr__db_real(s, c++);
    e->gait.phase_lag = rr__db_real(s, c++);
    e->gait.offset = rr__db_real(s, c++);
    e->status = rr__db_status_of(L->kind, (const char *)sqlite3_column_text(s, c++));
    double *v[11] = {&m->forward, &m->lateral, &m->turn, &m->speed, &m->distance, &m->period,
                     &m->energy, &m->drive_work, &m->effort, &m->cot, &m->spread};
    for (int k = 0; k < 11; k++) *v[k] = rr__db_real(s, c++);
    m->transient = rr__db_real(s, c++);
    bad |= col_int(s, c++, &m->settled);
  } else {
    rr_TargetResult *r = &e->plan;
    for (int a = RR_AXIS_X; a < RR_NAXES; a++) bad |= col_int(s, c++, &e->index[a]);
    for (int k = 0; k < 3; k++) e->target[k] = rr__db_real(s, c++);
    e->status = rr__db_status_of(L->kind, (const char *)sqlite3_column_text(s, c++));
    for (int k = 0; k < 3; k++) r->reached[k] = rr__db_real(s, c++);
    double *v[6] = {&r->err_position, &r->err_heading, &r->objective, &r->energy, &r->cot, &r->horizon};
    for (int k = 0; k < 6; k++) *v[k] = rr__db_real(s, c++);
    e->gait.amplitude = rr__db_real(s, c++);
    e->gait.frequency = rr__db_real(s, c++);
    e->gait.phase_lag = rr__db_real(s, c++);
    e->gait.offset = rr__db_real(s, c++);
    bad |= col_int(s, c++, &r->nnodes);
    const char *sched = (const char *)sqlite3_column_text(s, c++);
    r->phase0 = rr__db_real(s, c++);
    bad |= col_int(s, c++, &r->iterations);
    r->simulations = rr__db_real(s, c++);
    const char *ss = (const char *)sqlite3_column_text(s, c++);
    snprintf(r->solver_status, sizeof r->solver_status, "%s", ss ? ss : "");
    if (bad || r->nnodes < 0 || r->nnodes > RR_LIBRARY_MAX_NODES)
      return snprintf(why, n, "nnodes %d is not 0 .. %d", r->nnodes, RR_LIBRARY_MAX_NODES), -1;
    if (r->nnodes > 1 && (!sched || parse_schedule(sched, r, r->nnodes) != 0))
      return snprintf(why, n, "its schedule is not %d nodes of 6 finite numbers", r->nnodes), -1;
    if (r->nnodes == 1) {
      r->params[0] = e->gait;
      r->times[0] = 0.0;
      r->phases[0] = r->phase0;
    }
  }
  e->wall_time = rr__db_real(s, c++);
  const char *msg = (const char *)sqlite3_column_text(s, c);
  snprintf(e->message, sizeof e->message, "%s", msg ? msg : "");
  if (bad) return snprintf(why, n, "an integer column out of range"), -1;
  if (e->status < 0) return snprintf(why, n, "its status is not one of the kind's"), -1;
  return check_grid(L, e, why, n);
}

rr_Status rr_library_get(rr_Library *L, long idx, rr_LibraryEntry *e) {
  sqlite3_stmt *s = L->select_one;
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, idx);
  int rc = sqlite3_step(s);
  rr_Status st = RR_OK;
  char why[200];
  if (rc == SQLITE_ROW) {
    if (rr__db_row(L, s, e, why, sizeof why) != 0) {
      snprintf(L->err, sizeof L->err, "%s: entry %ld is malformed: %s", L->path, idx, why);
      st = RR_ERR_INPUT;
    }
  } else if (rc == SQLITE_DONE) {
    snprintf(L->err, sizeof L->err, "%s: entry %ld is not stored", L->path, idx);
    st = RR_ERR_INPUT;
  } else {
    st = rr__db_fail(L, RR_ERR_IO, "cannot read an entry");
  }
  sqlite3_reset(s);
  return st;
}

/* --- export and validation ------------------------------------------------------------------- */

static void csv_text(FILE *f, const char *t) {
  if (!strpbrk(t, ",\"\n\r")) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (; *t; t++) {
    if (*t == '"') fputc('"', f);
    fputc(*t, f);
  }
  fputc('"', f);
}

/* Each row of the kind's table in grid order, checked; each passed to fn
 * (when not NULL) with the statement still on it. RR_OK, RR_ERR_INPUT for
 * a malformed row (named in L->err), RR_ERR_IO, or fn's failure. */
static rr_Status each_row(rr_Library *L, rr_Status (*fn)(sqlite3_stmt *, void *), void *user) {
  char sql[1200], why[200];
  snprintf(sql, sizeof sql, "SELECT %s FROM %s ORDER BY idx", rr__db_cols(L->kind), rr__db_table(L->kind));
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return rr__db_fail(L, RR_ERR_IO, "read");
  rr_LibraryEntry e;
  rr_Status st = RR_OK;
  int rc;
  while (st == RR_OK && (rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (rr__db_row(L, s, &e, why, sizeof why) != 0) {
      snprintf(L->err, sizeof L->err, "%s: entry %ld is malformed: %s", L->path, e.idx, why);
      st = RR_ERR_INPUT;
    } else if (fn) {
      st = fn(s, user);
    }
  }
  if (st == RR_OK && rc != SQLITE_DONE) st = rr__db_fail(L, RR_ERR_IO, "read");
  sqlite3_finalize(s);
  return st;
}

typedef struct Export {
  rr_Library *L;
  FILE *f;
} Export;

/* one row as CSV; a write that fails names its cause */
static rr_Status export_row(sqlite3_stmt *s, void *user) {
  Export *x = user;
  int n = sqlite3_column_count(s);
  for (int c = 0; c < n; c++) {
    if (c) fputc(',', x->f);
    switch (sqlite3_column_type(s, c)) {
      case SQLITE_INTEGER: fprintf(x->f, "%lld", (long long)sqlite3_column_int64(s, c)); break;
      case SQLITE_FLOAT: fprintf(x->f, "%.17g", sqlite3_column_double(s, c)); break;
      case SQLITE_NULL: break;
      default: csv_text(x->f, (const char *)sqlite3_column_text(s, c));
    }
  }
  if (fputc('\n', x->f) == EOF || ferror(x->f)) {
    snprintf(x->L->err, sizeof x->L->err, "writing the CSV failed: %s", strerror(errno ? errno : EIO));
    return RR_ERR_IO;
  }
  return RR_OK;
}

rr_Status rr_library_export_csv(rr_Library *L, FILE *f) {
  static const char *header[2] = {RR__MOTION_COLS, RR__TARGETS_COLS};
  errno = 0;
  for (const char *c = header[L->kind == RR_LIBRARY_TARGETS]; *c; c++)
    if (*c != ' ') fputc(*c, f);
  fputc('\n', f);
  Export x = {L, f};
  rr_Status st = each_row(L, export_row, &x);
  if (st == RR_OK && ferror(f)) { /* the header, with no row after it */
    snprintf(L->err, sizeof L->err, "writing the CSV failed: %s", strerror(errno ? errno : EIO));
    st = RR_ERR_IO;
  }
  return st;
}

rr_Status rr_library_validate(const char *path, char *err, int errlen) {
  rr_Library *L = NULL;
  rr_Status st = rr_library_open(path, &L, err, errlen);
  if (st != RR_OK) return st;
  st = each_row(L, NULL, NULL);
  if (st != RR_OK && err && errlen > 0) snprintf(err, (size_t)errlen, "%s", L->err);
  rr_library_close(L);
  return st;
}
