/* library_db.c: gait libraries in SQLite.
 *
 * The schema (version 2; PRAGMA user_version = 2, application_id 0x72726C62 "rrlb"):
 *
 *   meta(key TEXT PRIMARY KEY, value TEXT)   one row each:
 *     format          "rootless gait library"
 *     schema_version  "1"
 *     kind            "motion" | "targets"
 *     spec            the resolved spec, YAML as rr_problem_write_yaml writes it
 *     spec_hash       FNV-1a 64 of the spec's lines its entries depend on (rr_library_spec_hash)
 *     robot_hash      FNV-1a 64 of its robot, friction and drive sections
 *     problem_json    the same spec as JSON (for other tools)
 *     grid_size       number of grid entries
 *     grid_order      how an entry's index maps to the axes
 *     heading_scale   the default rho of the query metric (m/rad)
 *     created, rootless_version
 *   runs(id, started, finished, jobs, ranks, workers, entries, outcome)
 *                                            one row per build run
 *   motion(idx INTEGER PRIMARY KEY, i_amplitude, i_frequency, i_phase_lag, i_offset,
 *          amplitude, frequency, phase_lag, offset, status ('ok' | 'failed'),
 *          forward, lateral, turn, speed, distance, period, energy, drive_work,
 *          effort, cot, spread, transient, settled, wall_time, message)
 *   targets(idx INTEGER PRIMARY KEY, i_x, i_y, i_phi, x, y, phi,
 *          status ('reached' | 'not_reached' | 'infeasible' | 'failed'),
 *          reached_x, reached_y, reached_phi, err_position, err_heading,
 *          objective, energy, cot, horizon, amplitude, frequency, phase_lag,
 *          offset, nnodes, schedule, phase0, iterations, simulations,
 *          solver_status, wall_time, message)
 *   indexes: motion(forward, lateral) WHERE status = 'ok';
 *            targets(x, y); targets(x, y) WHERE status = 'reached'
 *
 * Only the kind's table exists. idx, the grid index, is the primary key, so an
 * entry is stored at most once; each entry is one INSERT in its own
 * transaction, durable on return (journal_mode WAL, synchronous FULL), so a
 * build killed at any moment keeps every entry it stored and none twice.
 * SQL NULL stands for NaN (a free target component, a result that does not
 * exist). A schedule is stored as text: [[t, A, omega, beta, gamma, psi], ...].
 *
 * A database belongs to one spec: opening it for a build re-reads the stored
 * spec with the current schema and compares it, line by line, with the new
 * one (so a key added to the schema later, with its default, does not orphan
 * old libraries); the first line that differs is named. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <sqlite3.h>

#include "library_impl.h"

#ifndef ROOTLESS_VERSION
#define ROOTLESS_VERSION "unknown"
#endif

#define APPLICATION_ID 0x72726C62 /* "rrlb" */
#define FORMAT "rootless gait library"

struct rr_Library {
  sqlite3 *db;
  char *path;
  rr_Problem *spec;          /* the stored spec, as loaded */
  rr_LibraryKind kind;
  long size;                 /* grid entries */
  sqlite3_stmt *insert, *select_one, *select_idx, *count;
  char err[1024];
};

static const char *MOTION_SQL =
    "CREATE TABLE motion(\n"
    "  idx INTEGER PRIMARY KEY CHECK (idx >= 0),\n"
    "  i_amplitude INTEGER NOT NULL, i_frequency INTEGER NOT NULL,\n"
    "  i_phase_lag INTEGER NOT NULL, i_offset INTEGER NOT NULL,\n"
    "  amplitude REAL NOT NULL, frequency REAL NOT NULL, phase_lag REAL NOT NULL,\n"
    "  offset REAL NOT NULL,\n"
    "  status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),\n"
    "  forward REAL, lateral REAL, turn REAL, speed REAL, distance REAL, period REAL,\n"
    "  energy REAL, drive_work REAL, effort REAL, cot REAL, spread REAL,\n"
    "  transient REAL, settled INTEGER,\n"
    "  wall_time REAL NOT NULL, message TEXT NOT NULL);\n"
    "CREATE INDEX motion_by_motion ON motion(forward, lateral) WHERE status = 'ok';\n";

static const char *TARGETS_SQL =
    "CREATE TABLE targets(\n"
    "  idx INTEGER PRIMARY KEY CHECK (idx >= 0),\n"
    "  i_x INTEGER NOT NULL, i_y INTEGER NOT NULL, i_phi INTEGER NOT NULL,\n"
    "  x REAL, y REAL, phi REAL,\n"
    "  status TEXT NOT NULL CHECK (status IN ('reached', 'not_reached', 'infeasible', 'failed')),\n"
    "  reached_x REAL, reached_y REAL, reached_phi REAL, err_position REAL, err_heading REAL,\n"
    "  objective REAL, energy REAL, cot REAL, horizon REAL,\n"
    "  amplitude REAL, frequency REAL, phase_lag REAL, offset REAL,\n"
    "  nnodes INTEGER NOT NULL, schedule TEXT, phase0 REAL,\n"
    "  iterations INTEGER, simulations REAL, solver_status TEXT,\n"
    "  wall_time REAL NOT NULL, message TEXT NOT NULL);\n"
    "CREATE INDEX targets_by_pose ON targets(x, y);\n"
    "CREATE INDEX targets_reached_by_pose ON targets(x, y) WHERE status = 'reached';\n";

