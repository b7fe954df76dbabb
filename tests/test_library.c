/* test_library.c: gait libraries (src/library_grid.c, library_eval.c,
 * library_db.c): spec checks and grid numbering, the hashes, the database
 * (create, refuse another robot or spec, unique entries, round trip of every
 * field, validation of damaged files), nearest-entry queries against a
 * brute-force scan, and the motion measurement (a still gait, and the mirror
 * symmetry of the physics). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>
#include <sqlite3.h>

#include "rootless/library.h"
#include "test_util.h"

#define PI 3.14159265358979323846

/* ---- helpers ----------------------------------------------------------------------- */

static const char *ROBOT =
    "robot: {links: 4, length: 0.1, mass: 0.1, inertia: 0.001}\n"
    "friction: {model: viscous, ct: 0.1, cn: 1.0}\n"
    "drive: {type: prescribed}\n"
    "gait: {amplitude: 0.4, frequency: 3.0, phase_lag: 1.0, phase0: 0.5}\n"
    "initial: {head: [0.0, 0.0, 0.0]}\n"
    "simulation: {duration: 1.0, rtol: 1.0e-8, atol: 1.0e-10}\n";

static rr_Problem *parse(const char *extra, const char *const *set, int nset, rr_ProblemError *err) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s", ROBOT, extra);
  rr_Problem *p = NULL;
  rr_ProblemError e;
  rr_Status st = rr_problem_parse(text, strlen(text), "spec.yaml", set, nset, &p, err ? err : &e);
  if (st != RR_OK) return NULL;
  return p;
}

static rr_Problem *parse_ok(const char *extra, const char *const *set, int nset) {
  rr_ProblemError err;
  rr_Problem *p = parse(extra, set, nset, &err);
  if (!p) print_error("unexpected failure: %s\n", err.message);
  assert_non_null(p);
  return p;
}

static void parse_bad(const char *extra, const char *key, const char *what) {
  rr_ProblemError err;
  rr_Problem *p = parse(extra, NULL, 0, &err);
  if (p) print_error("accepted: %s\n", extra);
  assert_null(p);
  if (!strstr(err.key, key) || !strstr(err.message, what))
    print_error("message '%s' (key '%s'): want key %s, '%s'\n", err.message, err.key, key, what);
  assert_non_null(strstr(err.key, key));
  assert_non_null(strstr(err.message, what));
}

static const char *MOTION =
    "library:\n"
    "  kind: motion\n"
    "  cycles: 2\n"
    "  transient: 1\n"
    "  grid:\n"
    "    amplitude: {from: 0.2, to: 0.6, count: 3}\n"
    "    phase_lag: {from: -1.0, to: 1.0, step: 0.5}\n"
    "    offset: {from: 0.1}\n";

static const char *TARGETS =
    "target: {pose: [0.1, 0.0, free]}\n"
    "plan: {horizon: 1.0, segments: 1}\n"
    "library:\n"
    "  kind: targets\n"
    "  grid:\n"
    "    x: {from: -0.5, to: 0.5, count: 15}\n"
    "    y: {from: -0.3, to: 0.4, step: 0.05}\n"
    "    phi: {from: -3.0, to: 3.0, count: 8}\n";

static void temp_path(char *path, size_t n, const char *tag) {
  const char *dir = getenv("TMPDIR");
  snprintf(path, n, "%s/rr_library_%s_%ld.db", dir && *dir ? dir : "/tmp", tag, (long)getpid());
  char side[600];
  unlink(path);
  snprintf(side, sizeof side, "%s-wal", path);
  unlink(side);
  snprintf(side, sizeof side, "%s-shm", path);
  unlink(side);
}

static void remove_db(const char *path) {
  char side[600];
  unlink(path);
  snprintf(side, sizeof side, "%s-wal", path);
  unlink(side);
  snprintf(side, sizeof side, "%s-shm", path);
  unlink(side);
}

static void exec_sql(const char *path, const char *sql) {
  sqlite3 *db = NULL;
  assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
  char *msg = NULL;
  int rc = sqlite3_exec(db, sql, NULL, NULL, &msg);
  if (rc != SQLITE_OK) print_error("%s: %s\n", sql, msg ? msg : "?");
  sqlite3_free(msg);
  assert_int_equal(rc, SQLITE_OK);
  sqlite3_close(db);
}

/* ---- specs and grids ------------------------------------------------------------- */

