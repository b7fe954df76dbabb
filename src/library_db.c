/* library_db.c: gait libraries in SQLite.
 *
 * The schema (version 2; PRAGMA user_version = 2, application_id 0x72726C62 "rrlb"):
 *
 *   meta(key TEXT PRIMARY KEY, value TEXT)   one row each:
 *     format          "rootless gait library"
 *     schema_version  "2"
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
 * exist). A schedule is stored as JSON text, [[t, A, omega, beta, gamma, psi], ...]
 * (library_rows.c).
 *
 * Reading checks what the file claims before trusting it: application_id and
 * user_version, the meta table and the stored spec's hash, every stored index
 * on the grid (here); each row's types and grid values as it is read
 * (library_rows.c). A database in a read-only directory, where its WAL files
 * cannot be made, is read as immutable (open_read).
 *
 * A database belongs to one spec: opening it for a build re-reads the stored
 * spec with the current schema and compares it, line by line, with the new
 * one (so a key added to the schema later, with its default, does not orphan
 * old libraries); the first line that differs is named. */
#define _POSIX_C_SOURCE 200809L /* stat */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <sqlite3.h>

#include "library_db_impl.h"

#ifndef ROOTLESS_VERSION
#define ROOTLESS_VERSION "unknown"
#endif

#define APPLICATION_ID 0x72726C62 /* "rrlb" */
#define FORMAT "rootless gait library"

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
    "  nnodes INTEGER NOT NULL, schedule TEXT CHECK (schedule IS NULL OR json_valid(schedule)),\n"
    "  phase0 REAL,\n"
    "  iterations INTEGER, simulations REAL, solver_status TEXT,\n"
    "  wall_time REAL NOT NULL, message TEXT NOT NULL);\n"
    "CREATE INDEX targets_by_pose ON targets(x, y);\n"
    "CREATE INDEX targets_reached_by_pose ON targets(x, y) WHERE status = 'reached';\n";

static char *dup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

rr_Status rr__db_fail(rr_Library *L, rr_Status st, const char *what) {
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
  snprintf(sql, sizeof sql, "INSERT INTO %s(%s) VALUES (?1", rr__db_table(L->kind), rr__db_cols(L->kind));
  int n = L->kind == RR_LIBRARY_MOTION ? RR__MOTION_NCOLS : RR__TARGETS_NCOLS;
  for (int i = 2; i <= n; i++) snprintf(sql + strlen(sql), sizeof sql - strlen(sql), ", ?%d", i);
  snprintf(sql + strlen(sql), sizeof sql - strlen(sql), ")");
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->insert, NULL) != SQLITE_OK)
    return rr__db_fail(L, RR_ERR_INPUT, "not a valid library (its entry table)");
  snprintf(sql, sizeof sql, "SELECT %s FROM %s WHERE idx = ?1", rr__db_cols(L->kind), rr__db_table(L->kind));
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->select_one, NULL) != SQLITE_OK)
    return rr__db_fail(L, RR_ERR_INPUT, "not a valid library (its entry table)");
  snprintf(sql, sizeof sql, "SELECT idx FROM %s", rr__db_table(L->kind));
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->select_idx, NULL) != SQLITE_OK)
    return rr__db_fail(L, RR_ERR_INPUT, "not a valid library");
  snprintf(sql, sizeof sql, "SELECT count(*) FROM %s", rr__db_table(L->kind));
  if (sqlite3_prepare_v2(L->db, sql, -1, &L->count, NULL) != SQLITE_OK)
    return rr__db_fail(L, RR_ERR_INPUT, "not a valid library");
  return RR_OK;
}

/* the integer a PRAGMA query answers, or -1 */
static long pragma_int(rr_Library *L, const char *sql) {
  sqlite3_stmt *s = NULL;
  long v = -1;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
    v = (long)sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  return v;
}