/* the columns, in the order of the INSERT and of every SELECT that reads entries */
static const char *MOTION_COLS =
    "idx, i_amplitude, i_frequency, i_phase_lag, i_offset, amplitude, frequency, phase_lag, "
    "offset, status, forward, lateral, turn, speed, distance, period, energy, drive_work, "
    "effort, cot, spread, transient, settled, wall_time, message";
#define MOTION_NCOLS 25
static const char *TARGETS_COLS =
    "idx, i_x, i_y, i_phi, x, y, phi, status, reached_x, reached_y, reached_phi, err_position, "
    "err_heading, objective, energy, cot, horizon, amplitude, frequency, phase_lag, offset, "
    "nnodes, schedule, phase0, iterations, simulations, solver_status, wall_time, message";
#define TARGETS_NCOLS 29

static const char *table(rr_LibraryKind k) { return k == RR_LIBRARY_MOTION ? "motion" : "targets"; }
static const char *cols(rr_LibraryKind k) { return k == RR_LIBRARY_MOTION ? MOTION_COLS : TARGETS_COLS; }

static char *dup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* err = "PATH: what: sqlite's message" */
static rr_Status db_fail(rr_Library *L, rr_Status st, const char *what) {
  snprintf(L->err, sizeof L->err, "%s: %s: %s", L->path, what, L->db ? sqlite3_errmsg(L->db) : "?");
  return st;
}

const char *rr_library_error(const rr_Library *lib) { return lib ? lib->err : ""; }
const rr_Problem *rr_library_spec(const rr_Library *lib) { return lib->spec; }
rr_LibraryKind rr_library_kind(const rr_Library *lib) { return lib->kind; }

void rr_library_close(rr_Library *L) {
  if (!L) return;
  sqlite3_finalize(L->insert);
  sqlite3_finalize(L->select_one);
  sqlite3_finalize(L->select_idx);
  sqlite3_finalize(L->count);
  if (L->db) sqlite3_close(L->db);
  rr_problem_free(L->spec);
  free(L->path);
  free(L);
}

static int exec(rr_Library *L, const char *sql) {
  return sqlite3_exec(L->db, sql, NULL, NULL, NULL);
}

/* the value of a meta key (malloc'd), or NULL */
static char *meta_get(rr_Library *L, const char *key) {
  sqlite3_stmt *s = NULL;
  char *v = NULL;
  if (sqlite3_prepare_v2(L->db, "SELECT value FROM meta WHERE key = ?1", -1, &s, NULL) != SQLITE_OK)
    return NULL;
  sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
  if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_type(s, 0) == SQLITE_TEXT)
    v = dup((const char *)sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  return v;
}

static int meta_put(rr_Library *L, const char *key, const char *value) {
  sqlite3_stmt *s = NULL;
  int rc = sqlite3_prepare_v2(L->db, "INSERT INTO meta(key, value) VALUES (?1, ?2)", -1, &s, NULL);
  if (rc == SQLITE_OK) {
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, value, -1, SQLITE_STATIC);
    rc = sqlite3_step(s) == SQLITE_DONE ? SQLITE_OK : SQLITE_ERROR;
  }
  sqlite3_finalize(s);
  return rc;
}

static void utc_now(char *buf, size_t n) {
  time_t t = time(NULL);
  struct tm *tm = gmtime(&t);
  if (!tm || strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", tm) == 0) snprintf(buf, n, "?");
}

/* --- opening ------------------------------------------------------------------------ */

static rr_Library *new_library(const char *path, char *err, int errlen) {
  rr_Library *L = calloc(1, sizeof *L);
  if (L) L->path = dup(path);
  if (!L || !L->path) {
    free(L);
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "out of memory");
    return NULL;
  }
  return L;
}

static rr_Status open_db(rr_Library *L, int flags) {
  int rc = sqlite3_open_v2(L->path, &L->db, flags, NULL);
  if (rc != SQLITE_OK) {
    snprintf(L->err, sizeof L->err, "%s: cannot open: %s", L->path,
             L->db ? sqlite3_errmsg(L->db) : sqlite3_errstr(rc));
    return RR_ERR_IO;
  }
  sqlite3_busy_timeout(L->db, 10000);
  sqlite3_extended_result_codes(L->db, 1);
  return RR_OK;
}