static void test_grid(void **state) {
  (void)state;
  rr_Problem *p = parse_ok(MOTION, NULL, 0);
  assert_int_equal(p->library.kind, RR_LIBRARY_MOTION);
  assert_int_equal(rr_library_axis_count(p, RR_AXIS_AMPLITUDE), 3);
  assert_int_equal(rr_library_axis_count(p, RR_AXIS_FREQUENCY), 1); /* absent: the gait's */
  assert_int_equal(rr_library_axis_count(p, RR_AXIS_PHASE_LAG), 5);
  assert_int_equal(rr_library_axis_count(p, RR_AXIS_OFFSET), 1);
  assert_true(rr_library_axis_value(p, RR_AXIS_FREQUENCY, 0) == 3.0);
  assert_true(rr_library_axis_value(p, RR_AXIS_AMPLITUDE, 2) == 0.6);
  assert_true(fabs(rr_library_axis_value(p, RR_AXIS_PHASE_LAG, 3) - 0.5) < 1e-15);
  assert_int_equal(rr_library_size(p), 15);
  /* row-major, the last axis fastest */
  rr_GaitParams g;
  int at[RR_NAXES];
  assert_int_equal(rr_library_point(p, 7, &g, NULL, at), RR_OK);
  assert_int_equal(at[RR_AXIS_AMPLITUDE], 1);
  assert_int_equal(at[RR_AXIS_PHASE_LAG], 2);
  assert_true(fabs(g.amplitude - 0.4) < 1e-15 && fabs(g.phase_lag) < 1e-15);
  assert_true(g.frequency == 3.0 && g.offset == 0.1);
  assert_int_equal(rr_library_point(p, 15, &g, NULL, at), RR_ERR_INPUT);
  assert_int_equal(rr_library_point(p, -1, &g, NULL, at), RR_ERR_INPUT);
  /* every index decomposes to a distinct point */
  for (long i = 0; i < 15; i++) {
    assert_int_equal(rr_library_point(p, i, NULL, NULL, at), RR_OK);
    assert_int_equal(at[RR_AXIS_AMPLITUDE] * 5 + at[RR_AXIS_PHASE_LAG], i);
  }
  /* the library section is written, and reads back to the same */
  FILE *f = tmpfile();
  assert_int_equal(rr_problem_write_yaml(p, f), RR_OK);
  long n = ftell(f);
  char *text = calloc((size_t)n + 1, 1);
  rewind(f);
  assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  assert_non_null(strstr(text, "library:\n  kind: motion\n"));
  rr_Problem *q = NULL;
  rr_ProblemError err;
  assert_int_equal(rr_problem_parse(text, (size_t)n, "again", NULL, 0, &q, &err), RR_OK);
  assert_int_equal(rr_library_size(q), 15);
  assert_memory_equal(&p->library.axis[RR_AXIS_PHASE_LAG], &q->library.axis[RR_AXIS_PHASE_LAG],
                      sizeof(rr_LibraryAxis));
  free(text);
  rr_problem_free(q);
  rr_problem_free(p);

  /* a plain problem writes no library section */
  p = parse_ok("", NULL, 0);
  f = tmpfile();
  assert_int_equal(rr_problem_write_yaml(p, f), RR_OK);
  n = ftell(f);
  text = calloc((size_t)n + 1, 1);
  rewind(f);
  assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  assert_null(strstr(text, "library"));
  assert_int_equal(rr_library_size(p), 0);
  free(text);
  rr_problem_free(p);

  /* targets: free components stay free */
  p = parse_ok(TARGETS, NULL, 0);
  assert_int_equal(rr_library_size(p), 15 * 15 * 8);
  assert_int_equal(rr_library_axis_count(p, RR_AXIS_Y), 15);
  double t[3];
  assert_int_equal(rr_library_point(p, 8 * 15 + 8 + 7, NULL, t, at), RR_OK);
  assert_true(fabs(t[0] - (-0.5 + 1.0 / 14)) < 1e-15);
  assert_true(fabs(t[1] - (-0.25)) < 1e-15);
  assert_true(t[2] == 3.0);
  rr_problem_free(p);
  const char *set[] = {"library.grid.phi={from: free}"};
  p = parse_ok(TARGETS, set, 1);
  assert_int_equal(rr_library_size(p), 15 * 15);
  assert_int_equal(rr_library_point(p, 3, NULL, t, at), RR_OK);
  assert_true(isnan(t[2]));
  rr_problem_free(p);
}

static void test_bad_specs(void **state) {
  (void)state;
  parse_bad("library: {kind: motion, grid: {amplitude: {from: 0.1, to: 0.5}}}",
            "library.grid.amplitude.count", "needs count or step");
  parse_bad("library: {kind: motion, grid: {amplitude: {from: 0.1, to: 0.5, count: 3, step: 0.1}}}",
            "library.grid.amplitude.count", "not both");
  parse_bad("library: {kind: motion, grid: {amplitude: {from: 0.5, to: 0.1, step: 0.1}}}",
            "library.grid.amplitude.count", "must be >= from");
  parse_bad("library: {kind: motion, grid: {amplitude: {from: 0.1, to: 0.5, count: 1}}}",
            "library.grid.amplitude.count", "count 1");
  parse_bad("library: {kind: motion, grid: {amplitude: {from: free}}}", "library.grid.amplitude.from",
            "expected a number");
  parse_bad("library: {kind: motion, grid: {frequency: {from: -1, to: 1, count: 3}}}",
            "library.grid.frequency", "frequencies > 0");
  parse_bad("library: {kind: motion, grid: {x: {from: 0, to: 1, count: 2}}}", "library.grid.x",
            "over gait parameters");
  parse_bad("library: {kind: targets, grid: {amplitude: {from: 0, to: 1, count: 2}}}",
            "library.grid.amplitude", "over target poses");
  parse_bad("library: {kind: targets}", "library.grid", "at least one of x, y, phi");
  parse_bad("library: {kind: motion, grid: {amplitude: {form: 1}}}", "library.grid.amplitude.form",
            "did you mean 'from'");
  parse_bad("library: {kind: sideways}", "library.kind", "motion");
  parse_bad("library: {kind: motion, cycles: 0}", "library.cycles", "must be in [1, 1000]");
  parse_bad("library: {kind: motion, grid: {amplitude: {from: 0, to: 1, step: 1e-7}, "
            "offset: {from: 0, to: 1, step: 1e-3}}}",
            "library.grid.amplitude", "more than");
  parse_bad("target: {pose: [1, 0, 0]}\nplan: {mode: schedule, segments: 80}\n"
            "library: {kind: targets, grid: {x: {from: 0, to: 1, count: 2}}}",
            "plan.segments", "at most 64 nodes");
}