/* Every stored index on the grid (the primary key's two ends: no scan). */
static rr_Status check_indices(rr_Library *L) {
  char sql[128];
  snprintf(sql, sizeof sql, "SELECT min(idx), max(idx) FROM %s", rr__db_table(L->kind));
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, sql, -1, &s, NULL) != SQLITE_OK || sqlite3_step(s) != SQLITE_ROW) {
    sqlite3_finalize(s);
    return rr__db_fail(L, RR_ERR_INPUT, "not a valid library (its entry table)");
  }
  rr_Status st = RR_OK;
  for (int c = 0; c < 2 && st == RR_OK; c++) {
    int t = sqlite3_column_type(s, c);
    sqlite3_int64 v = sqlite3_column_int64(s, c);
    if (t != SQLITE_NULL && (t != SQLITE_INTEGER || v < 0 || v >= L->size)) {
      snprintf(L->err, sizeof L->err, "%s: not a valid library: it holds an entry %s outside the grid (0 .. %ld)",
               L->path, t == SQLITE_INTEGER ? "index" : "whose index is not an integer", L->size - 1);
      st = RR_ERR_INPUT;
    }
  }
  sqlite3_finalize(s);
  return st;
}

/* Check the file's identity (application_id, user_version), the meta table,
 * the grid indices, and load the stored spec. */
static rr_Status check_library(rr_Library *L) {
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(L->db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                         -1, &s, NULL) != SQLITE_OK)
    return rr__db_fail(L, RR_ERR_INPUT, "not a rootless library");
  int have = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_int(s, 0) == 1;
  sqlite3_finalize(s);
  if (!have) {
    snprintf(L->err, sizeof L->err, "%s: not a rootless gait library (a SQLite database without its meta table)",
             L->path);
    return RR_ERR_INPUT;
  }
  long app = pragma_int(L, "PRAGMA application_id"), uv = pragma_int(L, "PRAGMA user_version");
  if (app != APPLICATION_ID) {
    snprintf(L->err, sizeof L->err,
             "%s: not a rootless gait library (its application_id is %ld, a library's is %d)", L->path,
             app, APPLICATION_ID);
    return RR_ERR_INPUT;
  }
  if (uv != RR_LIBRARY_SCHEMA_VERSION) {
    snprintf(L->err, sizeof L->err,
             "%s: library schema version %ld (PRAGMA user_version), this rootless reads version %d",
             L->path, uv, RR_LIBRARY_SCHEMA_VERSION);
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
  if (st == RR_OK) st = check_indices(L);
  free(format);
  free(version);
  free(kind);
  free(spec);
  free(hash);
  return st;
}