static rr_Status prepare(rr_Library *L) {
  char sql[1024];
  snprintf(sql, sizeof sql, "INSERT INTO %s(%s) VALUES (?1", table(L->kind), cols(L->kind));
  int n = L->kind == RR_LIBRARY_MOTION ? MOTION_NCOLS : TARGETS_NCOLS;
  for (int i = 2; i <= n; i++) snprintf(sql + strlen(sql), sizeof sql - strlen(sql), ", ?%d", i);
  snprintf(sql + strlen(sql), sizeof sql - strlen(sql), ")");
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->insert, NULL) != SQLITE_OK)
    return db_fail(L, RR_ERR_INPUT, "not a valid library (its entry table)");
  snprintf(sql, sizeof sql, "SELECT %s FROM %s WHERE idx = ?1", cols(L->kind), table(L->kind));
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->select_one, NULL) != SQLITE_OK)
    return db_fail(L, RR_ERR_INPUT, "not a valid library (its entry table)");
  snprintf(sql, sizeof sql, "SELECT idx FROM %s", table(L->kind));
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->select_idx, NULL) != SQLITE_OK)
    return db_fail(L, RR_ERR_INPUT, "not a valid library");
  snprintf(sql, sizeof sql, "SELECT count(*) FROM %s", table(L->kind));
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->count, NULL) != SQLITE_OK)
    return db_fail(L, RR_ERR_INPUT, "not a valid library");
  return RR_OK;
}

/* Check the meta table and load the stored spec. */
static rr_Status check_library(rr_Library *L) {
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                         -1, &s, NULL) != SQLITE_OK)
    return db_fail(L, RR_ERR_INPUT, "not a rootless library");
  int have = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_int(s, 0) == 1;
  sqlite3_finalize(s);
  if (!have) {
    snprintf(L->err, sizeof L->err, "%s: not a rootless gait library (a SQLite database without its meta table)",
             L->path);
    return RR_ERR_INPUT;
  }
  char *format = meta_get(L, "format"), *version = meta_get(L, "schema_version");
  char *kind = meta_get(L, "kind"), *spec = meta_get(L, "spec"), *hash = meta_get(L, "spec_hash");
  rr_Status st = RR_OK;
  char want[32], got[17];
  snprintf(want, sizeof want, "%d", RR_LIBRARY_SCHEMA_VERSION);
  if (!format || strcmp(format, FORMAT) != 0) {
    snprintf(L->err, sizeof L->err, "%s: not a rootless gait library (meta.format is %s)", L->path,
             format ? format : "missing");
    st = RR_ERR_INPUT;
  } else if (!version || strcmp(version, want) != 0) {
    snprintf(L->err, sizeof L->err,
             "%s: library schema version %.20s, this rootless reads version %s", L->path,
             version ? version : "(missing)", want);
    st = RR_ERR_INPUT;
  } else if (!kind || !spec || !hash) {
    snprintf(L->err, sizeof L->err, "%s: not a valid library: meta.%s is missing", L->path,
             !kind ? "kind" : !spec ? "spec" : "spec_hash");
    st = RR_ERR_INPUT;
  }
  if (st == RR_OK) {
    char name[1100];
    snprintf(name, sizeof name, "%s (stored spec)", L->path);
    rr_ProblemError pe;
    rr_Status ps = rr_problem_parse(spec, strlen(spec), name, NULL, 0, &L->spec, &pe);
    if (ps != RR_OK) {
      snprintf(L->err, sizeof L->err, "the stored spec does not load: %s", pe.message);
      st = ps == RR_ERR_MEMORY ? ps : RR_ERR_INPUT;
    }
  }
  /* the hash of the stored spec as read back, over the schema's rows */
  if (st == RR_OK) st = rr__problem_hash(L->spec, RR_SPEC_ENTRIES, got);
  if (st == RR_OK && strcmp(got, hash) != 0) {
    snprintf(L->err, sizeof L->err,
             "%s: the stored spec does not match its hash (%.20s, the spec hashes to %s): the "
             "database was altered",
             L->path, hash, got);
    st = RR_ERR_INPUT;
  }
  if (st == RR_OK && L->spec->library.kind == RR_LIBRARY_NONE) {
    snprintf(L->err, sizeof L->err, "%s: the stored spec is not a library spec (library.kind none)", L->path);
    st = RR_ERR_INPUT;
  }
  if (st == RR_OK && strcmp(kind, rr_library_kind_str(L->spec->library.kind)) != 0) {
    snprintf(L->err, sizeof L->err, "%s: meta.kind (%.20s) disagrees with the stored spec (%s)",
             L->path, kind, rr_library_kind_str(L->spec->library.kind));
    st = RR_ERR_INPUT;
  }
  if (st == RR_OK) {
    L->kind = L->spec->library.kind;
    L->size = rr_library_size(L->spec);
    st = prepare(L);
  }
  free(format);
  free(version);
  free(kind);
  free(spec);
  free(hash);
  return st;
}

/* is the file there? (C11: try to open it) */
static int exists(const char *path) {
  FILE *f = fopen(path, "rb");
  if (f) fclose(f);
  return f != NULL;
}