static void test_hashes(void **state) {
  (void)state;
  char a[17], b[17], ra[17], rb[17];
  rr_Problem *p = parse_ok(MOTION, NULL, 0);
  assert_int_equal(rr_library_spec_hash(p, a), RR_OK);
  assert_int_equal(rr_library_robot_hash(p, ra), RR_OK);
  assert_int_equal(strlen(a), 16);
  const char *names[] = {"name=other", "description=\"another text\"", "plan.threads=3"};
  rr_Problem *q = parse_ok(MOTION, names, 3);
  assert_int_equal(rr_library_spec_hash(q, b), RR_OK);
  assert_string_equal(a, b); /* nothing an entry depends on */
  rr_problem_free(q);
  const char *other_kind[] = {"plan.horizon=3", "target.pose=[1,1,1]", "expect=unreachable"};
  q = parse_ok(MOTION, other_kind, 3);
  assert_int_equal(rr_library_spec_hash(q, b), RR_OK);
  assert_string_equal(a, b); /* motion entries do not depend on plan or target settings */
  rr_problem_free(q);
  char t1[17], t2[17];
  rr_Problem *t = parse_ok(TARGETS, NULL, 0);
  const char *sim[] = {"simulation.rtol=1e-5", "library.cycles=7"};
  rr_Problem *u = parse_ok(TARGETS, sim, 2);
  rr_library_spec_hash(t, t1);
  rr_library_spec_hash(u, t2);
  assert_string_equal(t1, t2); /* nor targets entries on the simulation settings */
  rr_problem_free(u);
  const char *tol[] = {"plan.verify_rtol=1e-9"};
  u = parse_ok(TARGETS, tol, 1);
  rr_library_spec_hash(u, t2);
  assert_string_not_equal(t1, t2);
  rr_problem_free(u);
  rr_problem_free(t);
  const char *grid[] = {"library.grid.amplitude.count=4"};
  q = parse_ok(MOTION, grid, 1);
  rr_library_spec_hash(q, b);
  rr_library_robot_hash(q, rb);
  assert_string_not_equal(a, b);
  assert_string_equal(ra, rb);
  rr_problem_free(q);
  const char *robot[] = {"friction.cn=2.0"};
  q = parse_ok(MOTION, robot, 1);
  rr_library_spec_hash(q, b);
  rr_library_robot_hash(q, rb);
  assert_string_not_equal(a, b);
  assert_string_not_equal(ra, rb);
  rr_problem_free(q);
  rr_problem_free(p);
}

/* The hashes are derived from the schema's rows now, no longer from the
 * written text re-read: the values every database already stores must not
 * change (these are main's, before the change), or no old library opens. */
static void test_hash_values_kept(void **state) {
  (void)state;
  const char *dir = getenv("ROOTLESS_SOURCE_DIR");
  if (!dir || !*dir) skip();
  const struct {
    const char *file, *spec, *robot;
    const char *set[3];
  } pins[] = {
      {"problems/library/motion.yaml", "c2c5ad51871d8d37", "7100359854e5de9e", {NULL}},
      {"problems/library/targets.yaml", "6c20a9bb23f56c65", "7100359854e5de9e", {NULL}},
      {"problems/library/targets.yaml", "691753be668b767b", "7100359854e5de9e",
       {"plan.ipopt.max_iter=40", "plan.ipopt.mu_strategy=adaptive", "plan.ipopt.tol=1e-5"}},
      {"problems/bench/ahead-long-rod9.yaml", "fd428ad642f41280", "3c00a109e54d47b6", {NULL}},
  };
  for (size_t i = 0; i < sizeof pins / sizeof pins[0]; i++) {
    char path[1024], h[17], r[17];
    snprintf(path, sizeof path, "%s/%s", dir, pins[i].file);
    int n = 0;
    while (n < 3 && pins[i].set[n]) n++;
    rr_Problem *p = NULL;
    rr_ProblemError e;
    assert_int_equal(rr_problem_load(path, pins[i].set, n, &p, &e), RR_OK);
    assert_int_equal(rr_library_spec_hash(p, h), RR_OK);
    assert_int_equal(rr_library_robot_hash(p, r), RR_OK);
    assert_string_equal(h, pins[i].spec);
    assert_string_equal(r, pins[i].robot);
    rr_problem_free(p);
  }
}

/* ---- the database --------------------------------------------------------------------- */

