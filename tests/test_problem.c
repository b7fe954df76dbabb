/* test_problem.c: the problem-file loader (src/problem_*.c): values and
 * defaults, broadcasting, every class of bad input with its position,
 * --set overrides, and the round trip through rr_problem_write_yaml. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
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

#include "problem_impl.h" /* the schema's rows */
#include "rootless/problem.h"

/* ---- helpers ----------------------------------------------------------------- */

/* Write text to a new temporary file; path receives its name. */
static void write_temp(const char *text, char *path, size_t size) {
  const char *dir = getenv("TMPDIR");
  snprintf(path, size, "%s/rr_problem_XXXXXX", dir && *dir ? dir : "/tmp");
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  assert_non_null(f);
  assert_int_equal(fputs(text, f) >= 0 || !*text, 1);
  assert_int_equal(fclose(f), 0);
}

/* Load text (written to a temporary file) with overrides; path (if not
 * NULL) receives the file name, which no longer exists on return. */
static rr_Status load_text(const char *text, const char *const *set, int nset, rr_Problem **p,
                           rr_ProblemError *err, char *path, size_t size) {
  char tmp[512];
  write_temp(text, tmp, sizeof tmp);
  rr_Status st = rr_problem_load(tmp, set, nset, p, err);
  unlink(tmp);
  if (path) snprintf(path, size, "%s", tmp);
  return st;
}

static rr_Problem *load_ok(const char *text, const char *const *set, int nset) {
  rr_Problem *p = NULL;
  rr_ProblemError err;
  rr_Status st = load_text(text, set, nset, &p, &err, NULL, 0);
  if (st != RR_OK) print_error("unexpected failure: %s\n", err.message);
  assert_int_equal(st, RR_OK);
  assert_non_null(p);
  assert_string_equal(err.message, "");
  return p;
}

static void assert_all(const double *a, int n, double v) {
  assert_non_null(a);
  for (int i = 0; i < n; i++) assert_true(a[i] == v);
}

static void assert_same_array(const double *a, const double *b, int n) {
  for (int i = 0; i < n; i++) assert_memory_equal(&a[i], &b[i], sizeof(double));
}

/* field by field: the structs have padding */
static void assert_same_friction(const rr_FrictionDef *a, const rr_FrictionDef *b) {
  assert_int_equal(a->model, b->model);
  const double x[] = {a->ct, a->cn, a->cr, a->mu_t, a->mu_n, a->eps, a->g};
  const double y[] = {b->ct, b->cn, b->cr, b->mu_t, b->mu_n, b->eps, b->g};
  assert_same_array(x, y, 7);
}

static void assert_same_sim(const rr_SimOptions *a, const rr_SimOptions *b) {
  const double x[] = {a->duration, a->output_step, a->rtol, a->atol, a->max_step};
  const double y[] = {b->duration, b->output_step, b->rtol, b->atol, b->max_step};
  assert_same_array(x, y, 5);
  assert_int_equal(a->method, b->method);
  assert_int_equal(a->linear_solver, b->linear_solver);
  assert_int_equal(a->max_steps, b->max_steps);
}

/* the source directory, or NULL (then the fixture tests are skipped) */
static const char *source_dir(void) {
  const char *d = getenv("ROOTLESS_SOURCE_DIR");
  return d && *d ? d : NULL;
}

/* Lines 1-13 of a valid problem; cases append from line 14. */
#define ROBOT "robot:\n  links: 3\n  length: 0.1\n  mass: 0.1\n  inertia: 0.1\n"
#define GAIT "gait:\n  amplitude: 0.5\n  frequency: 3.0\n  phase_lag: 2.0\n"
#define INITIAL "initial:\n  head: [1.0, 0.5, 0.0]\n"
#define SIM "simulation:\n  duration: 1.0\n"
#define VALID ROBOT GAIT INITIAL SIM

/* Every key with a value that is not its default. */
static const char FULL[] =
    "# every key, none at its default\n"                                    /* 1 */
    "name: full test\n"                                                     /* 2 */
    "description: \"all keys: \\\"quoted\\\" and a\\nnewline\"\n"           /* 3 */
    "robot:\n"                                                              /* 4 */
    "  links: 4\n"                                                          /* 5 */
    "  length: [0.1, 0.2, 0.3, 0.4]\n"                                      /* 6 */
    "  mass: [1.0, 2.0, 3.0, 4.0]\n"                                        /* 7 */
    "  inertia: 0.05\n"                                                     /* 8 */
    "nominal:\n"                                                            /* 9 */
    "  type: RPR\n"                                                         /* 10 */
    "  base: [-0.5, 0.25]\n"                                                /* 11 */
    "  singular_distance: 2.5e-5\n"                                         /* 12 */
    "friction:\n"                                                           /* 13 */
    "  model: coulomb\n"                                                    /* 14 */
    "  ct: 0.3\n"                                                           /* 15 */
    "  cn: 3.5\n"                                                           /* 16 */
    "  cr: 0.02\n"                                                          /* 17 */
    "  mu_t: 0.15\n"                                                        /* 18 */
    "  mu_n: 0.9\n"                                                         /* 19 */
    "  eps: 2.0e-3\n"                                                       /* 20 */
    "  g: 1.62\n"                                                           /* 21 */
    "drive:\n"                                                              /* 22 */
    "  type: prescribed\n"                                                  /* 23 */
    "  stiffness: [100, 200, 300]\n"                                        /* 24 */
    "  damping: 0.5\n"                                                      /* 25 */
    "gait:\n"                                                               /* 26 */
    "  amplitude: 0.7\n"                                                    /* 27 */
    "  frequency: -1.25\n"                                                  /* 28 */
    "  phase_lag: 0.333\n"                                                  /* 29 */
    "  offset: -0.1\n"                                                      /* 30 */
    "  phase0: 0.125\n"                                                     /* 31 */
    "initial:\n"                                                            /* 32 */
    "  head: [2.0, -3.0, 1.5]\n"                                            /* 33 */
    "  nominal_rates: momentum-free\n"                                      /* 34 */
    "simulation:\n"                                                         /* 35 */
    "  duration: 4.5\n"                                                     /* 36 */
    "  output_step: 0.05\n"                                                 /* 37 */
    "  rtol: 1.0e-6\n"                                                      /* 38 */
    "  atol: 1.0e-9\n"                                                      /* 39 */
    "  method: adams\n"                                                     /* 40 */
    "  linear_solver: dense\n"                                              /* 41 */
    "  max_steps: 5000\n"                                                   /* 42 */
    "  max_step: 0.001\n";                                                  /* 43 */

/* ---- values ------------------------------------------------------------------ */

static void test_full_values(void **state) {
  (void)state;
  rr_Problem *p = load_ok(FULL, NULL, 0);
  assert_string_equal(p->name, "full test");
  assert_string_equal(p->description, "all keys: \"quoted\" and a\nnewline");
  assert_non_null(strstr(p->source, "rr_problem_"));
  assert_int_equal(p->links, 4);
  for (int i = 0; i < 4; i++) {
    assert_true(p->length[i] == 0.1 * (i + 1) || fabs(p->length[i] - 0.1 * (i + 1)) < 1e-15);
    assert_true(p->mass[i] == (double)(i + 1));
    assert_true(p->inertia[i] == 0.05);
  }
  assert_true(p->length[2] == 0.3);
  assert_int_equal(p->model.nominal, RR_NOMINAL_RPR);
  assert_true(p->model.base[0] == -0.5 && p->model.base[1] == 0.25);
  assert_true(p->model.singular_distance == 2.5e-5);
  const rr_FrictionDef *f = &p->model.friction;
  assert_int_equal(f->model, RR_FRICTION_COULOMB);
  assert_true(f->ct == 0.3 && f->cn == 3.5 && f->cr == 0.02);
  assert_true(f->mu_t == 0.15 && f->mu_n == 0.9 && f->eps == 2.0e-3 && f->g == 1.62);
  assert_int_equal(p->model.drive, RR_DRIVE_PRESCRIBED);
  assert_true(p->stiffness[0] == 100 && p->stiffness[1] == 200 && p->stiffness[2] == 300);
  assert_all(p->damping, 3, 0.5);
  assert_true(p->gait.amplitude == 0.7 && p->gait.frequency == -1.25);
  assert_true(p->gait.phase_lag == 0.333 && p->gait.offset == -0.1 && p->phase0 == 0.125);
  assert_true(p->head[0] == 2.0 && p->head[1] == -3.0 && p->head[2] == 1.5);
  assert_int_equal(p->nominal_rates, RR_RATES_MOMENTUM_FREE);
  assert_true(p->sim.duration == 4.5 && p->sim.output_step == 0.05);
  assert_true(p->sim.rtol == 1.0e-6 && p->sim.atol == 1.0e-9);
  assert_int_equal(p->sim.method, RR_METHOD_ADAMS);
  assert_int_equal(p->sim.linear_solver, RR_LINSOL_DENSE);
  assert_int_equal(p->sim.max_steps, 5000);
  assert_true(p->sim.max_step == 0.001);
  /* the model definition points into the problem's arrays */
  assert_int_equal(p->model.nlinks, 4);
  assert_ptr_equal(p->model.length, p->length);
  assert_ptr_equal(p->model.mass, p->mass);
  assert_ptr_equal(p->model.inertia, p->inertia);
  assert_ptr_equal(p->model.stiffness, p->stiffness);
  assert_ptr_equal(p->model.damping, p->damping);
  rr_Model *m = rr_model_create(&p->model, NULL, 0);
  assert_non_null(m);
  assert_int_equal(rr_model_nlinks(m), 4);
  rr_model_destroy(m);
  rr_problem_free(p);
}