rr_Status rr_library_open(const char *path, rr_Library **out, char *err, int errlen) {
  *out = NULL;
  rr_Library *L = new_library(path, err, errlen);
  if (!L) return RR_ERR_MEMORY;
  rr_Status st = RR_OK;
  if (!exists(path)) {
    snprintf(L->err, sizeof L->err, "%s: cannot open: no such file (or not readable)", path);
    st = RR_ERR_IO;
  }
  /* read-write when allowed, so that closing removes the WAL files; we never write */
  if (st == RR_OK && open_db(L, SQLITE_OPEN_READWRITE) != RR_OK) {
    sqlite3_close(L->db);
    L->db = NULL;
    st = open_db(L, SQLITE_OPEN_READONLY);
  }
  if (st == RR_OK) st = check_library(L);
  if (st != RR_OK) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s", L->err);
    rr_library_close(L);
    return st;
  }
  *out = L;
  return RR_OK;
}

/* a new library's schema, meta and spec, in one transaction */
static rr_Status create_schema(rr_Library *L, const rr_Problem *spec, const char *yaml) {
  char hash[17], robot[17], buf[64];
  char *json = rr_problem_to_json(spec);
  if (!json || rr__problem_hash(spec, RR_SPEC_ENTRIES, hash) != RR_OK ||
      rr__problem_hash(spec, RR_SPEC_ROBOT, robot) != RR_OK) {
    free(json);
    snprintf(L->err, sizeof L->err, "out of memory");
    return RR_ERR_MEMORY;
  }
  char sql[256];
  snprintf(sql, sizeof sql, "PRAGMA application_id = %d; PRAGMA user_version = %d;", APPLICATION_ID,
           RR_LIBRARY_SCHEMA_VERSION);
  int rc = exec(L, sql);
  if (rc == SQLITE_OK)
    rc = exec(L, "CREATE TABLE meta(key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL) WITHOUT ROWID;"
                 "CREATE TABLE runs(id INTEGER PRIMARY KEY, started TEXT NOT NULL, finished TEXT,"
                 " jobs INTEGER NOT NULL, ranks INTEGER NOT NULL, workers TEXT NOT NULL,"
                 " entries INTEGER, outcome TEXT);");
  if (rc == SQLITE_OK) rc = exec(L, spec->library.kind == RR_LIBRARY_MOTION ? MOTION_SQL : TARGETS_SQL);
  if (rc == SQLITE_OK) rc = meta_put(L, "format", FORMAT);
  snprintf(buf, sizeof buf, "%d", RR_LIBRARY_SCHEMA_VERSION);
  if (rc == SQLITE_OK) rc = meta_put(L, "schema_version", buf);
  if (rc == SQLITE_OK) rc = meta_put(L, "kind", rr_library_kind_str(spec->library.kind));
  if (rc == SQLITE_OK) rc = meta_put(L, "spec", yaml);
  if (rc == SQLITE_OK) rc = meta_put(L, "spec_hash", hash);
  if (rc == SQLITE_OK) rc = meta_put(L, "robot_hash", robot);
  if (rc == SQLITE_OK) rc = meta_put(L, "problem_json", json);
  snprintf(buf, sizeof buf, "%ld", rr_library_size(spec));
  if (rc == SQLITE_OK) rc = meta_put(L, "grid_size", buf);
  if (rc == SQLITE_OK)
    rc = meta_put(L, "grid_order",
                  spec->library.kind == RR_LIBRARY_MOTION
                      ? "row-major over (amplitude, frequency, phase_lag, offset), offset fastest"
                      : "row-major over (x, y, phi), phi fastest");
  snprintf(buf, sizeof buf, "%.17g", rr_library_default_heading_scale(spec));
  if (rc == SQLITE_OK) rc = meta_put(L, "heading_scale", buf);
  utc_now(buf, sizeof buf);
  if (rc == SQLITE_OK) rc = meta_put(L, "created", buf);
  if (rc == SQLITE_OK) rc = meta_put(L, "rootless_version", ROOTLESS_VERSION);
  free(json);
  return rc == SQLITE_OK ? RR_OK : db_fail(L, RR_ERR_IO, "cannot create the library");
}

/* the stored spec, re-read by the current schema, against the new one */
static rr_Status same_spec(rr_Library *L, const rr_Problem *spec) {
  char why[512];
  const char *src = spec->source ? spec->source : "the spec";
  rr_Status st = RR_OK;
  int robot = rr__problem_diff(L->spec, spec, RR_SPEC_ROBOT, L->path, src, why, sizeof why);
  int entries = robot ? 0 : rr__problem_diff(L->spec, spec, RR_SPEC_ENTRIES, L->path, src, why, sizeof why);
  if (robot < 0 || entries < 0) {
    snprintf(L->err, sizeof L->err, "out of memory");
    st = RR_ERR_MEMORY;
  } else if (robot) {
    snprintf(L->err, sizeof L->err,
             "%s is a library of another robot (%s); build it into a new --db, or with the spec "
             "stored in it (rootless library export --db %s --spec FILE.yaml)",
             L->path, why, L->path);
    st = RR_ERR_INPUT;
  } else if (entries) {
    snprintf(L->err, sizeof L->err,
             "%s is a library of another spec (%s); build it into a new --db, or with the spec "
             "stored in it (rootless library export --db %s --spec FILE.yaml)",
             L->path, why, L->path);
    st = RR_ERR_INPUT;
  }
  return st;
}