/* can the connection read the schema? the SQLite code of the first step */
static int probe(rr_Library *L) {
  sqlite3_stmt *s = NULL;
  int rc = sqlite3_prepare_v2(L->db, "SELECT count(*) FROM sqlite_master", -1, &s, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_step(s) == SQLITE_ROW ? SQLITE_OK : sqlite3_errcode(L->db);
  sqlite3_finalize(s);
  return rc;
}

/* "file:PATH?immutable=1" with the characters a URI gives a meaning escaped */
static char *immutable_uri(const char *path) {
  while (path[0] == '/' && path[1] == '/') path++; /* "file://" would name a host */
  char *u = malloc(3 * strlen(path) + 32), *at = u;
  if (!u) return NULL;
  at += sprintf(at, "file:");
  for (const unsigned char *c = (const unsigned char *)path; *c; c++)
    if (*c == '%' || *c == '?' || *c == '#') at += sprintf(at, "%%%02X", *c);
    else *at++ = (char)*c;
  sprintf(at, "?immutable=1");
  return u;
}

/* Open for reading. Read-write when allowed, so that closing removes the
 * WAL files (nothing is written); else read-only; else, when the WAL files
 * cannot be made (a read-only directory or medium, where no build can be
 * writing the database either), as an immutable file. */
static rr_Status open_read(rr_Library *L) {
  int rc = SQLITE_CANTOPEN;
  for (int how = 0; how < 3 && rc != SQLITE_OK; how++) {
    if (L->db) sqlite3_close(L->db);
    L->db = NULL;
    char *uri = how == 2 ? immutable_uri(L->path) : NULL;
    if (how == 2 && !uri) break;
    rc = sqlite3_open_v2(how == 2 ? uri : L->path, &L->db,
                         how == 0   ? SQLITE_OPEN_READWRITE
                         : how == 1 ? SQLITE_OPEN_READONLY
                                    : SQLITE_OPEN_READONLY | SQLITE_OPEN_URI,
                         NULL);
    free(uri);
    if (rc == SQLITE_OK) {
      sqlite3_busy_timeout(L->db, 10000);
      sqlite3_extended_result_codes(L->db, 1);
      rc = probe(L);
    }
    if ((rc & 0xff) == SQLITE_NOTADB) break; /* no way of opening it helps */
  }
  if (rc == SQLITE_OK) return RR_OK;
  snprintf(L->err, sizeof L->err, "%s: %s: %s", L->path,
           (rc & 0xff) == SQLITE_NOTADB ? "not a rootless gait library" : "cannot read it",
           L->db ? sqlite3_errmsg(L->db) : sqlite3_errstr(rc));
  return (rc & 0xff) == SQLITE_NOTADB ? RR_ERR_INPUT : RR_ERR_IO;
}

rr_Status rr_library_open(const char *path, rr_Library **out, char *err, int errlen) {
  *out = NULL;
  rr_Library *L = new_library(path, err, errlen);
  if (!L) return RR_ERR_MEMORY;
  rr_Status st = RR_OK;
  struct stat sb;
  FILE *f = NULL;
  if (stat(path, &sb) != 0 || !(f = fopen(path, "rb"))) {
    snprintf(L->err, sizeof L->err, "%s: cannot open: %s", path, strerror(errno));
    st = RR_ERR_IO;
  } else if (S_ISDIR(sb.st_mode)) {
    snprintf(L->err, sizeof L->err, "%s: it is a directory, not a library", path);
    st = RR_ERR_INPUT;
  }
  if (f) fclose(f);
  if (st == RR_OK) st = open_read(L);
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
  return rc == SQLITE_OK ? RR_OK : rr__db_fail(L, RR_ERR_IO, "cannot create the library");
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
    st = rr__db_fail(L, (sqlite3_errcode(L->db) & 0xff) == SQLITE_NOTADB ? RR_ERR_INPUT : RR_ERR_IO,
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
      st = rr__db_fail(L, RR_ERR_IO, "cannot use it as a library");
    if (st == RR_OK && exec(L, "BEGIN IMMEDIATE") != SQLITE_OK) st = rr__db_fail(L, RR_ERR_IO, "cannot lock");
    if (st == RR_OK) {
      st = is_empty(L, &empty);
      if (st == RR_OK && empty) st = create_schema(L, spec, yaml);
      if (st == RR_OK && exec(L, "COMMIT") != SQLITE_OK) st = rr__db_fail(L, RR_ERR_IO, "cannot commit");
      if (st != RR_OK) exec(L, "ROLLBACK");
    }
  }
  if (st == RR_OK) st = check_library(L);
  if (st == RR_OK) st = same_spec(L, spec);
  /* durable commits: the WAL is synced at every one (per connection) */
  if (st == RR_OK && (exec(L, "PRAGMA journal_mode = WAL") != SQLITE_OK ||
                      exec(L, "PRAGMA synchronous = FULL") != SQLITE_OK))
    st = rr__db_fail(L, RR_ERR_IO, "cannot set WAL and synchronous = FULL");
  free(yaml);
  if (st != RR_OK) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s", L->err);
    rr_library_close(L);
    return st;
  }
  *out = L;
  return RR_OK;
}

rr_Status rr_library_set_sync(rr_Library *L, int full) {
  return exec(L, full ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL") == SQLITE_OK
             ? RR_OK
             : rr__db_fail(L, RR_ERR_IO, "cannot set synchronous");
}

char *rr_library_meta(rr_Library *L, const char *key) { return meta_get(L, key); }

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
  if (rc != SQLITE_DONE) return rr__db_fail(L, RR_ERR_IO, "cannot record the run");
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
  return rc == SQLITE_DONE ? RR_OK : rr__db_fail(L, RR_ERR_IO, "cannot record the run");
}

rr_Status rr_library_write_spec(rr_Library *L, FILE *f) {
  char *spec = meta_get(L, "spec");
  if (!spec) return rr__db_fail(L, RR_ERR_IO, "cannot read the spec");
  errno = 0;
  fputs(spec, f);
  free(spec);
  if (!ferror(f)) return RR_OK;
  snprintf(L->err, sizeof L->err, "writing the spec failed: %s", strerror(errno ? errno : EIO));
  return RR_ERR_IO;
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