static void test_defaults(void **state) {
  (void)state;
  rr_Problem *p = load_ok(VALID, NULL, 0);
  rr_ModelDef d = rr_default_model_def();
  rr_FrictionDef fd = rr_default_friction_def();
  rr_GaitParams gp = rr_default_gait_params();
  rr_SimOptions so = rr_default_sim_options();
  assert_string_equal(p->name, "");
  assert_string_equal(p->description, "");
  assert_int_equal(p->links, 3);
  assert_all(p->length, 3, 0.1);
  assert_int_equal(p->model.nominal, RR_NOMINAL_PPR); /* not the model default RPR */
  assert_true(p->model.base[0] == d.base[0] && p->model.base[1] == d.base[1]);
  assert_true(p->model.singular_distance == d.singular_distance);
  assert_same_friction(&p->model.friction, &fd);
  assert_true(p->model.friction.cr == -1.0);
  assert_int_equal(p->model.drive, d.drive);
  assert_all(p->stiffness, 2, d.stiffness[0]);
  assert_all(p->damping, 2, d.damping[0]);
  assert_true(p->gait.offset == gp.offset);
  assert_true(p->phase0 == rr_default_gait_phase0());
  assert_int_equal(p->nominal_rates, RR_RATES_ZERO);
  assert_true(p->sim.duration == 1.0); /* given */
  so.duration = 1.0;
  assert_same_sim(&p->sim, &so);
  rr_problem_free(p);
}

static void test_broadcast(void **state) {
  (void)state;
  rr_Problem *p = load_ok("robot: {links: 7, length: 0.25, mass: 2, inertia: 1e-3}\n"
                          "drive: {stiffness: 50.5, damping: 0.75}\n" GAIT INITIAL SIM,
                          NULL, 0);
  assert_int_equal(p->links, 7);
  assert_all(p->length, 7, 0.25);
  assert_all(p->mass, 7, 2.0);
  assert_all(p->inertia, 7, 1e-3);
  assert_all(p->stiffness, 6, 50.5);
  assert_all(p->damping, 6, 0.75);
  rr_problem_free(p);
}

static void test_lists_of_n(void **state) {
  (void)state;
  rr_Problem *p = load_ok("robot:\n  links: 3\n  length: [0.1, 0.2, 0.3]\n"
                          "  mass:\n    - 1\n    - 2\n    - 3\n  inertia: [4, 5, 6]\n"
                          "drive: {stiffness: [7, 8], damping: [0, 9]}\n" GAIT INITIAL SIM,
                          NULL, 0);
  assert_true(p->length[0] == 0.1 && p->length[1] == 0.2 && p->length[2] == 0.3);
  assert_true(p->mass[0] == 1 && p->mass[1] == 2 && p->mass[2] == 3);
  assert_true(p->inertia[0] == 4 && p->inertia[1] == 5 && p->inertia[2] == 6);
  assert_true(p->stiffness[0] == 7 && p->stiffness[1] == 8);
  assert_true(p->damping[0] == 0 && p->damping[1] == 9);
  rr_problem_free(p);
}

static void test_anchors_and_cr_auto(void **state) {
  (void)state;
  rr_Problem *p = load_ok("robot: {links: &n 3, length: &l 0.5, mass: *l, inertia: 0.1}\n"
                          "friction: {cr: auto, cn: 2.0}\n" GAIT INITIAL
                          "simulation: {duration: 1.0, max_steps: *n}\n",
                          NULL, 0);
  assert_all(p->mass, 3, 0.5);
  assert_int_equal(p->sim.max_steps, 3);
  assert_true(p->model.friction.cr == -1.0);
  assert_true(p->model.friction.cn == 2.0);
  rr_problem_free(p);
}

static void test_problem_gait(void **state) {
  (void)state;
  rr_Problem *p = load_ok(FULL, NULL, 0);
  rr_Gait g;
  assert_int_equal(rr_problem_gait(p, &g), RR_OK);
  assert_int_equal(g.nnodes, 1);
  assert_ptr_equal(g.params, &p->gait);
  assert_true(g.phase0 == 0.125);
  assert_null(g.node_phase);
  assert_int_equal(rr_gait_check(&g, NULL, 0), RR_OK);
  assert_int_equal(rr_problem_gait(NULL, &g), RR_ERR_INPUT);
  assert_int_equal(rr_problem_gait(p, NULL), RR_ERR_INPUT);
  rr_problem_free(p);
}

static void test_fixtures(void **state) {
  (void)state;
  const char *dir = source_dir();
  if (!dir) skip();
  char path[1024];
  rr_Problem *p = NULL;
  rr_ProblemError err;
  snprintf(path, sizeof path, "%s/tests/data/problems/paper-8r.yaml", dir);
  assert_int_equal(rr_problem_load(path, NULL, 0, &p, &err), RR_OK);
  assert_string_equal(p->name, "paper-8r");
  assert_string_equal(p->source, path);
  assert_int_equal(p->links, 9);
  assert_int_equal(p->model.nominal, RR_NOMINAL_RPR);
  assert_all(p->stiffness, 8, 1.0e4);
  assert_true(p->gait.amplitude == 0.5236 && p->phase0 == 1.0472);
  assert_true(p->head[0] == 1.0 && p->head[1] == 0.5);
  assert_int_equal(p->sim.max_steps, 100000);
  rr_problem_free(p);
  snprintf(path, sizeof path, "%s/tests/data/problems/minimal.yaml", dir);
  assert_int_equal(rr_problem_load(path, NULL, 0, &p, &err), RR_OK);
  assert_int_equal(p->links, 4);
  assert_int_equal(p->model.nominal, RR_NOMINAL_PPR);
  assert_all(p->stiffness, 3, rr_default_model_def().stiffness[0]);
  rr_problem_free(p);
}

/* ---- bad input --------------------------------------------------------------- */

typedef struct BadCase {
  const char *name;
  const char *yaml;
  const char *set[3]; /* overrides, NULL-terminated */
  rr_Status status;
  int line, column;   /* expected position; line 0: an override (or no position) */
  const char *key;    /* expected err.key */
  const char *has[3]; /* substrings the message must contain */
} BadCase;

#define SET(...) {__VA_ARGS__}
#define HAS(...) {__VA_ARGS__}