/* a made-up entry of either kind, every field set */
static void fake_entry(const rr_Problem *p, long idx, unsigned *seed, rr_LibraryEntry *e) {
  memset(e, 0, sizeof *e);
  e->idx = idx;
  e->kind = p->library.kind;
  assert_int_equal(rr_library_point(p, idx, &e->gait, e->target, e->index), RR_OK);
  e->wall_time = tu_uniform(seed, 0, 1);
  snprintf(e->message, sizeof e->message, "entry, \"quoted\", %ld", idx);
  if (e->kind == RR_LIBRARY_MOTION) {
    rr_MotionResult *m = &e->motion;
    e->status = tu_uniform(seed, 0, 1) < 0.9 ? RR_MOTION_OK : RR_MOTION_FAILED;
    m->forward = tu_uniform(seed, -0.1, 0.1);
    m->lateral = tu_uniform(seed, -0.05, 0.05);
    m->turn = tu_uniform(seed, -0.5, 0.5);
    m->speed = tu_uniform(seed, 0, 0.1);
    m->distance = tu_uniform(seed, 0, 0.3);
    m->period = 2 * PI / e->gait.frequency;
    m->energy = tu_uniform(seed, 0, 1);
    m->drive_work = tu_uniform(seed, 0, 0.1);
    m->effort = tu_uniform(seed, 0, 2);
    m->cot = idx % 7 == 0 ? NAN : tu_uniform(seed, 0, 3);
    m->spread = tu_uniform(seed, 0, 1e-3);
    m->transient = 2 + (int)tu_uniform(seed, 0, 10);
    m->settled = idx % 3 != 0;
    return;
  }
  rr_TargetResult *r = &e->plan;
  e->status = (int)(tu_uniform(seed, 0, 4));
  for (int c = 0; c < 3; c++) r->reached[c] = e->target[c] + tu_uniform(seed, -1e-3, 1e-3);
  r->err_position = tu_uniform(seed, 0, 1e-3);
  r->err_heading = tu_uniform(seed, 0, 1e-2);
  r->objective = tu_uniform(seed, 0, 5);
  r->energy = tu_uniform(seed, 0, 1);
  r->cot = tu_uniform(seed, 0, 2);
  r->horizon = 1.0;
  r->nnodes = idx % 5 == 0 ? 3 : 1;
  for (int i = 0; i < r->nnodes; i++) {
    r->params[i] = (rr_GaitParams){tu_uniform(seed, 0, 1), tu_uniform(seed, 1, 5),
                                   tu_uniform(seed, -3, 3), tu_uniform(seed, -0.5, 0.5)};
    r->times[i] = r->nnodes > 1 ? i * 0.5 : 0.0;
    r->phases[i] = r->nnodes > 1 ? tu_uniform(seed, 0, 6) : 0.5;
  }
  r->phase0 = 0.5;
  e->gait = r->params[0];
  r->iterations = (int)idx;
  r->simulations = 2.5;
  snprintf(r->solver_status, sizeof r->solver_status, "Solve_Succeeded");
}

static void assert_same_real(double a, double b) {
  if (isnan(a) || isnan(b)) {
    assert_true(isnan(a) && isnan(b));
    return;
  }
  assert_memory_equal(&a, &b, sizeof a);
}

static void assert_same_entry(const rr_LibraryEntry *a, const rr_LibraryEntry *b) {
  assert_int_equal(a->idx, b->idx);
  assert_int_equal(a->status, b->status);
  assert_memory_equal(a->index, b->index, sizeof a->index);
  assert_same_real(a->wall_time, b->wall_time);
  assert_string_equal(a->message, b->message);
  if (a->kind == RR_LIBRARY_MOTION) {
    assert_memory_equal(&a->gait, &b->gait, sizeof a->gait);
    const rr_MotionResult *m = &a->motion, *n = &b->motion;
    int ok = a->status == RR_MOTION_OK;
    assert_same_real(ok ? m->forward : NAN, n->forward);
    assert_same_real(ok ? m->turn : NAN, n->turn);
    assert_same_real(ok ? m->cot : NAN, n->cot);
    assert_same_real(ok ? m->spread : NAN, n->spread);
    assert_same_real(m->period, n->period);
    assert_same_real(ok ? m->transient : NAN, n->transient);
    if (ok) assert_int_equal(m->settled, n->settled);
    return;
  }
  for (int c = 0; c < 3; c++) {
    assert_same_real(a->target[c], b->target[c]);
    assert_same_real(a->plan.reached[c], b->plan.reached[c]);
  }
  assert_same_real(a->plan.objective, b->plan.objective);
  assert_same_real(a->plan.energy, b->plan.energy);
  assert_int_equal(a->plan.nnodes, b->plan.nnodes);
  for (int i = 0; i < a->plan.nnodes; i++) {
    assert_memory_equal(&a->plan.params[i], &b->plan.params[i], sizeof(rr_GaitParams));
    assert_same_real(a->plan.times[i], b->plan.times[i]);
    assert_same_real(a->plan.phases[i], b->plan.phases[i]);
  }
  assert_int_equal(a->plan.iterations, b->plan.iterations);
  assert_string_equal(a->plan.solver_status, b->plan.solver_status);
}