/* no tables at all? (an error here: not a SQLite database) */
static rr_Status is_empty(rr_Library *L, int *empty) {
  sqlite3_stmt *s = NULL;
  rr_Status st = RR_OK;
  if (sqlite3_prepare_v2(L->db, "SELECT count(*) FROM sqlite_master", -1, &s, NULL) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    *empty = sqlite3_column_int(s, 0) == 0;
  else
    st = db_fail(L, (sqlite3_errcode(L->db) & 0xff) == SQLITE_NOTADB ? RR_ERR_INPUT : RR_ERR_IO,
                 "not a library");
  sqlite3_finalize(s);
  return st;
}

rr_Status rr_library_create(const char *path, const rr_Problem *spec, rr_Library **out, char *err,
                            int errlen) {
  *out = NULL;
  char key[64];
  rr_Library *L = new_library(path, err, errlen);
  if (!L) return RR_ERR_MEMORY;
  rr_Status st = rr_library_spec_check(spec, key, (int)sizeof key, L->err, (int)sizeof L->err);
  if (st != RR_OK) {
    char msg[1024];
    snprintf(msg, sizeof msg, "%.300s: %.60s: %.600s", spec->source ? spec->source : "spec", key, L->err);
    snprintf(L->err, sizeof L->err, "%s", msg);
  }
  char *yaml = st == RR_OK ? rr__problem_yaml(spec, NULL) : NULL;
  if (st == RR_OK && !yaml) {
    snprintf(L->err, sizeof L->err, "out of memory");
    st = RR_ERR_MEMORY;
  }
  if (st == RR_OK) st = open_db(L, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  /* an empty database gets the schema; any other must already be this
   * spec's library, and is not touched before that is checked. WAL is set
   * outside any transaction (it is persistent); BEGIN IMMEDIATE makes two
   * builds that start together agree on who creates the schema. */
  int empty = 0;
  if (st == RR_OK) st = is_empty(L, &empty);
  if (st == RR_OK && empty) {
    if (exec(L, "PRAGMA journal_mode = WAL") != SQLITE_OK)
      st = db_fail(L, RR_ERR_IO, "cannot use it as a library");
    if (st == RR_OK && exec(L, "BEGIN IMMEDIATE") != SQLITE_OK) st = db_fail(L, RR_ERR_IO, "cannot lock");
    if (st == RR_OK) {
      st = is_empty(L, &empty);
      if (st == RR_OK && empty) st = create_schema(L, spec, yaml);
      if (st == RR_OK && exec(L, "COMMIT") != SQLITE_OK) st = db_fail(L, RR_ERR_IO, "cannot commit");
      if (st != RR_OK) exec(L, "ROLLBACK");
    }
  }
  if (st == RR_OK) st = check_library(L);
  if (st == RR_OK) st = same_spec(L, spec);
  /* durable commits: the WAL is synced at every one (per connection) */
  if (st == RR_OK && (exec(L, "PRAGMA journal_mode = WAL") != SQLITE_OK ||
                      exec(L, "PRAGMA synchronous = FULL") != SQLITE_OK))
    st = db_fail(L, RR_ERR_IO, "cannot set WAL and synchronous = FULL");
  free(yaml);
  if (st != RR_OK) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s", L->err);
    rr_library_close(L);
    return st;
  }
  *out = L;
  return RR_OK;
}

/* the status named by text, or -1 */
static int status_of(rr_LibraryKind k, const char *t) {
  for (int v = 0; v < 4; v++)
    if (t && strcmp(t, rr_library_status_str(k, v)) == 0 && (k != RR_LIBRARY_MOTION || v < 2)) return v;
  return -1;
}

rr_Status rr_library_set_sync(rr_Library *L, int full) {
  return exec(L, full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL") == SQLITE_OK
             ? RR_OK
             : db_fail(L, RR_ERR_IO, "cannot set synchronous");
}

/* --- entries ------------------------------------------------------------------------ */

rr_Status rr_library_count(rr_Library *L, long *n, long by_status[4]) {
  sqlite3_reset(L->count);
  if (sqlite3_step(L->count) != SQLITE_ROW) return db_fail(L, RR_ERR_IO, "cannot count entries");
  *n = (long)sqlite3_column_int64(L->count, 0);
  sqlite3_reset(L->count);
  if (!by_status) return RR_OK;
  char sql[128];
  snprintf(sql, sizeof sql, "SELECT status, count(*) FROM %s GROUP BY status", table(L->kind));
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return db_fail(L, RR_ERR_IO, "count");
  for (int i = 0; i < 4; i++) by_status[i] = 0;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    int v = status_of(L->kind, (const char *)sqlite3_column_text(s, 0));
    if (v >= 0) by_status[v] = (long)sqlite3_column_int64(s, 1);
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? RR_OK : db_fail(L, RR_ERR_IO, "count");
}

char *rr_library_meta(rr_Library *L, const char *key) { return meta_get(L, key); }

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
  return rc == SQLITE_DONE ? RR_OK : db_fail(L, RR_ERR_IO, "cannot read the entries");
}

/* a double, NaN as NULL (SQLite binds NaN as NULL anyway; this says so) */
static void bind_real(sqlite3_stmt *s, int i, double v) {
  if (isnan(v)) sqlite3_bind_null(s, i);
  else sqlite3_bind_double(s, i, v);
}

static char *schedule_text(const rr_TargetResult *r) {
  size_t cap = (size_t)r->nnodes * 6 * 26 + 8, at = 0;
  char *t = malloc(cap);
  if (!t) return NULL;
  t[at++] = '[';
  for (int i = 0; i < r->nnodes; i++) {
    const rr_GaitParams *g = &r->params[i];
    at += (size_t)snprintf(t + at, cap - at, "%s[%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]",
                           i ? ", " : "", r->times[i], g->amplitude, g->frequency, g->phase_lag,
                           g->offset, r->phases[i]);
  }
  snprintf(t + at, cap - at, "]");
  return t;
}

/* parse [[t, A, w, b, g, psi], ...]; 0 on success */
static int parse_schedule(const char *s, rr_TargetResult *r, int nnodes) {
  const char *p = s;
  while (*p == ' ') p++;
  if (*p++ != '[') return -1;
  for (int i = 0; i < nnodes; i++) {
    double v[6];
    while (*p == ' ' || (i > 0 && *p == ',')) p++;
    if (*p++ != '[') return -1;
    for (int c = 0; c < 6; c++) {
      char *end;
      v[c] = strtod(p, &end);
      if (end == p || !isfinite(v[c])) return -1;
      p = end;
      while (*p == ' ') p++;
      if (*p++ != (c < 5 ? ',' : ']')) return -1;
    }
    r->times[i] = v[0];
    r->params[i] = (rr_GaitParams){v[1], v[2], v[3], v[4]};
    r->phases[i] = v[5];
  }
  while (*p == ' ') p++;
  return *p == ']' && p[1] == '\0' ? 0 : -1;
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
      sched = schedule_text(r);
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
  return db_fail(L, RR_ERR_IO, "cannot store an entry");
}

static double col_real(sqlite3_stmt *s, int c) {
  return sqlite3_column_type(s, c) == SQLITE_NULL ? NAN : sqlite3_column_double(s, c);
}

/* A row (columns in cols(kind) order) into e; -1 when it is malformed. */
static int row_entry(rr_Library *L, sqlite3_stmt *s, rr_LibraryEntry *e) {
  memset(e, 0, sizeof *e);
  e->kind = L->kind;
  e->idx = (long)sqlite3_column_int64(s, 0);
  int c = 1;
  if (L->kind == RR_LIBRARY_MOTION) {
    rr_MotionResult *m = &e->motion;
    for (int a = 0; a < 4; a++) e->index[a] = sqlite3_column_int(s, c++);
    e->gait.amplitude = col_real(s, c++);
    e->gait.frequency = col_real(s, c++);
    e->gait.phase_lag = col_real(s, c++);
    e->gait.offset = col_real(s, c++);
    e->status = status_of(L->kind, (const char *)sqlite3_column_text(s, c++));
    double *v[11] = {&m->forward, &m->lateral, &m->turn, &m->speed, &m->distance, &m->period,
                     &m->energy, &m->drive_work, &m->effort, &m->cot, &m->spread};
    for (int k = 0; k < 11; k++) *v[k] = col_real(s, c++);
    m->transient = col_real(s, c++);
    m->settled = sqlite3_column_int(s, c++);
  } else {
    rr_TargetResult *r = &e->plan;
    for (int a = RR_AXIS_X; a < RR_NAXES; a++) e->index[a] = sqlite3_column_int(s, c++);
    for (int k = 0; k < 3; k++) e->target[k] = col_real(s, c++);
    e->status = status_of(L->kind, (const char *)sqlite3_column_text(s, c++));
    for (int k = 0; k < 3; k++) r->reached[k] = col_real(s, c++);
    double *v[6] = {&r->err_position, &r->err_heading, &r->objective, &r->energy, &r->cot, &r->horizon};
    for (int k = 0; k < 6; k++) *v[k] = col_real(s, c++);
    e->gait.amplitude = col_real(s, c++);
    e->gait.frequency = col_real(s, c++);
    e->gait.phase_lag = col_real(s, c++);
    e->gait.offset = col_real(s, c++);
    r->nnodes = sqlite3_column_int(s, c++);
    const char *sched = (const char *)sqlite3_column_text(s, c++);
    r->phase0 = col_real(s, c++);
    r->iterations = sqlite3_column_int(s, c++);
    r->simulations = col_real(s, c++);
    const char *ss = (const char *)sqlite3_column_text(s, c++);
    snprintf(r->solver_status, sizeof r->solver_status, "%s", ss ? ss : "");
    if (r->nnodes < 0 || r->nnodes > RR_LIBRARY_MAX_NODES) return -1;
    if (r->nnodes > 1 && (!sched || parse_schedule(sched, r, r->nnodes) != 0)) return -1;
    if (r->nnodes == 1) {
      r->params[0] = e->gait;
      r->times[0] = 0.0;
      r->phases[0] = r->phase0;
    }
  }
  e->wall_time = col_real(s, c++);
  const char *msg = (const char *)sqlite3_column_text(s, c);
  snprintf(e->message, sizeof e->message, "%s", msg ? msg : "");
  return e->status < 0 ? -1 : 0;
}

rr_Status rr_library_get(rr_Library *L, long idx, rr_LibraryEntry *e) {
  sqlite3_stmt *s = L->select_one;
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, idx);
  int rc = sqlite3_step(s);
  rr_Status st = RR_OK;
  if (rc == SQLITE_ROW) {
    if (row_entry(L, s, e) != 0) {
      snprintf(L->err, sizeof L->err, "%s: entry %ld is malformed", L->path, idx);
      st = RR_ERR_INPUT;
    }
  } else if (rc == SQLITE_DONE) {
    snprintf(L->err, sizeof L->err, "%s: entry %ld is not stored", L->path, idx);
    st = RR_ERR_INPUT;
  } else {
    st = db_fail(L, RR_ERR_IO, "cannot read an entry");
  }
  sqlite3_reset(s);
  return st;
}