static BadCase BAD[] = {
    /* YAML itself */
    {"syntax_unclosed_flow", ROBOT "gait: {amplitude: 0.5, frequency: 3\n", SET(NULL), RR_ERR_INPUT,
     7, 1, "", HAS("YAML syntax error", "flow")},
    {"syntax_bad_indent", "robot:\n  links: 3\n length: 0.1\n", SET(NULL), RR_ERR_INPUT, 3, 0, "",
     HAS("YAML syntax error")},
    {"syntax_tab_or_colon", "robot: [1, 2]]\n", SET(NULL), RR_ERR_INPUT, 1, 0, "",
     HAS("YAML syntax error")},
    {"unknown_alias", VALID "friction: {ct: *nowhere}\n", SET(NULL), RR_ERR_INPUT, 14, 0, "",
     HAS("YAML syntax error", "alias")},
    {"empty_file", "", SET(NULL), RR_ERR_INPUT, 1, 1, "", HAS("empty problem file")},
    {"comments_only", "# nothing here\n\n", SET(NULL), RR_ERR_INPUT, 1, 1, "",
     HAS("empty problem file")},
    {"root_is_list", "- robot\n- gait\n", SET(NULL), RR_ERR_INPUT, 1, 1, "",
     HAS("must be a mapping", "got a list")},
    {"root_is_scalar", "hello\n", SET(NULL), RR_ERR_INPUT, 1, 1, "",
     HAS("must be a mapping", "'hello'")},
    {"two_documents", VALID "---\nrobot: {links: 3}\n", SET(NULL), RR_ERR_INPUT, 15, 0, "",
     HAS("one YAML document")},
    /* keys */
    {"unknown_key_suggest", "robot:\n  links: 3\n  lenght: 0.1\n", SET(NULL), RR_ERR_INPUT, 3,
     3, "robot.lenght", HAS("unknown key 'lenght'", "did you mean 'length'?")},
    {"unknown_section_suggest", VALID "simulaton:\n  rtol: 1e-6\n", SET(NULL), RR_ERR_INPUT, 14, 1,
     "simulaton", HAS("did you mean 'simulation'?")},
    {"unknown_key_list", VALID "friction:\n  wetness: 3\n", SET(NULL), RR_ERR_INPUT, 15, 3,
     "friction.wetness", HAS("unknown key 'wetness'", "expected one of: model, ct, cn, cr")},
    {"unknown_deep_transposition", VALID "drive:\n  stiffnes: 3\n", SET(NULL), RR_ERR_INPUT, 15,
     3, "drive.stiffnes", HAS("did you mean 'stiffness'?")},
    {"dotted_key_in_file", VALID "robot.links: 4\n", SET(NULL), RR_ERR_INPUT, 14, 1, "robot.links",
     HAS("unknown key 'robot.links'")},
    {"key_not_a_name", VALID "[a, b]: 1\n", SET(NULL), RR_ERR_INPUT, 14, 1, "",
     HAS("keys must be names", "a list")},
    {"duplicate_key", "robot:\n  links: 3\n  length: 0.1\n  links: 4\n", SET(NULL), RR_ERR_INPUT,
     4, 3, "robot.links", HAS("duplicate key", "line 2")},
    {"duplicate_section", VALID "gait:\n  offset: 0.1\n", SET(NULL), RR_ERR_INPUT, 14, 1, "gait",
     HAS("duplicate key", "line 6")},
    {"missing_links", "robot:\n  length: 0.1\n  mass: 0.1\n  inertia: 0.1\n" GAIT INITIAL SIM,
     SET(NULL), RR_ERR_INPUT, 2, 3, "robot.links", HAS("required key is missing")},
    {"missing_head", ROBOT GAIT "initial:\n  nominal_rates: zero\n" SIM, SET(NULL), RR_ERR_INPUT,
     11, 3, "initial.head", HAS("required key is missing")},
    {"missing_section", ROBOT GAIT INITIAL, SET(NULL), RR_ERR_INPUT, 1, 1, "simulation.duration",
     HAS("required key is missing")},
    {"missing_in_empty_section", ROBOT "gait:\n" INITIAL SIM, SET(NULL), RR_ERR_INPUT, 6, 1,
     "gait.amplitude", HAS("required key is missing")},
    /* types */
    {"section_is_scalar", VALID "friction: 5\n", SET(NULL), RR_ERR_INPUT, 14, 11, "friction",
     HAS("expected a mapping", "got 5")},
    {"section_is_list", VALID "nominal: [RPR]\n", SET(NULL), RR_ERR_INPUT, 14, 10, "nominal",
     HAS("expected a mapping", "got a list")},
    {"string_for_number", VALID "friction:\n  ct: fast\n", SET(NULL), RR_ERR_INPUT, 15, 7,
     "friction.ct", HAS("expected a number", "'fast'")},
    {"quoted_number", VALID "friction:\n  ct: \"0.1\"\n", SET(NULL), RR_ERR_INPUT, 15, 7,
     "friction.ct", HAS("expected a number", "the string \"0.1\"")},
    {"list_for_scalar", VALID "friction:\n  eps: [1, 2]\n", SET(NULL), RR_ERR_INPUT, 15, 8,
     "friction.eps", HAS("expected a number", "got a list")},
    {"mapping_for_scalar", ROBOT "gait:\n  amplitude: {a: 1}\n  frequency: 3\n  phase_lag: 2\n"
     INITIAL SIM, SET(NULL), RR_ERR_INPUT, 7, 14, "gait.amplitude", HAS("got a mapping")},
    {"null_value", VALID "friction:\n  cn:\n", SET(NULL), RR_ERR_INPUT, 15, 3, "friction.cn",
     HAS("expected a number, got null")},
    {"tilde_value", VALID "friction:\n  cn: ~\n", SET(NULL), RR_ERR_INPUT, 15, 7, "friction.cn",
     HAS("got null")},
    {"cr_bad_word", VALID "friction:\n  cr: manual\n", SET(NULL), RR_ERR_INPUT, 15, 7,
     "friction.cr", HAS("expected a number or 'auto'", "'manual'")},
    {"string_for_string_list", VALID "name: [a, b]\n", SET(NULL), RR_ERR_INPUT, 14, 7, "name",
     HAS("expected a string", "a list")},
    {"list_for_list_scalar", ROBOT GAIT "initial:\n  head: 1.0\n" SIM, SET(NULL), RR_ERR_INPUT, 11,
     9, "initial.head", HAS("expected a list of 3 values", "got 1.0")},
    {"links_fraction", "robot:\n  links: 2.5\n", SET(NULL), RR_ERR_INPUT, 2, 10, "robot.links",
     HAS("expected an integer", "2.5")},
    {"links_exponent", "robot:\n  links: 1e1\n", SET(NULL), RR_ERR_INPUT, 2, 10, "robot.links",
     HAS("expected an integer")},
    {"links_quoted", "robot:\n  links: '3'\n", SET(NULL), RR_ERR_INPUT, 2, 10, "robot.links",
     HAS("expected an integer", "the string \"3\"")},
    {"links_overflow", "robot:\n  links: 123456789012345678901234\n", SET(NULL), RR_ERR_INPUT, 2,
     10, "robot.links", HAS("out of range")},
    {"max_steps_fraction", ROBOT GAIT INITIAL SIM "  max_steps: 10.5\n", SET(NULL), RR_ERR_INPUT,
     14, 14, "simulation.max_steps", HAS("expected an integer", "10.5")},
    /* non-finite */
    {"nan", ROBOT "gait:\n  amplitude: .nan\n  frequency: 3\n  phase_lag: 2\n" INITIAL SIM,
     SET(NULL), RR_ERR_INPUT, 7, 14, "gait.amplitude", HAS("not a finite number", ".nan")},
    {"inf", ROBOT GAIT "initial:\n  head: [0, .inf, 0]\n" SIM, SET(NULL), RR_ERR_INPUT, 11, 13,
     "initial.head[1]", HAS("not a finite number", ".inf")},
    /* finite but absurd: d2 = |head - base| overflowed to inf in every CSV row */
    {"head_far", ROBOT GAIT "initial:\n  head: [0, 1e300, 0]\n" SIM, SET(NULL), RR_ERR_INPUT, 11,
     13, "initial.head[1]", HAS("must be in [-1000000, 1000000]", "got 1e300")},
    {"base_far", VALID "nominal:\n  base: [-2e6, 0]\n", SET(NULL), RR_ERR_INPUT, 15, 10,
     "nominal.base[0]", HAS("must be in [-1000000, 1000000]", "got -2e6")},
    {"minus_inf", ROBOT "gait:\n  amplitude: 1\n  frequency: -.Inf\n  phase_lag: 2\n" INITIAL SIM,
     SET(NULL), RR_ERR_INPUT, 8, 14, "gait.frequency", HAS("not a finite number")},
    {"overflow", ROBOT GAIT INITIAL "simulation:\n  duration: 1e999\n", SET(NULL), RR_ERR_INPUT,
     13, 13, "simulation.duration", HAS("not a finite number", "out of range of a double")},
    /* ranges */
    {"links_too_few", "robot:\n  links: 1\n", SET(NULL), RR_ERR_INPUT, 2, 10, "robot.links",
     HAS("must be in [2, 1000]", "got 1")},
    {"links_too_many", "robot:\n  links: 1001\n", SET(NULL), RR_ERR_INPUT, 2, 10, "robot.links",
     HAS("must be in [2, 1000]", "got 1001")},
    {"length_zero", "robot:\n  links: 3\n  length: 0\n", SET(NULL), RR_ERR_INPUT, 3, 11,
     "robot.length", HAS("must be > 0", "got 0")},
    {"mass_negative_entry", "robot:\n  links: 3\n  length: 0.1\n  mass: [1, -1, 1]\n", SET(NULL),
     RR_ERR_INPUT, 4, 13, "robot.mass[1]", HAS("must be > 0", "got -1")},
    {"inertia_zero_entry", "robot:\n  links: 2\n  length: 0.1\n  mass: 1\n  inertia:\n    - 1\n"
     "    - 0.0\n", SET(NULL), RR_ERR_INPUT, 7, 7, "robot.inertia[1]", HAS("must be > 0")},
    {"friction_negative", VALID "friction:\n  mu_n: -0.5\n", SET(NULL), RR_ERR_INPUT, 15, 9,
     "friction.mu_n", HAS("must be >= 0", "-0.5")},
    {"cr_negative", VALID "friction:\n  cr: -1\n", SET(NULL), RR_ERR_INPUT, 15, 7, "friction.cr",
     HAS("must be >= 0")},
    {"eps_zero", VALID "friction:\n  eps: 0\n", SET(NULL), RR_ERR_INPUT, 15, 8, "friction.eps",
     HAS("must be > 0")},
    {"stiffness_negative", VALID "drive:\n  stiffness: [1, -2]\n", SET(NULL), RR_ERR_INPUT, 15,
     18, "drive.stiffness[1]", HAS("must be >= 0", "-2")},
    {"damping_negative", VALID "drive:\n  damping: -1\n", SET(NULL), RR_ERR_INPUT, 15, 12,
     "drive.damping", HAS("must be >= 0")},
    {"singular_distance_zero", VALID "nominal:\n  singular_distance: 0\n", SET(NULL), RR_ERR_INPUT,
     15, 22, "nominal.singular_distance", HAS("must be > 0")},
    {"rtol_zero", ROBOT GAIT INITIAL SIM "  rtol: 0\n", SET(NULL), RR_ERR_INPUT, 14, 9,
     "simulation.rtol", HAS("must be in [1e-15, 0.01]", "got 0")},
    {"rtol_one", ROBOT GAIT INITIAL SIM "  rtol: 1\n", SET(NULL), RR_ERR_INPUT, 14, 9,
     "simulation.rtol", HAS("must be in [1e-15, 0.01]")},
    {"rtol_tiny", ROBOT GAIT INITIAL SIM "  rtol: 1e-16\n", SET(NULL), RR_ERR_INPUT, 14, 9,
     "simulation.rtol", HAS("[1e-15, 0.01]", "1e-16")},
    {"atol_zero", ROBOT GAIT INITIAL SIM "  atol: 0.0\n", SET(NULL), RR_ERR_INPUT, 14, 9,
     "simulation.atol", HAS("must be in [1e-16, 0.001]")},
    {"rtol_above_ceiling", ROBOT GAIT INITIAL SIM "  rtol: 0.05\n", SET(NULL), RR_ERR_INPUT, 14, 9,
     "simulation.rtol", HAS("must be in [1e-15, 0.01]", "got 0.05")},
    {"atol_above_ceiling", ROBOT GAIT INITIAL SIM "  atol: 1e300\n", SET(NULL), RR_ERR_INPUT, 14, 9,
     "simulation.atol", HAS("must be in [1e-16, 0.001]", "got 1e300")},
    {"verify_atol_above_ceiling", VALID "plan:\n  verify_atol: 0.01\n", SET(NULL), RR_ERR_INPUT,
     15, 16, "plan.verify_atol", HAS("must be in [1e-16, 0.001]")},
    /* too many output steps: at the key to blame (it had no line, and a huge
     * duration blamed output_step with "inf output steps") */
    {"output_steps_fine", ROBOT GAIT INITIAL SIM "  output_step: 1e-9\n", SET(NULL), RR_ERR_INPUT,
     14, 16, "simulation.output_step", HAS("1e+09 output steps", "more than 1e+07")},
    {"output_steps_long", ROBOT GAIT INITIAL "simulation:\n  duration: 1e308\n", SET(NULL),
     RR_ERR_INPUT, 13, 13, "simulation.duration", HAS("more than 1e+07 output steps", "at most 1e+05 s")},
    {"duration_zero", ROBOT GAIT INITIAL "simulation:\n  duration: 0\n", SET(NULL), RR_ERR_INPUT,
     13, 13, "simulation.duration", HAS("must be > 0")},
    {"duration_negative", ROBOT GAIT INITIAL "simulation:\n  duration: -2\n", SET(NULL),
     RR_ERR_INPUT, 13, 13, "simulation.duration", HAS("must be > 0", "-2")},
    {"output_step_zero", ROBOT GAIT INITIAL SIM "  output_step: 0\n", SET(NULL), RR_ERR_INPUT, 14,
     16, "simulation.output_step", HAS("must be > 0")},
    {"output_step_above_duration", ROBOT GAIT INITIAL SIM "  output_step: 2\n", SET(NULL),
     RR_ERR_INPUT, 14, 16, "simulation.output_step", HAS("simulation.duration", "got 2")},
    {"default_output_step_above_duration", ROBOT GAIT INITIAL "simulation:\n  duration: 0.001\n",
     SET(NULL), RR_ERR_INPUT, 13, 3, "simulation.output_step", HAS("(the default)")},
    {"max_steps_zero", ROBOT GAIT INITIAL SIM "  max_steps: 0\n", SET(NULL), RR_ERR_INPUT, 14, 14,
     "simulation.max_steps", HAS("must be >= 1")},
    {"max_step_negative", ROBOT GAIT INITIAL SIM "  max_step: -0.1\n", SET(NULL), RR_ERR_INPUT, 14,
     13, "simulation.max_step", HAS("must be >= 0")},
    /* list lengths */
    {"length_count", "robot:\n  links: 4\n  length: [0.1, 0.1, 0.1]\n", SET(NULL), RR_ERR_INPUT, 3,
     11, "robot.length", HAS("expected 4 values", "one per link", "got 3")},
    {"stiffness_count", VALID "drive:\n  stiffness: [1, 2, 3]\n", SET(NULL), RR_ERR_INPUT, 15, 14,
     "drive.stiffness", HAS("expected 2 values", "one per joint", "got 3")},
    {"head_count", ROBOT GAIT "initial:\n  head: [1, 2]\n" SIM, SET(NULL), RR_ERR_INPUT, 11, 9,
     "initial.head", HAS("expected 3 values", "got 2")},
    {"base_count", VALID "nominal:\n  base: [1, 2, 3]\n", SET(NULL), RR_ERR_INPUT, 15, 9,
     "nominal.base", HAS("expected 2 values", "got 3")},
    /* enums */
    {"nominal_type", VALID "nominal:\n  type: rpr\n", SET(NULL), RR_ERR_INPUT, 15, 9,
     "nominal.type", HAS("unknown value 'rpr'", "RPR or PPR")},
    {"friction_model", VALID "friction:\n  model: dry\n", SET(NULL), RR_ERR_INPUT, 15, 10,
     "friction.model", HAS("unknown value 'dry'", "viscous, coulomb or none")},
    {"drive_type", VALID "drive:\n  type: stiff\n", SET(NULL), RR_ERR_INPUT, 15, 9, "drive.type",
     HAS("compliant or prescribed")},
    {"nominal_rates", ROBOT GAIT INITIAL "  nominal_rates: [zero]\n" SIM, SET(NULL), RR_ERR_INPUT,
     12, 18, "initial.nominal_rates", HAS("zero or momentum-free", "got a list")},
    {"method", ROBOT GAIT INITIAL SIM "  method: rk4\n", SET(NULL), RR_ERR_INPUT, 14, 11,
     "simulation.method", HAS("unknown value 'rk4'", "bdf or adams")},
    {"linear_solver", ROBOT GAIT INITIAL SIM "  linear_solver: sparse\n", SET(NULL), RR_ERR_INPUT,
     14, 18, "simulation.linear_solver", HAS("structured or dense")},
    /* overrides */
    {"set_not_integer", VALID, SET("robot.links=abc"), RR_ERR_INPUT, 0, 0, "robot.links",
     HAS("--set robot.links=abc: robot.links: expected an integer")},
    {"set_no_equals", VALID, SET("robot.links"), RR_ERR_INPUT, 0, 0, "",
     HAS("--set robot.links: expected KEY=VALUE")},
    {"set_empty_key", VALID, SET("=5"), RR_ERR_INPUT, 0, 0, "", HAS("--set =5: empty key")},
    {"set_empty_component", VALID, SET("robot..links=5"), RR_ERR_INPUT, 0, 0, "robot..links",
     HAS("empty name")},
    {"set_empty_value", VALID, SET("robot.links="), RR_ERR_INPUT, 0, 0, "robot.links",
     HAS("empty value")},
    {"set_unknown_key", VALID, SET("robot.lenght=0.2"), RR_ERR_INPUT, 0, 0, "robot.lenght",
     HAS("--set robot.lenght=0.2: robot.lenght: unknown key 'lenght'", "did you mean 'length'?")},
    {"set_unknown_section", VALID, SET("goal.pose=[0, 0, 0]"), RR_ERR_INPUT, 0, 0, "goal",
     HAS("unknown key 'goal'")},
    {"set_below_a_value", VALID, SET("robot.links.count=3"), RR_ERR_INPUT, 0, 0,
     "robot.links.count", HAS("robot.links takes a value")},
    {"set_bad_yaml", VALID, SET("robot.length=[0.1, 0.2"), RR_ERR_INPUT, 0, 0, "robot.length",
     HAS("--set robot.length=[0.1, 0.2: robot.length: value is not valid YAML")},
    /* an error after a complete value: libfyaml's node builder would lose the
     * value's nodes (found by fuzz_problem); refused from the value's events */
    {"set_error_after_value", VALID, SET("robot.length=a: b # c\n%YAML 1.2"), RR_ERR_INPUT, 0, 0,
     "robot.length", HAS("robot.length: value is not valid YAML: missing explicit document end")},
    {"set_bracket_after_value", VALID, SET("robot.length=|\n x\n]"), RR_ERR_INPUT, 0, 0,
     "robot.length", HAS("value is not valid YAML: flow sequence with invalid extra closing")},
    {"set_list_mismatch", "robot:\n  links: 3\n  length: [0.1, 0.2, 0.3]\n  mass: 0.1\n"
     "  inertia: 0.1\n" GAIT INITIAL SIM, SET("robot.links=5"), RR_ERR_INPUT, 3, 11, "robot.length",
     HAS("expected 5 values", "got 3")},
    {"set_list_entry", VALID, SET("robot.length=[0.1, -1, 0.1]"), RR_ERR_INPUT, 0, 0,
     "robot.length[1]", HAS("--set robot.length=[0.1, -1, 0.1]: robot.length[1]: must be > 0")},
    {"set_second_wins_and_fails", VALID, SET("friction.ct=1", "friction.ct=-1"), RR_ERR_INPUT, 0,
     0, "friction.ct", HAS("--set friction.ct=-1: friction.ct: must be >= 0")},
    {"set_through_scalar", "robot: 5\n", SET("robot.links=3"), RR_ERR_INPUT, 1, 8, "robot",
     HAS("expected a mapping", "got 5")},
    {"set_section_incomplete", VALID, SET("robot={links: 3}"), RR_ERR_INPUT, 0, 0, "robot.length",
     HAS("--set robot={links: 3}: robot.length: required key is missing")},
    {"set_unknown_inside_value", VALID, SET("friction={ct: 1, cx: 2}"), RR_ERR_INPUT, 0, 0,
     "friction.cx", HAS("unknown key 'cx'")},
    /* files */
    {"file_missing", NULL, SET(NULL), RR_ERR_IO, 0, 0, "", HAS("cannot open", "No such file")},
    /* a check on a mapping an override reached deep inside: placed without
     * asking libfyaml (it crashed on the override's missing input) */
    {"set_deep_then_cross_check", VALID "library:\n  kind: motion\n  grid:\n"
     "    amplitude: {from: 0.2, to: 0.6, count: 3}\n    offset: {from: -0.2, to: 0.2, count: 3}\n",
     SET("library.grid.offset.count=1000000", "library.grid.amplitude.count=1000"), RR_ERR_INPUT,
     17, 5, "library.grid", HAS("entries, more than")},
    {"set_deep_then_missing_section", "robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}\n"
     INITIAL SIM, SET("robot.length=0.2"), RR_ERR_INPUT, 1, 1, "gait.amplitude",
     HAS("required key is missing")},
    {"set_deep_list_then_check", VALID "plan:\n  bounds: {amplitude: [0.1, 0.9]}\n",
     SET("plan.bounds.amplitude=[0.9, 0.1]"), RR_ERR_INPUT, 0, 0, "plan.bounds.amplitude",
     HAS("--set plan.bounds.amplitude=[0.9, 0.1]: plan.bounds.amplitude: ", "above upper bound")},
    /* YAML tags: honoured, not ignored */
    {"tag_str_number", VALID "friction: {ct: !!str 0.1}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "friction.ct", HAS("expected a number", "the string \"0.1\" (tagged !!str)")},
    {"tag_str_number_set", VALID, SET("friction.ct=!!str 0.1"), RR_ERR_INPUT, 0, 0, "friction.ct",
     HAS("--set friction.ct=!!str 0.1: friction.ct: expected a number", "tagged !!str")},
    {"tag_str_list_entry", VALID "nominal: {base: [0, !!str 1]}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "nominal.base[1]", HAS("expected a number", "tagged !!str")},
    {"tag_str_integer", "robot: {links: !!str 3, length: 0.1, mass: 0.1, inertia: 0.1}\n" GAIT
     INITIAL SIM, SET(NULL), RR_ERR_INPUT, 1, 0, "robot.links", HAS("expected an integer", "!!str")},
    {"tag_str_bool", VALID "plan: {sens_errcon: !!str true}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "plan.sens_errcon", HAS("expected true or false", "!!str")},
    {"tag_local_number", VALID "friction: {ct: !metres 3}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "friction.ct", HAS("expected a number", "(tagged !metres)")},
    {"tag_str_null_is_text", VALID "friction: {ct: !!str ~}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "friction.ct", HAS("expected a number", "\"~\" (tagged !!str)")},
    /* plan.ipopt: nothing that reaches files or the standard output */
    {"ipopt_output_file", VALID "plan:\n  ipopt: {max_iter: 5, output_file: out.txt}\n", SET(NULL),
     RR_ERR_INPUT, 15, 0, "plan.ipopt.output_file", HAS("refused", "file")},
    {"ipopt_output_file_set", VALID, SET("plan.ipopt.output_file=/tmp/x"), RR_ERR_INPUT, 0, 0,
     "plan.ipopt.output_file", HAS("--set plan.ipopt.output_file=/tmp/x: ", "refused")},
    {"ipopt_option_file", VALID, SET("plan.ipopt.option_file_name=ipopt.opt"), RR_ERR_INPUT, 0, 0,
     "plan.ipopt.option_file_name", HAS("refused")},
    {"ipopt_documentation", VALID, SET("plan.ipopt.print_options_documentation=yes"), RR_ERR_INPUT,
     0, 0, "plan.ipopt.print_options_documentation", HAS("refused")},
    {"ipopt_print_level", VALID "plan: {ipopt: {print_level: 5}}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "plan.ipopt.print_level", HAS("refused")},
    {"ipopt_solver_package_print", VALID, SET("plan.ipopt.ma57_print_level=1"), RR_ERR_INPUT, 0, 0,
     "plan.ipopt.ma57_print_level", HAS("refused")},
    {"ipopt_shared_library", VALID, SET("plan.ipopt.linear_solver=ma57"), RR_ERR_INPUT, 0, 0,
     "plan.ipopt.linear_solver", HAS("refused", "mumps")},
    {"ipopt_unknown_option", VALID "plan: {ipopt: {max_iter: 5, no_such_option: 3}}\n", SET(NULL),
     RR_ERR_INPUT, 14, 0, "plan.ipopt.no_such_option", HAS("not accepted by Ipopt")},
    {"ipopt_bad_value", VALID "plan: {ipopt: {max_iter: -5}}\n", SET(NULL), RR_ERR_INPUT, 14, 0,
     "plan.ipopt.max_iter", HAS("not accepted by Ipopt")},
    {"ipopt_bad_word", VALID, SET("plan.ipopt.mu_strategy=bogus"), RR_ERR_INPUT, 0, 0,
     "plan.ipopt.mu_strategy", HAS("not accepted by Ipopt")},
    {"ipopt_wrong_type", VALID, SET("plan.ipopt.tol=abc"), RR_ERR_INPUT, 0, 0, "plan.ipopt.tol",
     HAS("not accepted by Ipopt")},
};

#define NBAD (sizeof BAD / sizeof BAD[0])

static void run_bad(void **state) {
  const BadCase *c = *state;
  char path[512], prefix[600];
  rr_Problem *p = (rr_Problem *)(uintptr_t)1; /* must be reset to NULL */
  rr_ProblemError err;
  int nset = 0;
  while (nset < 3 && c->set[nset]) nset++;
  rr_Status st;
  if (c->yaml) {
    st = load_text(c->yaml, c->set, nset, &p, &err, path, sizeof path);
  } else {
    snprintf(path, sizeof path, "/nonexistent/dir/problem.yaml");
    st = rr_problem_load(path, c->set, nset, &p, &err);
  }
  print_message("  %s -> %s\n", c->name, err.message);
  assert_int_equal(st, c->status);
  assert_null(p);
  for (int i = 0; i < 3 && c->has[i]; i++) assert_non_null(strstr(err.message, c->has[i]));
  assert_string_equal(err.key, c->key);
  assert_int_equal(err.line, c->line);
  if (c->column) assert_int_equal(err.column, c->column);
  /* the message starts with where it points */
  if (c->line)
    snprintf(prefix, sizeof prefix, "%s:%d:", path, c->line);
  else if (nset)
    snprintf(prefix, sizeof prefix, "--set ");
  else
    snprintf(prefix, sizeof prefix, "%s: ", path);
  assert_memory_equal(err.message, prefix, strlen(prefix));
  /* ... and names the key */
  if (*c->key) {
    snprintf(prefix, sizeof prefix, ": %s: ", c->key);
    assert_non_null(strstr(err.message, prefix));
  }
}

static void test_directory_is_io_error(void **state) {
  (void)state;
  rr_Problem *p = NULL;
  rr_ProblemError err;
  const char *dir = getenv("TMPDIR");
  dir = dir && *dir ? dir : "/tmp";
  assert_int_equal(rr_problem_load(dir, NULL, 0, &p, &err), RR_ERR_IO);
  assert_null(p);
  assert_non_null(strstr(err.message, dir));
  assert_non_null(strstr(err.message, strerror(EISDIR)));
}

static void test_bad_arguments(void **state) {
  (void)state;
  rr_Problem *p = NULL;
  rr_ProblemError err;
  assert_int_equal(rr_problem_load(NULL, NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_non_null(strstr(err.message, "invalid arguments"));
  assert_int_equal(rr_problem_load("x.yaml", NULL, 1, &p, &err), RR_ERR_INPUT);
  assert_int_equal(rr_problem_load("x.yaml", NULL, -1, &p, &err), RR_ERR_INPUT);
  assert_int_equal(rr_problem_load("x.yaml", NULL, 0, NULL, &err), RR_ERR_INPUT);
  /* no error structure: still a status, and nothing written anywhere */
  assert_int_equal(rr_problem_load("/nonexistent/x.yaml", NULL, 0, &p, NULL), RR_ERR_IO);
  assert_int_equal(load_text("robot: [\n", NULL, 0, &p, NULL, NULL, 0), RR_ERR_INPUT);
  assert_int_equal(rr_problem_write_yaml(NULL, stdout), RR_ERR_INPUT);
  rr_problem_free(NULL);
}

/* libfyaml must not print its diagnostics: stderr stays empty. */
static void test_libfyaml_is_quiet(void **state) {
  (void)state;
  char path[512];
  write_temp("", path, sizeof path);
  fflush(stderr);
  int saved = dup(2);
  FILE *f = fopen(path, "w");
  assert_true(saved >= 0 && f);
  assert_true(dup2(fileno(f), 2) >= 0);
  rr_Problem *p = NULL;
  rr_ProblemError err;
  const char *set[] = {"robot.length=[1, 2"};
  rr_Status a = load_text("robot: {links: 3\ngait: [\n", NULL, 0, &p, &err, NULL, 0);
  rr_Status b = load_text("a: 1\n  b: 2\n", NULL, 0, &p, &err, NULL, 0);
  rr_Status c = load_text(VALID, set, 1, &p, &err, NULL, 0);
  rr_Status d = load_text(VALID "x: {a: 1, a: 2}\n", NULL, 0, &p, &err, NULL, 0);
  fflush(stderr);
  dup2(saved, 2);
  close(saved);
  fclose(f);
  f = fopen(path, "r");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  unlink(path);
  assert_int_equal(a, RR_ERR_INPUT);
  assert_int_equal(b, RR_ERR_INPUT);
  assert_int_equal(c, RR_ERR_INPUT);
  assert_int_equal(d, RR_ERR_INPUT);
  assert_int_equal(size, 0);
}

/* ---- overrides ----------------------------------------------------------------- */

static void test_set_existing(void **state) {
  (void)state;
  const char *set[] = {"robot.links=5", "nominal.type=RPR", "gait.amplitude=0.25"};
  rr_Problem *p = load_ok(VALID "nominal:\n  type: PPR\n", set, 3);
  assert_int_equal(p->links, 5); /* the scalar length is broadcast to the new N */
  assert_all(p->length, 5, 0.1);
  assert_all(p->stiffness, 4, rr_default_model_def().stiffness[0]);
  assert_int_equal(p->model.nominal, RR_NOMINAL_RPR);
  assert_true(p->gait.amplitude == 0.25);
  rr_problem_free(p);
}

static void test_set_lists(void **state) {
  (void)state;
  const char *set[] = {"robot.length=[0.1,0.2,0.1]", "initial.head=[0,0,1.57]",
                       "drive.stiffness=[10, 20]"};
  rr_Problem *p = load_ok(VALID, set, 3);
  assert_true(p->length[0] == 0.1 && p->length[1] == 0.2 && p->length[2] == 0.1);
  assert_true(p->head[0] == 0 && p->head[1] == 0 && p->head[2] == 1.57);
  assert_true(p->stiffness[0] == 10 && p->stiffness[1] == 20);
  rr_problem_free(p);
}

static void test_set_new_keys(void **state) {
  (void)state;
  /* simulation has no rtol, and there is no friction section at all */
  const char *set[] = {"simulation.rtol=1e-6", "friction.model=coulomb", "name=from the CLI"};
  rr_Problem *p = load_ok(VALID, set, 3);
  assert_true(p->sim.rtol == 1e-6);
  assert_int_equal(p->model.friction.model, RR_FRICTION_COULOMB);
  assert_true(p->model.friction.ct == rr_default_friction_def().ct);
  assert_string_equal(p->name, "from the CLI");
  rr_problem_free(p);
}

static void test_set_nested_and_order(void **state) {
  (void)state;
  const char *set[] = {"friction={model: none, g: 1.0}", "friction.g=2.0",
                       "nominal.base=[1, -1]"};
  /* friction: in the file is empty (null): the override makes it a mapping */
  rr_Problem *p = load_ok(VALID "friction:\n", set, 3);
  assert_int_equal(p->model.friction.model, RR_FRICTION_NONE);
  assert_true(p->model.friction.g == 2.0); /* applied in order: the later wins */
  assert_true(p->model.base[0] == 1 && p->model.base[1] == -1);
  rr_problem_free(p);
  const char *set2[] = {"robot.links=4", "robot.links=6"};
  p = load_ok(VALID, set2, 2);
  assert_int_equal(p->links, 6);
  rr_problem_free(p);
}

static void test_set_whole_robot(void **state) {
  (void)state;
  const char *set[] = {"robot={links: 2, length: [1, 2], mass: 3, inertia: 4}"};
  rr_Problem *p = load_ok(VALID, set, 1);
  assert_int_equal(p->links, 2);
  assert_true(p->length[0] == 1 && p->length[1] == 2);
  assert_all(p->mass, 2, 3);
  rr_problem_free(p);
}

static void test_set_quoted_string(void **state) {
  (void)state;
  const char *set[] = {"description='a: b'", "name=\"x\\ty\""};
  rr_Problem *p = load_ok(VALID, set, 2);
  assert_string_equal(p->description, "a: b");
  assert_string_equal(p->name, "x\ty");
  rr_problem_free(p);
}

/* ---- round trip ------------------------------------------------------------------ */

static char *write_to_string(const rr_Problem *p) {
  FILE *f = tmpfile();
  assert_non_null(f);
  assert_int_equal(rr_problem_write_yaml(p, f), RR_OK);
  long n = ftell(f);
  assert_true(n > 0);
  char *s = calloc((size_t)n + 1, 1);
  assert_non_null(s);
  rewind(f);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  return s;
}

/* every resolved value equal, bit for bit */
static void assert_same_problem(const rr_Problem *a, const rr_Problem *b) {
  assert_string_equal(a->name, b->name);
  assert_string_equal(a->description, b->description);
  assert_int_equal(a->links, b->links);
  assert_same_array(a->length, b->length, a->links);
  assert_same_array(a->mass, b->mass, a->links);
  assert_same_array(a->inertia, b->inertia, a->links);
  assert_same_array(a->stiffness, b->stiffness, a->links - 1);
  assert_same_array(a->damping, b->damping, a->links - 1);
  assert_int_equal(a->model.nominal, b->model.nominal);
  assert_same_array(a->model.base, b->model.base, 2);
  assert_memory_equal(&a->model.singular_distance, &b->model.singular_distance, sizeof(double));
  assert_same_friction(&a->model.friction, &b->model.friction);
  assert_int_equal(a->model.drive, b->model.drive);
  assert_memory_equal(&a->gait, &b->gait, sizeof(rr_GaitParams));
  assert_memory_equal(&a->phase0, &b->phase0, sizeof(double));
  assert_same_array(a->head, b->head, 3);
  assert_int_equal(a->nominal_rates, b->nominal_rates);
  assert_same_sim(&a->sim, &b->sim);
}

static void round_trip(const char *yaml, const char *const *set, int nset) {
  rr_Problem *a = load_ok(yaml, set, nset);
  char *text = write_to_string(a);
  rr_Problem *b = load_ok(text, NULL, 0);
  assert_same_problem(a, b);
  char *again = write_to_string(b);
  assert_string_equal(text, again); /* writing is a fixed point */
  /* every key of the schema is there */
  const char *keys[] = {"\nname: ", "\ndescription: ", "\nrobot:\n", "\n  links: ",
                        "\n  length: ", "\n  mass: ", "\n  inertia: ", "\nnominal:\n",
                        "\n  type: ", "\n  base: [", "\n  singular_distance: ", "\nfriction:\n",
                        "\n  model: ", "\n  ct: ", "\n  cn: ", "\n  cr: ", "\n  mu_t: ",
                        "\n  mu_n: ", "\n  eps: ", "\n  g: ", "\ndrive:\n", "\n  stiffness: ",
                        "\n  damping: ", "\ngait:\n", "\n  amplitude: ", "\n  frequency: ",
                        "\n  phase_lag: ", "\n  offset: ", "\n  phase0: ", "\ninitial:\n",
                        "\n  head: [", "\n  nominal_rates: ", "\nsimulation:\n",
                        "\n  duration: ", "\n  output_step: ", "\n  rtol: ", "\n  atol: ",
                        "\n  method: ", "\n  linear_solver: ", "\n  max_steps: ",
                        "\n  max_step: "};
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
    if (!strstr(text, keys[i])) fail_msg("written YAML lacks '%s':\n%s", keys[i] + 1, text);
  free(again);
  free(text);
  rr_problem_free(a);
  rr_problem_free(b);
}

/* plan.segments: auto (the default) or a count, written back as given;
 * plan.guess by name; a wrong word is refused with its key */
static void test_plan_segments_auto_and_guess(void **state) {
  (void)state;
  rr_Problem *p = load_ok(VALID, NULL, 0);
  assert_int_equal(p->plan.segments, RR_PLAN_SEGMENTS_AUTO);
  assert_int_equal(p->plan.guess, RR_GUESS_AUTO);
  char *text = write_to_string(p);
  assert_non_null(strstr(text, "\n  segments: auto\n"));
  assert_non_null(strstr(text, "\n  guess: auto\n"));
  free(text);
  rr_problem_free(p);
  const char *set[] = {"plan.segments=4", "plan.guess=problem"};
  p = load_ok(VALID, set, 2);
  assert_int_equal(p->plan.segments, 4);
  assert_int_equal(p->plan.guess, RR_GUESS_PROBLEM);
  text = write_to_string(p);
  assert_non_null(strstr(text, "\n  segments: 4\n"));
  free(text);
  rr_problem_free(p);
  const char *bad[][2] = {{"plan.segments=automatic", "plan.segments"},
                          {"plan.segments=0", "plan.segments"},
                          {"plan.guess=best", "plan.guess"}};
  for (int i = 0; i < 3; i++) {
    rr_ProblemError err;
    p = NULL;
    assert_int_equal(load_text(VALID, bad[i], 1, &p, &err, NULL, 0), RR_ERR_INPUT);
    assert_null(p);
    assert_non_null(strstr(err.message, bad[i][1]));
  }
}

static void test_round_trip_full(void **state) {
  (void)state;
  round_trip(FULL, NULL, 0);
}

static void test_round_trip_defaults(void **state) {
  (void)state;
  rr_Problem *a = load_ok(VALID, NULL, 0);
  char *text = write_to_string(a);
  assert_non_null(strstr(text, "\n  cr: auto\n")); /* the per-link default survives */
  assert_non_null(strstr(text, "\n  type: PPR\n"));
  free(text);
  rr_problem_free(a);
  round_trip(VALID, NULL, 0);
}

static void test_round_trip_awkward_values(void **state) {
  (void)state;
  /* values that need all 17 digits, subnormal-ish and huge magnitudes, and
   * strings that need escaping */
  const char *set[] = {"robot.length=[0.1, 0.30000000000000004, 3.3333333333333335, 1e-300]",
                       ("gait={amplitude: 0.52359877559829882, frequency: 3.1415926535897931, "
                        "phase_lag: 2.0943951023931953, offset: -4.9406564584124654e-324}"),
                       "description=\"tab\\t quote\\\" backslash\\\\ bell\\a \\u00e9\""};
  const char *yaml = "robot: {links: 4, length: 1, mass: 1.7976931348623157e308, inertia: 1}\n"
                     "friction: {cr: 0.1}\n" GAIT INITIAL SIM;
  round_trip(yaml, set, 3);
  rr_Problem *p = load_ok(yaml, set, 3);
  assert_true(p->length[1] == 0.1 + 0.2);
  assert_string_equal(p->description, "tab\t quote\" backslash\\ bell\a \xc3\xa9");
  assert_true(p->gait.offset == -4.9406564584124654e-324);
  rr_problem_free(p);
}

/* A flow list of 300000 numbers is refused by the node limit, counted from
 * the event stream before any node is built, with that reason (it once said
 * "aliases expand the document", after the whole list was built). */
static void test_node_limit_first(void **state) {
  (void)state;
  size_t n = 300000, len = 0;
  char *text = malloc(2 * n + 64);
  assert_non_null(text);
  len += (size_t)sprintf(text, "x: [");
  for (size_t i = 0; i < n; i++) text[len++] = '0', text[len++] = ',';
  len += (size_t)sprintf(text + len, "0]\n");
  rr_Problem *p = NULL;
  rr_ProblemError err;
  assert_int_equal(rr_problem_parse(text, len, "big.yaml", NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_null(p);
  assert_non_null(strstr(err.message, "big.yaml:1:"));
  assert_non_null(strstr(err.message, "more than 100000 keys and values"));
  /* ... and a mapping of 60000 keys, which the duplicate check once took
   * hours over before the limit was looked at */
  len = 0;
  char *map = malloc(60000 * 16 + 64);
  assert_non_null(map);
  for (int i = 0; i < 60000; i++) len += (size_t)sprintf(map + len, "k%d: 1\n", i);
  assert_int_equal(rr_problem_parse(map, len, "keys.yaml", NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_non_null(strstr(err.message, "more than 100000 keys and values"));
  free(map);
  free(text);
}

/* The duplicate check (sorted, not pairwise) reports what the pairwise scan
 * did: the first repeat in document order, values before it searched first,
 * and the line of the first occurrence; also among 40000 keys. */
static void test_duplicates_in_order(void **state) {
  (void)state;
  rr_Problem *p = NULL;
  rr_ProblemError err;
  const char *nested = "a: {x: 1, y: 2, x: 3}\nb: 1\nb: 2\n";
  assert_int_equal(rr_problem_parse(nested, strlen(nested), "n", NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_string_equal(err.key, "a.x");
  assert_non_null(strstr(err.message, "duplicate key (first given at line 1)"));
  const char *groups = "k1: 1\nk2: 1\nk3: 1\nk2: 2\nk1: 3\n";
  assert_int_equal(rr_problem_parse(groups, strlen(groups), "g", NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_string_equal(err.key, "k2");
  assert_int_equal(err.line, 4);
  assert_non_null(strstr(err.message, "first given at line 2"));
  size_t len = 0;
  char *map = malloc(40001 * 16 + 64);
  assert_non_null(map);
  for (int i = 0; i < 40000; i++) len += (size_t)sprintf(map + len, "k%d: 1\n", i);
  len += (size_t)sprintf(map + len, "k7: 2\n");
  assert_int_equal(rr_problem_parse(map, len, "m", NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_string_equal(err.key, "k7");
  assert_int_equal(err.line, 40001);
  assert_non_null(strstr(err.message, "first given at line 8"));
  free(map);
}

/* An endless input ends at the cap, with that reason (it once grew by a
 * gigabyte a second until the OOM killer came). */
static void test_read_capped(void **state) {
  (void)state;
  rr_Problem *p = NULL;
  rr_ProblemError err;
  assert_int_equal(rr_problem_load("/dev/zero", NULL, 0, &p, &err), RR_ERR_INPUT);
  assert_null(p);
  assert_non_null(strstr(err.message, "/dev/zero: larger than 64 MiB"));
}

/* Tags that agree with the value are accepted. */
static void test_tags_accepted(void **state) {
  (void)state;
  rr_Problem *p = load_ok(VALID "name: !!str 12\nfriction: {ct: !!float 0.25, cn: !!int 2}\n"
                                "plan: {sens_errcon: !!bool false, ipopt: {max_iter: !!int 7}}\n",
                          NULL, 0);
  assert_string_equal(p->name, "12");
  assert_true(p->model.friction.ct == 0.25 && p->model.friction.cn == 2.0);
  assert_int_equal(p->plan.sens_errcon, 0);
  rr_problem_free(p);
}

/* Ipopt's complaints (and its documentation) never reach the standard
 * output: the options are checked on a silenced throwaway problem. */
static void test_ipopt_check_is_quiet(void **state) {
  (void)state;
  char path[512];
  write_temp("", path, sizeof path);
  fflush(stdout);
  int saved = dup(1);
  FILE *f = fopen(path, "w");
  assert_true(saved >= 0 && f);
  assert_true(dup2(fileno(f), 1) >= 0);
  rr_Problem *p = NULL;
  rr_ProblemError err;
  const char *set[] = {"plan.ipopt.mu_strategy=bogus", "plan.ipopt.max_iter=-3",
                       "plan.ipopt.no_such=1"};
  rr_Status a = load_text(VALID, set, 1, &p, &err, NULL, 0);
  rr_Status b = load_text(VALID, set + 1, 1, &p, &err, NULL, 0);
  rr_Status c = load_text(VALID, set + 2, 1, &p, &err, NULL, 0);
  fflush(stdout);
  dup2(saved, 1);
  close(saved);
  fclose(f);
  f = fopen(path, "r");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fclose(f);
  unlink(path);
  assert_int_equal(a, RR_ERR_INPUT);
  assert_int_equal(b, RR_ERR_INPUT);
  assert_int_equal(c, RR_ERR_INPUT);
  assert_int_equal(size, 0);
}

static void count_warning(void *user, const char *msg) {
  int *n = user;
  print_message("  warning: %s\n", msg);
  ++*n;
}

/* Angles in degrees by mistake are warned about, naming the key; the
 * problem still loads. */
static void test_degree_warnings(void **state) {
  (void)state;
  char msg[200];
  assert_int_equal(rr_angle_suspicious("--target PHI", 90, msg, sizeof msg), 1);
  assert_non_null(strstr(msg, "--target PHI: 90 rad is beyond 2 pi"));
  assert_int_equal(rr_angle_suspicious("x", -6.2, msg, sizeof msg), 0);
  assert_int_equal(rr_angle_suspicious("x", NAN, msg, sizeof msg), 0);
  int n = 0;
  rr_Problem *p = load_ok(VALID, NULL, 0);
  assert_int_equal(rr_problem_warnings(p, count_warning, &n), 0);
  rr_problem_free(p);
  const char *set[] = {"gait.amplitude=30", "target.pose=[1, 2, 90]", "initial.head=[0, 0, 180]"};
  p = load_ok(VALID, set, 3);
  assert_int_equal(rr_problem_warnings(p, count_warning, &n), 3);
  assert_int_equal(n, 3);
  rr_problem_free(p);
  const char *limit[] = {"gait.amplitude=1.0", "gait.offset=0.5"}; /* joint limit 1.2 */
  p = load_ok(VALID, limit, 2);
  assert_int_equal(rr_problem_warnings(p, NULL, NULL), 1);
  rr_problem_free(p);
}

/* Every key of the schema is documented in the reference pages: adding a
 * row without its documentation fails here. A row is found as `path`, or as
 * `.name` after its section's first key in one table cell (`plan.rtol`,
 * `plan.atol`), or for a grid axis as library.grid.AXIS.name. */
static char *read_doc(const char *dir, const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/docs/%s", dir, name);
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  static char buf[1 << 18];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return strdup(buf);
}

static void test_schema_documented(void **state) {
  (void)state;
  const char *dir = source_dir();
  if (!dir) skip();
  char *files = read_doc(dir, "problem-files.md"), *libs = read_doc(dir, "libraries.md");
  int missing = 0;
  for (size_t i = 0; i < NKEYS; i++) {
    const Key *k = &SCHEMA[i];
    if (k->kind == K_SECTION) continue;
    char path[PATH_LEN], full[PATH_LEN + 2], dotted[PATH_LEN + 2], section[PATH_LEN + 2];
    /* a grid axis's keys are documented once, as library.grid.AXIS.* */
    if (strncmp(k->path, "library.grid.", 13) == 0 && rr__depth(k->path) == 3)
      snprintf(path, sizeof path, "library.grid.AXIS.%s", rr__last_name(k->path));
    else
      snprintf(path, sizeof path, "%s", k->path);
    snprintf(full, sizeof full, "`%s", path);
    snprintf(dotted, sizeof dotted, "`.%s`", rr__last_name(path));
    const char *doc = strncmp(path, "library.", 8) == 0 ? libs : files;
    int found = strstr(doc, full) != NULL;
    if (!found) {
      /* a table row naming the section's keys: "`plan.rtol`, `.atol`" */
      snprintf(section, sizeof section, "`%.*s.", (int)rr__parent_len(path), path);
      for (const char *at = strstr(doc, section); at && !found; at = strstr(at + 1, section)) {
        const char *end = strchr(at, '\n'), *d = strstr(at, dotted);
        const char *cell = strstr(at, " | ");
        found = d && end && d < end && (!cell || d < cell);
      }
    }
    if (!found) print_error("schema key %s is not in docs/%s\n", k->path,
                            doc == libs ? "libraries.md" : "problem-files.md");
    missing += !found;
  }
  free(files);
  free(libs);
  assert_int_equal(missing, 0);
}

int main(void) {
  static struct CMUnitTest tests[NBAD + 32];
  const struct CMUnitTest fixed[] = {
      cmocka_unit_test(test_full_values),
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_broadcast),
      cmocka_unit_test(test_lists_of_n),
      cmocka_unit_test(test_anchors_and_cr_auto),
      cmocka_unit_test(test_problem_gait),
      cmocka_unit_test(test_fixtures),
      cmocka_unit_test(test_directory_is_io_error),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_libfyaml_is_quiet),
      cmocka_unit_test(test_set_existing),
      cmocka_unit_test(test_set_lists),
      cmocka_unit_test(test_set_new_keys),
      cmocka_unit_test(test_set_nested_and_order),
      cmocka_unit_test(test_set_whole_robot),
      cmocka_unit_test(test_set_quoted_string),
      cmocka_unit_test(test_plan_segments_auto_and_guess),
      cmocka_unit_test(test_round_trip_full),
      cmocka_unit_test(test_round_trip_defaults),
      cmocka_unit_test(test_round_trip_awkward_values),
      cmocka_unit_test(test_node_limit_first),
      cmocka_unit_test(test_duplicates_in_order),
      cmocka_unit_test(test_read_capped),
      cmocka_unit_test(test_tags_accepted),
      cmocka_unit_test(test_ipopt_check_is_quiet),
      cmocka_unit_test(test_degree_warnings),
      cmocka_unit_test(test_schema_documented),
  };
  size_t n = 0;
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) tests[n++] = fixed[i];
  for (size_t i = 0; i < NBAD; i++) {
    struct CMUnitTest t = {BAD[i].name, run_bad, NULL, NULL, &BAD[i]};
    tests[n++] = t;
  }
  return _cmocka_run_group_tests("test_problem", tests, n, NULL, NULL);
}