static void test_database(void **state) {
  (void)state;
  char path[512], err[1200];
  temp_path(path, sizeof path, "db");
  rr_Problem *p = parse_ok(TARGETS, NULL, 0);
  rr_Library *lib = NULL;
  assert_int_equal(rr_library_create(path, p, &lib, err, (int)sizeof err), RR_OK);
  assert_int_equal(rr_library_kind(lib), RR_LIBRARY_TARGETS);
  long n = -1;
  assert_int_equal(rr_library_count(lib, &n, NULL), RR_OK);
  assert_int_equal(n, 0);
  unsigned seed = 7;
  rr_LibraryEntry e, back;
  long some[] = {0, 5, 17, 1799, 900};
  for (int i = 0; i < 5; i++) {
    fake_entry(p, some[i], &seed, &e);
    assert_int_equal(rr_library_put(lib, &e), RR_OK);
    assert_int_equal(rr_library_get(lib, some[i], &back), RR_OK);
    assert_same_entry(&e, &back);
  }
  /* an entry is stored once */
  fake_entry(p, 17, &seed, &e);
  assert_int_equal(rr_library_put(lib, &e), RR_ERR_INPUT);
  assert_non_null(strstr(rr_library_error(lib), "already stored"));
  e.idx = 1800;
  assert_int_equal(rr_library_put(lib, &e), RR_ERR_INPUT);
  assert_int_equal(rr_library_get(lib, 3, &back), RR_ERR_INPUT);
  unsigned char *done = malloc(1800);
  assert_int_equal(rr_library_done(lib, done), RR_OK);
  int count = 0;
  for (int i = 0; i < 1800; i++) count += done[i];
  assert_int_equal(count, 5);
  assert_true(done[0] && done[5] && done[17] && done[900] && done[1799] && !done[1]);
  free(done);
  rr_library_close(lib);

  /* the same spec (renamed) reopens; another robot or grid is refused by name */
  const char *rename[] = {"name=again"};
  rr_Problem *q = parse_ok(TARGETS, rename, 1);
  assert_int_equal(rr_library_create(path, q, &lib, err, (int)sizeof err), RR_OK);
  assert_int_equal(rr_library_count(lib, &n, NULL), RR_OK);
  assert_int_equal(n, 5);
  rr_library_close(lib);
  rr_problem_free(q);
  const char *robot[] = {"robot.links=5"};
  q = parse_ok(TARGETS, robot, 1);
  assert_int_equal(rr_library_create(path, q, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_null(lib);
  assert_non_null(strstr(err, "another robot"));
  assert_non_null(strstr(err, "robot.links: 4 in"));
  rr_problem_free(q);
  const char *grid[] = {"library.grid.x.count=16"};
  q = parse_ok(TARGETS, grid, 1);
  assert_int_equal(rr_library_create(path, q, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "another spec"));
  assert_non_null(strstr(err, "library.grid.x.count: 15 in"));
  rr_problem_free(q);
  rr_Problem *m = parse_ok(MOTION, NULL, 0);
  assert_int_equal(rr_library_create(path, m, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "another spec"));
  rr_problem_free(m);

  /* reading back: the stored spec and a valid file */
  assert_int_equal(rr_library_open(path, &lib, err, (int)sizeof err), RR_OK);
  assert_int_equal(rr_library_size(rr_library_spec(lib)), 1800);
  assert_int_equal(rr_library_same_robot(lib, p, err, (int)sizeof err), 1);
  rr_library_close(lib);
  assert_int_equal(rr_library_validate(path, err, (int)sizeof err), RR_OK);

  /* damage: a row off the grid, then a spec edited behind the hash */
  exec_sql(path, "UPDATE targets SET x = 7 WHERE idx = 5");
  assert_int_equal(rr_library_validate(path, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "entry 5"));
  exec_sql(path, "UPDATE targets SET schedule = '[[1, 2]]' WHERE idx = 5");
  assert_int_equal(rr_library_validate(path, err, (int)sizeof err), RR_ERR_INPUT);
  exec_sql(path, "UPDATE meta SET value = replace(value, 'links: 4', 'links: 5') WHERE key = 'spec'");
  assert_int_equal(rr_library_open(path, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "does not match its hash"));
  exec_sql(path, "UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  assert_int_equal(rr_library_open(path, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "schema version 1, this rootless reads version 2"));
  remove_db(path);

  /* not a library at all */
  assert_int_equal(rr_library_open(path, &lib, err, (int)sizeof err), RR_ERR_IO);
  FILE *f = fopen(path, "w");
  fputs("this is not a database, though it is long enough to have a header of sorts......\n", f);
  fclose(f);
  assert_int_equal(rr_library_open(path, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_int_equal(rr_library_create(path, p, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "not a database"));
  remove_db(path);
  exec_sql(path, "CREATE TABLE other(x)");
  assert_int_equal(rr_library_create(path, p, &lib, err, (int)sizeof err), RR_ERR_INPUT);
  assert_non_null(strstr(err, "not a rootless gait library"));
  remove_db(path);
  rr_problem_free(p);
}

/* Schedules are JSON (SQLite's JSON functions read them), a library written
 * by the hand-made writer before cJSON reads the same, and a file tampered
 * with behind rootless's back is refused with the reason. */
static void test_schedules_and_tampering(void **state) {
  (void)state;
  char path[512], err[1200], sql[2048];
  temp_path(path, sizeof path, "tamper");
  rr_Problem *p = parse_ok(TARGETS, NULL, 0);
  rr_Library *lib = NULL;
  assert_int_equal(rr_library_create(path, p, &lib, err, (int)sizeof err), RR_OK);
  unsigned seed = 11;
  rr_LibraryEntry e, back;
  fake_entry(p, 5, &seed, &e); /* 3 nodes */
  assert_int_equal(e.plan.nnodes, 3);
  assert_int_equal(rr_library_put(lib, &e), RR_OK);
  rr_library_close(lib);

  /* JSON that SQLite itself reads */
  sqlite3 *db = NULL;
  sqlite3_stmt *st = NULL;
  assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
  assert_int_equal(sqlite3_prepare_v2(db, "SELECT json_extract(schedule, '$[1][0]'), "
                                          "json_extract(schedule, '$[2][1]') FROM targets WHERE idx = 5",
                                      -1, &st, NULL), SQLITE_OK);
  assert_int_equal(sqlite3_step(st), SQLITE_ROW);
  assert_true(sqlite3_column_double(st, 0) == e.plan.times[1]);
  assert_true(sqlite3_column_double(st, 1) == e.plan.params[2].amplitude);
  sqlite3_finalize(st);
  sqlite3_close(db);

  /* the text the hand-made writer stored (before cJSON) reads back exactly */
  size_t at = (size_t)snprintf(sql, sizeof sql, "UPDATE targets SET schedule = '[");
  for (int i = 0; i < 3; i++) {
    const rr_GaitParams *g = &e.plan.params[i];
    at += (size_t)snprintf(sql + at, sizeof sql - at, "%s[%.17g, %.17g, %.17g, %.17g, %.17g, %.17g]",
                           i ? ", " : "", e.plan.times[i], g->amplitude, g->frequency, g->phase_lag,
                           g->offset, e.plan.phases[i]);
  }
  snprintf(sql + at, sizeof sql - at, "]' WHERE idx = 5");
  exec_sql(path, sql);
  assert_int_equal(rr_library_open(path, &lib, err, (int)sizeof err), RR_OK);
  assert_int_equal(rr_library_get(lib, 5, &back), RR_OK);
  assert_same_entry(&e, &back);
  rr_library_close(lib);

  /* tampered: identity, types, indices; each refused, saying why */
  static const struct {
    const char *damage, *undo, *why;
    int at_open;
  } cases[] = {
      {"PRAGMA user_version = 9", "PRAGMA user_version = 2", "schema version 9", 1},
      {"PRAGMA application_id = 1", "PRAGMA application_id = 1920101474", "application_id is 1", 1},
      {"UPDATE targets SET idx = 1800 WHERE idx = 5", "UPDATE targets SET idx = 5 WHERE idx = 1800",
       "outside the grid", 1},
      {"UPDATE targets SET objective = 'lots' WHERE idx = 5",
       "UPDATE targets SET objective = 1 WHERE idx = 5", "column objective holds text", 0},
      {"UPDATE targets SET nnodes = 2.5 WHERE idx = 5", "UPDATE targets SET nnodes = 3 WHERE idx = 5",
       "column nnodes holds a real", 0},
      {"UPDATE targets SET schedule = '[[1, 2, 3, 4, 5, 6]]' WHERE idx = 5", NULL, "schedule is not 3 nodes", 0},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    exec_sql(path, cases[i].damage);
    rr_Status got = rr_library_open(path, &lib, err, (int)sizeof err);
    if (!cases[i].at_open) {
      assert_int_equal(got, RR_OK);
      got = rr_library_get(lib, 5, &back);
      snprintf(err, sizeof err, "%s", rr_library_error(lib));
      rr_library_close(lib);
    }
    assert_int_equal(got, RR_ERR_INPUT);
    if (!strstr(err, cases[i].why)) print_error("%s: %s\n", cases[i].damage, err);
    assert_non_null(strstr(err, cases[i].why));
    assert_int_equal(rr_library_validate(path, err, (int)sizeof err), RR_ERR_INPUT);
    if (cases[i].undo) exec_sql(path, cases[i].undo);
  }
  remove_db(path);
  rr_problem_free(p);
}

/* ---- queries against a brute-force scan ------------------------------------------------------ */

static double wrap(double a) { return remainder(a, 2 * PI); }

static double brute_pose(const double q[3], const double t[3], double rho) {
  double s = 0;
  if (!isnan(q[0]) && !isnan(t[0])) s += (q[0] - t[0]) * (q[0] - t[0]);
  if (!isnan(q[1]) && !isnan(t[1])) s += (q[1] - t[1]) * (q[1] - t[1]);
  if (!isnan(q[2]) && !isnan(t[2])) s += pow(rho * wrap(q[2] - t[2]), 2);
  return sqrt(s);
}

typedef struct Ranked {
  double d;
  long idx;
} Ranked;

static int by_distance(const void *a, const void *b) {
  const Ranked *x = a, *y = b;
  if (x->d != y->d) return x->d < y->d ? -1 : 1;
  return (x->idx > y->idx) - (x->idx < y->idx);
}

static void test_query_targets(void **state) {
  (void)state;
  char path[512], err[1200];
  temp_path(path, sizeof path, "qt");
  rr_Problem *p = parse_ok(TARGETS, NULL, 0);
  rr_Library *lib = NULL;
  assert_int_equal(rr_library_create(path, p, &lib, err, (int)sizeof err), RR_OK);
  unsigned seed = 11;
  long size = rr_library_size(p), stored = 0;
  rr_LibraryEntry *all = malloc((size_t)size * sizeof *all);
  /* about two entries in three, the rest left out as a build would */
  for (long i = 0; i < size; i++) {
    if (tu_uniform(&seed, 0, 1) < 0.33) continue;
    fake_entry(p, i, &seed, &all[stored]);
    assert_int_equal(rr_library_put(lib, &all[stored]), RR_OK);
    stored++;
  }
  Ranked *br = malloc((size_t)stored * sizeof *br);
  rr_LibraryHit hits[17];
  for (int trial = 0; trial < 300; trial++) {
    double q[3] = {tu_uniform(&seed, -0.8, 0.8), tu_uniform(&seed, -0.6, 0.7), tu_uniform(&seed, -4, 4)};
    if (trial % 10 == 3) q[2] = NAN;
    if (trial % 10 == 7) q[0] = NAN;
    if (trial % 25 == 0) q[0] = -0.5, q[1] = 0.1; /* on grid points: ties */
    int k = trial % 3 == 0 ? 1 : trial % 3 == 1 ? 5 : 17, reached = trial % 2;
    double rho = trial % 4 == 0 ? 0.0 : tu_uniform(&seed, 0.01, 2);
    double rr = rho > 0 ? rho : rr_library_default_heading_scale(p);
    long nb = 0;
    for (long j = 0; j < stored; j++) {
      if (reached && all[j].status != RR_PLAN_REACHED) continue;
      br[nb].d = brute_pose(q, all[j].target, rr);
      br[nb++].idx = all[j].idx;
    }
    qsort(br, (size_t)nb, sizeof *br, by_distance);
    int n = -1;
    assert_int_equal(rr_library_nearest_target(lib, q, rho, reached, k, hits, &n), RR_OK);
    assert_int_equal(n, nb < k ? nb : k);
    for (int i = 0; i < n; i++) {
      if (fabs(hits[i].distance - br[i].d) > 1e-12 * (1 + br[i].d))
        print_error("trial %d: rank %d distance %.17g, brute force %.17g\n", trial, i, hits[i].distance, br[i].d);
      assert_true(fabs(hits[i].distance - br[i].d) <= 1e-12 * (1 + br[i].d));
      assert_int_equal(hits[i].entry.idx, br[i].idx); /* ties go to the lower index */
    }
  }
  free(br);
  free(all);
  rr_library_close(lib);
  remove_db(path);
  rr_problem_free(p);
}

static void test_query_motion(void **state) {
  (void)state;
  char path[512], err[1200];
  temp_path(path, sizeof path, "qm");
  const char *big[] = {"library.grid.amplitude.count=12", "library.grid.offset.to=0.5",
                       "library.grid.offset.count=20"};
  rr_Problem *p = parse_ok(MOTION, big, 3);
  rr_Library *lib = NULL;
  assert_int_equal(rr_library_create(path, p, &lib, err, (int)sizeof err), RR_OK);
  unsigned seed = 5;
  long size = rr_library_size(p);
  assert_int_equal(size, 12 * 5 * 20);
  rr_LibraryEntry *all = malloc((size_t)size * sizeof *all);
  for (long i = 0; i < size; i++) {
    fake_entry(p, i, &seed, &all[i]);
    assert_int_equal(rr_library_put(lib, &all[i]), RR_OK);
  }
  Ranked *br = malloc((size_t)size * sizeof *br);
  rr_LibraryHit hits[9];
  for (int trial = 0; trial < 300; trial++) {
    double q[3] = {tu_uniform(&seed, -0.15, 0.15), tu_uniform(&seed, -0.08, 0.08), tu_uniform(&seed, -0.8, 0.8)};
    int k = 1 + trial % 9;
    double rho = trial % 3 == 0 ? 0.0 : tu_uniform(&seed, 0.01, 3);
    double rr = rho > 0 ? rho : rr_library_default_heading_scale(p);
    long nb = 0;
    for (long j = 0; j < size; j++) {
      if (all[j].status != RR_MOTION_OK) continue;
      const rr_MotionResult *m = &all[j].motion;
      br[nb].d = sqrt(pow(q[0] - m->forward, 2) + pow(q[1] - m->lateral, 2) + pow(rr * (q[2] - m->turn), 2));
      br[nb++].idx = j;
    }
    qsort(br, (size_t)nb, sizeof *br, by_distance);
    int n = -1;
    assert_int_equal(rr_library_nearest_motion(lib, q, rho, k, hits, &n), RR_OK);
    assert_int_equal(n, k);
    for (int i = 0; i < n; i++) {
      assert_int_equal(hits[i].entry.idx, br[i].idx);
      assert_true(fabs(hits[i].distance - br[i].d) <= 1e-12 * (1 + br[i].d));
    }
  }
  /* a targets query of a motion library is refused */
  double q[3] = {0, 0, 0};
  int n;
  assert_int_equal(rr_library_nearest_target(lib, q, 0, 0, 1, hits, &n), RR_ERR_INPUT);
  free(br);
  free(all);
  rr_library_close(lib);
  remove_db(path);
  rr_problem_free(p);
}

/* ---- computing entries ------------------------------------------------------------------------- */

static void compute(const char *extra, const char *const *set, int nset, long idx, rr_LibraryEntry *e) {
  rr_Problem *p = parse_ok(extra, set, nset);
  char err[512];
  rr_LibraryWorker *w = rr_library_worker_create(p, err, (int)sizeof err);
  assert_non_null(w);
  assert_int_equal(rr_library_compute(w, idx, NULL, e, err, (int)sizeof err), RR_OK);
  rr_library_worker_destroy(w);
  rr_problem_free(p);
}

static void test_motion_entries(void **state) {
  (void)state;
  rr_LibraryEntry a, b;
  /* no amplitude, no offset: the body stays put */
  const char *still[] = {"library.grid.amplitude.from=0", "library.grid.amplitude.to=0",
                         "library.grid.amplitude.count=1", "library.grid.offset.from=0"};
  compute(MOTION, still, 4, 0, &a);
  assert_int_equal(a.status, RR_MOTION_OK);
  assert_true(fabs(a.motion.forward) < 1e-9 && fabs(a.motion.turn) < 1e-9);
  assert_true(a.motion.distance < 1e-9);
  assert_true(isnan(a.motion.cot) || a.motion.cot > 1e6);
  assert_true(fabs(a.motion.period - 2 * PI / 3.0) < 1e-15);

  /* a moving gait: finite results, positive work at least the net work */
  compute(MOTION, NULL, 0, 14, &a);
  assert_int_equal(a.status, RR_MOTION_OK);
  assert_true(a.motion.distance > 1e-3);
  assert_true(a.motion.energy >= a.motion.drive_work - 1e-9);
  assert_true(a.motion.energy > 0 && isfinite(a.motion.cot) && a.motion.cot > 0);
  assert_true(fabs(a.motion.speed * 2 * a.motion.period - a.motion.distance) < 1e-12);
  /* its mirror image: y -> -y turns theta_s into -theta_s, i.e. offset -gamma
   * and phase psi_0 + pi, so the whole motion mirrors: forward the same,
   * lateral and turn negated, the same energy */
  const char *mirror[] = {"library.grid.offset.from=-0.1", "gait.phase0=3.6415926535897931"};
  compute(MOTION, mirror, 2, 14, &b);
  assert_int_equal(b.status, RR_MOTION_OK);
  assert_true(fabs(a.motion.forward - b.motion.forward) < 1e-6);
  assert_true(fabs(a.motion.lateral + b.motion.lateral) < 1e-6);
  assert_true(fabs(a.motion.turn + b.motion.turn) < 1e-6);
  assert_true(fabs(a.motion.energy - b.motion.energy) < 1e-6 * (1 + a.motion.energy));
  assert_true(fabs(a.motion.turn) > 1e-3); /* the test would be empty without a turn */

  /* deterministic: the same entry twice is the same, bit for bit */
  compute(MOTION, NULL, 0, 14, &b);
  assert_memory_equal(&a.motion, &b.motion, sizeof a.motion);

  /* the transient: settled by default; a fixed count with settle 0; a flag
   * and a word when max_transient comes first */
  compute(MOTION, NULL, 0, 14, &a);
  assert_true(a.motion.settled && a.motion.transient > 1);
  assert_true(a.motion.spread < 1e-3);
  const char *fixed[] = {"library.settle=0"};
  compute(MOTION, fixed, 1, 14, &b);
  assert_true(b.motion.settled && b.motion.transient == 1.0);
  const char *impatient[] = {"library.settle=1e-14", "library.max_transient=3"};
  compute(MOTION, impatient, 2, 14, &b);
  assert_false(b.motion.settled);
  assert_true(b.motion.transient == 3.0);
  assert_non_null(strstr(b.message, "not settled"));
  parse_bad("library: {kind: motion, transient: 4, max_transient: 3}", "library.max_transient",
            "must be >= library.transient");

  /* a simulation that fails is an entry that says so */
  const char *tight[] = {"simulation.max_steps=3"};
  compute(MOTION, tight, 1, 3, &a);
  assert_int_equal(a.status, RR_MOTION_FAILED);
  assert_non_null(strstr(a.message, "simulation failed"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_grid),          cmocka_unit_test(test_bad_specs),
      cmocka_unit_test(test_hashes), cmocka_unit_test(test_hash_values_kept),        cmocka_unit_test(test_database),
      cmocka_unit_test(test_query_targets), cmocka_unit_test(test_query_motion),
      cmocka_unit_test(test_motion_entries), cmocka_unit_test(test_schedules_and_tampering),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