/* --- runs ------------------------------------------------------------------------------ */

rr_Status rr_library_run_begin(rr_Library *L, int jobs, int ranks, const char *workers, long *run) {
  sqlite3_stmt *s = NULL;
  char t[32];
  utc_now(t, sizeof t);
  int rc = sqlite3_prepare_v2(L->db, "INSERT INTO runs(started, jobs, ranks, workers) VALUES (?1, ?2, ?3, ?4)",
                              -1, &s, NULL);
  if (rc == SQLITE_OK) {
    sqlite3_bind_text(s, 1, t, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(s, 2, jobs);
    sqlite3_bind_int(s, 3, ranks);
    sqlite3_bind_text(s, 4, workers, -1, SQLITE_TRANSIENT);
    rc = sqlite3_step(s);
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) return db_fail(L, RR_ERR_IO, "cannot record the run");
  *run = (long)sqlite3_last_insert_rowid(L->db);
  return RR_OK;
}

rr_Status rr_library_run_end(rr_Library *L, long run, long entries, const char *outcome) {
  sqlite3_stmt *s = NULL;
  char t[32];
  utc_now(t, sizeof t);
  int rc = sqlite3_prepare_v2(L->db, "UPDATE runs SET finished = ?1, entries = ?2, outcome = ?3 WHERE id = ?4",
                              -1, &s, NULL);
  if (rc == SQLITE_OK) {
    sqlite3_bind_text(s, 1, t, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(s, 2, entries);
    sqlite3_bind_text(s, 3, outcome, -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(s, 4, run);
    rc = sqlite3_step(s);
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? RR_OK : db_fail(L, RR_ERR_IO, "cannot record the run");
}

/* --- queries ------------------------------------------------------------------------------ */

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

static double term(double a, double b) { return isnan(a) || isnan(b) ? 0.0 : (a - b) * (a - b); }

static double pose_distance(const double q[3], const double t[3], double rho) {
  double dphi = isnan(q[2]) || isnan(t[2]) ? 0.0 : rho * rr__library_wrap(q[2] - t[2]);
  return sqrt(term(q[0], t[0]) + term(q[1], t[1]) + dphi * dphi);
}

static double motion_distance(const double q[3], const rr_MotionResult *m, double rho) {
  double dt = rho * (q[2] - m->turn);
  return sqrt(term(q[0], m->forward) + term(q[1], m->lateral) + dt * dt);
}

/* Scan rows of `where` (with ?1..?4 the window when windowed) into the k best. */
static rr_Status scan(rr_Library *L, const char *where, const double win[4], const double q[3],
                      double rho, int k, rr_LibraryHit *hits, int *n) {
  char sql[1400];
  snprintf(sql, sizeof sql, "SELECT %s FROM %s WHERE %s", cols(L->kind), table(L->kind), where);
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return db_fail(L, RR_ERR_IO, "query");
  if (win)
    for (int i = 0; i < 4; i++) sqlite3_bind_double(s, i + 1, win[i]);
  rr_LibraryEntry e;
  int rc;
  *n = 0;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (row_entry(L, s, &e) != 0) {
      sqlite3_finalize(s);
      snprintf(L->err, sizeof L->err, "%s: entry %ld is malformed", L->path, e.idx);
      return RR_ERR_INPUT;
    }
    double d = L->kind == RR_LIBRARY_MOTION ? motion_distance(q, &e.motion, rho)
                                            : pose_distance(q, e.target, rho);
    offer(hits, k, n, d, &e);
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? RR_OK : db_fail(L, RR_ERR_IO, "query");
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

rr_Status rr_library_nearest_target(rr_Library *L, const double pose[3], double rho,
                                    int reached_only, int k, rr_LibraryHit *hits, int *nhits) {
  *nhits = 0;
  if (L->kind != RR_LIBRARY_TARGETS) {
    snprintf(L->err, sizeof L->err, "%s is a %s library: query it with --motion", L->path,
             rr_library_kind_str(L->kind));
    return RR_ERR_INPUT;
  }
  if (k < 1) return RR_OK;
  if (!(rho > 0)) rho = rr_library_default_heading_scale(L->spec);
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
  if (L->kind != RR_LIBRARY_MOTION) {
    snprintf(L->err, sizeof L->err, "%s is a %s library: query it with --target", L->path,
             rr_library_kind_str(L->kind));
    return RR_ERR_INPUT;
  }
  if (k < 1) return RR_OK;
  if (!(rho > 0)) rho = rr_library_default_heading_scale(L->spec);
  sqlite3_stmt *s = NULL;
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  long count = 0;
  if (sqlite3_prepare_v2(L->db,
                         "SELECT min(forward), max(forward), min(lateral), max(lateral), count(*) "
                         "FROM motion WHERE status = 'ok'",
                         -1, &s, NULL) != SQLITE_OK || sqlite3_step(s) != SQLITE_ROW) {
    sqlite3_finalize(s);
    return db_fail(L, RR_ERR_IO, "query");
  }
  lo[0] = col_real(s, 0);
  hi[0] = col_real(s, 1);
  lo[1] = col_real(s, 2);
  hi[1] = col_real(s, 3);
  count = (long)sqlite3_column_int64(s, 4);
  sqlite3_finalize(s);
  if (count == 0) return RR_OK;
  double r0 = fmax(hi[0] - lo[0], hi[1] - lo[1]) / sqrt((double)count);
  return windowed(L, "status = 'ok'", "forward", "lateral", motion, rho, r0, lo, hi, k, hits, nhits);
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

rr_Status rr_library_export_csv(rr_Library *L, FILE *f) {
  char sql[1200];
  snprintf(sql, sizeof sql, "SELECT %s FROM %s ORDER BY idx", cols(L->kind), table(L->kind));
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) return db_fail(L, RR_ERR_IO, "export");
  int n = sqlite3_column_count(s), rc;
  for (int c = 0; c < n; c++) fprintf(f, "%s%s", c ? "," : "", sqlite3_column_name(s, c));
  fputc('\n', f);
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    for (int c = 0; c < n; c++) {
      if (c) fputc(',', f);
      switch (sqlite3_column_type(s, c)) {
        case SQLITE_INTEGER: fprintf(f, "%lld", (long long)sqlite3_column_int64(s, c)); break;
        case SQLITE_FLOAT: fprintf(f, "%.17g", sqlite3_column_double(s, c)); break;
        case SQLITE_NULL: break;
        default: csv_text(f, (const char *)sqlite3_column_text(s, c));
      }
    }
    fputc('\n', f);
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) return db_fail(L, RR_ERR_IO, "export");
  return ferror(f) ? RR_ERR_IO : RR_OK;
}

rr_Status rr_library_write_spec(rr_Library *L, FILE *f) {
  char *spec = meta_get(L, "spec");
  if (!spec) return db_fail(L, RR_ERR_IO, "cannot read the spec");
  fputs(spec, f);
  free(spec);
  return ferror(f) ? RR_ERR_IO : RR_OK;
}

/* same value, to a few ulps (the grid is recomputed, not read) */
static int same(double a, double b) {
  if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
  return fabs(a - b) <= 1e-12 * fmax(1.0, fmax(fabs(a), fabs(b)));
}

/* one row against the grid: its point and indices, and finite values where required */
static int check_row(rr_Library *L, const rr_LibraryEntry *e, char *why, size_t n) {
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

rr_Status rr_library_validate(const char *path, char *err, int errlen) {
  rr_Library *L = NULL;
  rr_Status st = rr_library_open(path, &L, err, errlen);
  if (st != RR_OK) return st;
  char sql[1200], why[200];
  snprintf(sql, sizeof sql, "SELECT %s FROM %s ORDER BY idx", cols(L->kind), table(L->kind));
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK) st = db_fail(L, RR_ERR_INPUT, "read");
  rr_LibraryEntry e;
  int rc = SQLITE_DONE;
  while (st == RR_OK && (rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (row_entry(L, s, &e) != 0) {
      snprintf(L->err, sizeof L->err, "%s: entry %ld is malformed (status, nnodes or schedule)", path, e.idx);
      st = RR_ERR_INPUT;
    } else if (check_row(L, &e, why, sizeof why) != 0) {
      snprintf(L->err, sizeof L->err, "%s: entry %ld: %s", path, e.idx, why);
      st = RR_ERR_INPUT;
    }
  }
  if (st == RR_OK && rc != SQLITE_DONE) st = db_fail(L, RR_ERR_INPUT, "read");
  sqlite3_finalize(s);
  if (st != RR_OK && err && errlen > 0) snprintf(err, (size_t)errlen, "%s", L->err);
  rr_library_close(L);
  return st;
}

int rr_library_same_robot(const rr_Library *L, const rr_Problem *p, char *why, int whylen) {
  char dummy[8];
  if (!why || whylen <= 0) {
    why = dummy;
    whylen = (int)sizeof dummy;
  }
  return rr__problem_diff(L->spec, p, RR_SPEC_ROBOT, L->path, p->source ? p->source : "the problem",
                          why, (size_t)whylen) == 0;
}
