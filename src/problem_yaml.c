/* problem_yaml.c: reading, checking and writing problem files (YAML, libfyaml).
 *
 * One table, SCHEMA, drives everything: each row is a dotted key, the kind of
 * value it takes, where the value goes in rr_Problem, whether it is required
 * and the range of its numbers. Loading is
 *
 *   read the file -> parse (libfyaml; its diagnostics are collected, never
 *   printed) -> duplicate keys -> resolve aliases -> apply the --set
 *   overrides to the document -> walk the document against SCHEMA (unknown
 *   keys, sections that are not mappings) -> read every key in table order
 *   into rr_Problem over the defaults (required, type, range, list length)
 *   -> cross-key checks -> the library's own checks (model, sim, gait).
 *
 * Every message points at the offending node ("FILE:LINE:COL: key: ..."), or
 * at the override it came from ("--set KEY=VALUE: key: ..."): override nodes
 * carry their Origin as libfyaml node meta. Writing walks the same table, so
 * a key added here is written too.
 *
 * How to add a key
 *   1. Give it a home in rr_Problem (problem.h) and, unless zero will do, a
 *      default in problem_defaults() below.
 *   2. Add a row to SCHEMA after its section's row (a new section is a
 *      SECTION("name") row; sections nest: "plan.bounds.amplitude"):
 *        {KEY("plan.horizon", K_REAL, plan.horizon), .flags = REQ, GT(0)},
 *      KEY(path, kind, field) names the key and the rr_Problem field;
 *      .flags: REQ (required), BCAST (a scalar is broadcast to the list);
 *      GT/GE/LT/LE: the range of every number; .names: an enum's spellings;
 *      .count: list length (> 0, or PER_LINK / PER_JOINT for owned arrays);
 *      .word/.word_value: a word accepted in place of a number (friction.cr:
 *      `auto`, a target's `free`); .fill: the entry of an owned per-link
 *      list when the key is absent; .check: a test involving other keys.
 *   3. Nothing else: unknown-key detection, suggestions, types, ranges,
 *      --set overrides, rr_problem_write_yaml and rr_problem_free follow
 *      from the row.
 *   4. A new kind of value (a bool, a free-form mapping of solver options
 *      such as plan.ipopt) is one Kind constant plus a case in read_key(),
 *      write_key() and, if it owns memory, rr_problem_free(); walk() only
 *      descends into K_SECTION, so a free-form mapping's keys are not
 *      checked against the schema. */
#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libfyaml.h>

#include "rootless/library.h"
#include "rootless/problem.h"

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

/* ---- the schema ------------------------------------------------------------ */

typedef enum Kind {
  K_SECTION, /* a mapping of further keys */
  K_INT,     /* int */
  K_LONG,    /* long */
  K_REAL,    /* double */
  K_REALS,   /* doubles: .count inline (double[count]) or owned (double *) per link/joint */
  K_ENUM,    /* an int-sized enum spelled as one of .names */
  K_STRING,  /* char *, owned, never NULL after loading */
  K_BOOL,    /* int, true | false */
  K_OPTIONS  /* rr_SolverOptions: a free-form mapping of scalars (solver options), owned */
} Kind;

/* Key.flags; LIB: written only in a library spec (library.kind not none) */
enum { REQ = 1u << 0, BCAST = 1u << 1, LIB = 1u << 2 };
enum { PER_LINK = -1, PER_JOINT = -2 };  /* Key.count of owned arrays: N, N-1 */
typedef enum Bound { B_NONE = 0, B_OPEN, B_CLOSED } Bound;

typedef struct Name {
  const char *name;
  int value;
} Name;

typedef struct Key {
  const char *path;       /* dotted key */
  Kind kind;
  size_t off;             /* offsetof(rr_Problem, field) */
  unsigned flags;         /* REQ, BCAST */
  int count;              /* K_REALS: entries (> 0) or PER_LINK, PER_JOINT */
  Bound lo_kind, hi_kind; /* range of every number; B_NONE: unbounded */
  double lo, hi;
  const Name *names;      /* K_ENUM: the spellings, {NULL, 0} terminated */
  const char *word;       /* a word accepted in place of a number ... */
  double word_value;      /* ... and the value it stands for */
  double (*fill)(void);   /* owned lists: the entry value when the key is absent */
  int (*check)(const rr_Problem *p, char *msg, size_t len); /* nonzero: wrong */
} Key;

#define KEY(p, k, field) .path = (p), .kind = (k), .off = offsetof(rr_Problem, field)
#define SECTION(p) {.path = (p), .kind = K_SECTION}
#define GT(x) .lo_kind = B_OPEN, .lo = (x)
#define GE(x) .lo_kind = B_CLOSED, .lo = (x)
#define LT(x) .hi_kind = B_OPEN, .hi = (x)
#define LE(x) .hi_kind = B_CLOSED, .hi = (x)

/* enums are stored through an int (memcpy), so they must be int-sized */
_Static_assert(sizeof(rr_NominalType) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_FrictionModel) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_DriveType) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_NominalRates) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_Method) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_LinearSolver) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_TargetPoint) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_PlanMode) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_Objective) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_Terminal) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_PlanGuess) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_Expect) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_LibraryKind) == sizeof(int), "enum size");
_Static_assert(sizeof(rr_Derivatives) == sizeof(int), "enum size");

static const Name NOMINAL_NAMES[] = {{"RPR", RR_NOMINAL_RPR}, {"PPR", RR_NOMINAL_PPR}, {NULL, 0}};
static const Name FRICTION_NAMES[] = {{"viscous", RR_FRICTION_VISCOUS},
                                      {"coulomb", RR_FRICTION_COULOMB},
                                      {"none", RR_FRICTION_NONE},
                                      {NULL, 0}};
static const Name DRIVE_NAMES[] = {{"compliant", RR_DRIVE_COMPLIANT},
                                   {"prescribed", RR_DRIVE_PRESCRIBED},
                                   {NULL, 0}};
static const Name RATES_NAMES[] = {{"zero", RR_RATES_ZERO},
                                   {"momentum-free", RR_RATES_MOMENTUM_FREE},
                                   {NULL, 0}};
static const Name METHOD_NAMES[] = {{"bdf", RR_METHOD_BDF}, {"adams", RR_METHOD_ADAMS}, {NULL, 0}};
static const Name LINSOL_NAMES[] = {{"structured", RR_LINSOL_STRUCTURED},
                                    {"dense", RR_LINSOL_DENSE},
                                    {NULL, 0}};

static const Name POINT_NAMES[] = {{"head", RR_TARGET_HEAD}, {"com", RR_TARGET_COM}, {NULL, 0}};
static const Name MODE_NAMES[] = {{"constant", RR_PLAN_CONSTANT},
                                  {"schedule", RR_PLAN_SCHEDULE},
                                  {NULL, 0}};
static const Name OBJECTIVE_NAMES[] = {{"effort", RR_OBJECTIVE_EFFORT},
                                       {"energy", RR_OBJECTIVE_ENERGY},
                                       {"time", RR_OBJECTIVE_TIME},
                                       {"none", RR_OBJECTIVE_NONE},
                                       {NULL, 0}};
static const Name GUESS_NAMES[] = {{"auto", RR_GUESS_AUTO},
                                   {"map", RR_GUESS_MAP},
                                   {"problem", RR_GUESS_PROBLEM},
                                   {NULL, 0}};
static const Name TERMINAL_NAMES[] = {{"equality", RR_TERMINAL_EQUALITY},
                                      {"box", RR_TERMINAL_BOX},
                                      {NULL, 0}};
static const Name DERIV_NAMES[] = {{"sensitivities", RR_DERIVATIVES_SENSITIVITIES},
                                   {"differences", RR_DERIVATIVES_DIFFERENCES},
                                   {NULL, 0}};
static const Name EXPECT_NAMES[] = {{"reachable", RR_EXPECT_REACHABLE},
                                    {"unreachable", RR_EXPECT_UNREACHABLE},
                                    {NULL, 0}};
static const Name LIBKIND_NAMES[] = {{"none", RR_LIBRARY_NONE},
                                     {"motion", RR_LIBRARY_MOTION},
                                     {"targets", RR_LIBRARY_TARGETS},
                                     {NULL, 0}};

static int check_bounds(const double *b, const char *what, char *msg, size_t len) {
  if (b[0] <= b[1]) return 0;
  snprintf(msg, len, "%s: lower bound %.15g above upper bound %.15g", what, b[0], b[1]);
  return 1;
}
static int check_horizon_bounds(const rr_Problem *p, char *msg, size_t len) {
  return check_bounds(p->plan.horizon_bounds, "[T_min, T_max]", msg, len);
}
static int check_amplitude(const rr_Problem *p, char *msg, size_t len) {
  return check_bounds(p->plan.bounds[0], "[lo, hi]", msg, len);
}
static int check_frequency(const rr_Problem *p, char *msg, size_t len) {
  return check_bounds(p->plan.bounds[1], "[lo, hi]", msg, len);
}
static int check_phase_lag(const rr_Problem *p, char *msg, size_t len) {
  return check_bounds(p->plan.bounds[2], "[lo, hi]", msg, len);
}
static int check_offset(const rr_Problem *p, char *msg, size_t len) {
  return check_bounds(p->plan.bounds[3], "[lo, hi]", msg, len);
}
static int check_solver(const rr_Problem *p, char *msg, size_t len) {
  const char *s = p->solver ? p->solver : "";
  if (!s[0] || strcmp(s, "ipopt") == 0 || (strncmp(s, "nlopt:", 6) == 0 && strlen(s) < 32)) return 0;
  snprintf(msg, len, "unknown solver '%.40s' (ipopt, or nlopt:ALG)", s);
  return 1;
}

static int check_objective(const rr_Problem *p, char *msg, size_t len) {
  if (p->plan.objective != RR_OBJECTIVE_TIME || p->plan.mode == RR_PLAN_CONSTANT) return 0;
  snprintf(msg, len, "time needs plan.mode constant (a schedule's node times move with T)");
  return 1;
}

/* owned lists take their default entry from the library's default model */
static double fill_stiffness(void) { return rr_default_model_def().stiffness[0]; }
static double fill_damping(void) { return rr_default_model_def().damping[0]; }

/* library.grid axes: an absent from/to stands for the problem's own value */
static double axis_base(const rr_Problem *p, int a) {
  const double g[4] = {p->gait.amplitude, p->gait.frequency, p->gait.phase_lag, p->gait.offset};
  return a < RR_AXIS_X ? g[a] : p->target.pose[a - RR_AXIS_X];
}
static void axis_resolved(const rr_Problem *p, int a, double *from, double *to) {
  const rr_LibraryAxis *x = &p->library.axis[a];
  *from = isnan(x->from) ? axis_base(p, a) : x->from;
  *to = isnan(x->to) ? *from : x->to;
}
static int check_axis(const rr_Problem *p, int a, char *msg, size_t len) {
  const rr_LibraryAxis *x = &p->library.axis[a];
  double from, to;
  axis_resolved(p, a, &from, &to);
  if (x->count > 0 && x->step > 0)
    snprintf(msg, len, "give count or step, not both");
  else if (isnan(from) != isnan(to) || (isnan(from) && (x->count > 1 || x->step > 0)))
    snprintf(msg, len, "a free axis (from: free) has that one value: no to, count or step");
  else if (x->step > 0 && to < from)
    snprintf(msg, len, "with a step, to (%.15g) must be >= from (%.15g)", to, from);
  else if (x->count == 1 && !isnan(from) && from != to)
    snprintf(msg, len, "count 1 with from (%.15g) != to (%.15g)", from, to);
  else if (x->count == 0 && x->step == 0 && !isnan(from) && from != to)
    snprintf(msg, len, "a range from %.15g to %.15g needs count or step", from, to);
  else
    return 0;
  return 1;
}
static int check_max_transient(const rr_Problem *p, char *msg, size_t len) {
  if (p->library.max_transient >= p->library.transient) return 0;
  snprintf(msg, len, "must be >= library.transient (%.15g), got %.15g", p->library.transient,
           p->library.max_transient);
  return 1;
}
#define AXIS_CHECK(name, a) \
  static int check_axis_##name(const rr_Problem *p, char *msg, size_t len) { \
    return check_axis(p, a, msg, len);                                       \
  }
AXIS_CHECK(amplitude, RR_AXIS_AMPLITUDE)
AXIS_CHECK(frequency, RR_AXIS_FREQUENCY)
AXIS_CHECK(phase_lag, RR_AXIS_PHASE_LAG)
AXIS_CHECK(offset, RR_AXIS_OFFSET)
AXIS_CHECK(x, RR_AXIS_X)
AXIS_CHECK(y, RR_AXIS_Y)
AXIS_CHECK(phi, RR_AXIS_PHI)

static int check_output_step(const rr_Problem *p, char *msg, size_t len) {
  if (p->sim.output_step <= p->sim.duration) return 0;
  snprintf(msg, len, "must be <= simulation.duration (%.15g), got %.15g", p->sim.duration,
           p->sim.output_step);
  return 1;
}

/* Rows of a section follow the section's row: that order is the order
 * rr_problem_write_yaml writes them in, and the order keys are read in, so
 * robot.links comes before every PER_LINK / PER_JOINT list. */
static const Key SCHEMA[] = {
    {KEY("name", K_STRING, name)},
    {KEY("description", K_STRING, description)},

    SECTION("robot"),
    {KEY("robot.links", K_INT, links), .flags = REQ, GE(2), LE(RR_MAX_LINKS)},
    {KEY("robot.length", K_REALS, length), .flags = REQ | BCAST, .count = PER_LINK, GT(0)},
    {KEY("robot.mass", K_REALS, mass), .flags = REQ | BCAST, .count = PER_LINK, GT(0)},
    {KEY("robot.inertia", K_REALS, inertia), .flags = REQ | BCAST, .count = PER_LINK, GT(0)},

    SECTION("nominal"),
    {KEY("nominal.type", K_ENUM, model.nominal), .names = NOMINAL_NAMES},
    {KEY("nominal.base", K_REALS, model.base), .count = 2, GE(-RR_MAX_COORDINATE),
     LE(RR_MAX_COORDINATE)},
    {KEY("nominal.singular_distance", K_REAL, model.singular_distance), GT(0)},

    SECTION("friction"),
    {KEY("friction.model", K_ENUM, model.friction.model), .names = FRICTION_NAMES},
    {KEY("friction.ct", K_REAL, model.friction.ct), GE(0)},
    {KEY("friction.cn", K_REAL, model.friction.cn), GE(0)},
    {KEY("friction.cr", K_REAL, model.friction.cr), GE(0), .word = "auto", .word_value = -1.0},
    {KEY("friction.mu_t", K_REAL, model.friction.mu_t), GE(0)},
    {KEY("friction.mu_n", K_REAL, model.friction.mu_n), GE(0)},
    {KEY("friction.eps", K_REAL, model.friction.eps), GT(0)},
    {KEY("friction.g", K_REAL, model.friction.g), GE(0)},

    SECTION("drive"),
    {KEY("drive.type", K_ENUM, model.drive), .names = DRIVE_NAMES},
    {KEY("drive.stiffness", K_REALS, stiffness), .flags = BCAST, .count = PER_JOINT, GE(0),
     .fill = fill_stiffness},
    {KEY("drive.damping", K_REALS, damping), .flags = BCAST, .count = PER_JOINT, GE(0),
     .fill = fill_damping},

    SECTION("gait"),
    {KEY("gait.amplitude", K_REAL, gait.amplitude), .flags = REQ},
    {KEY("gait.frequency", K_REAL, gait.frequency), .flags = REQ},
    {KEY("gait.phase_lag", K_REAL, gait.phase_lag), .flags = REQ},
    {KEY("gait.offset", K_REAL, gait.offset)},
    {KEY("gait.phase0", K_REAL, phase0)},

    SECTION("initial"),
    {KEY("initial.head", K_REALS, head), .flags = REQ, .count = 3, GE(-RR_MAX_COORDINATE),
     LE(RR_MAX_COORDINATE)},
    {KEY("initial.nominal_rates", K_ENUM, nominal_rates), .names = RATES_NAMES},

    SECTION("simulation"),
    {KEY("simulation.duration", K_REAL, sim.duration), .flags = REQ, GT(0)},
    {KEY("simulation.output_step", K_REAL, sim.output_step), GT(0), .check = check_output_step},
    {KEY("simulation.rtol", K_REAL, sim.rtol), GE(RR_RTOL_MIN), LE(RR_RTOL_MAX)},
    {KEY("simulation.atol", K_REAL, sim.atol), GE(RR_ATOL_MIN), LE(RR_ATOL_MAX)},
    {KEY("simulation.method", K_ENUM, sim.method), .names = METHOD_NAMES},
    {KEY("simulation.linear_solver", K_ENUM, sim.linear_solver), .names = LINSOL_NAMES},
    {KEY("simulation.max_steps", K_LONG, sim.max_steps), GE(1)},
    {KEY("simulation.max_step", K_REAL, sim.max_step), GE(0)},

    SECTION("target"),
    {KEY("target.pose", K_REALS, target.pose), .count = 3, .word = "free", .word_value = NAN},
    {KEY("target.point", K_ENUM, target.point), .names = POINT_NAMES},
    SECTION("target.tolerance"),
    {KEY("target.tolerance.position", K_REAL, target.tol_position), GT(0)},
    {KEY("target.tolerance.heading", K_REAL, target.tol_heading), GT(0)},

    SECTION("plan"),
    {KEY("plan.horizon", K_REAL, plan.horizon), GT(0)},
    {KEY("plan.horizon_bounds", K_REALS, plan.horizon_bounds), .count = 2, GT(0),
     .check = check_horizon_bounds},
    {KEY("plan.segments", K_INT, plan.segments), GE(1), LE(1000), .word = "auto",
     .word_value = RR_PLAN_SEGMENTS_AUTO},
    {KEY("plan.nodes", K_INT, plan.nodes), GE(0), LE(1000)},
    {KEY("plan.mode", K_ENUM, plan.mode), .names = MODE_NAMES},
    {KEY("plan.objective", K_ENUM, plan.objective), .names = OBJECTIVE_NAMES,
     .check = check_objective},
    {KEY("plan.terminal", K_ENUM, plan.terminal), .names = TERMINAL_NAMES},
    {KEY("plan.guess", K_ENUM, plan.guess), .names = GUESS_NAMES},
    SECTION("plan.bounds"),
    {KEY("plan.bounds.amplitude", K_REALS, plan.bounds[0]), .count = 2, GE(0),
     .check = check_amplitude},
    {KEY("plan.bounds.frequency", K_REALS, plan.bounds[1]), .count = 2, .check = check_frequency},
    {KEY("plan.bounds.phase_lag", K_REALS, plan.bounds[2]), .count = 2, .check = check_phase_lag},
    {KEY("plan.bounds.offset", K_REALS, plan.bounds[3]), .count = 2, .check = check_offset},
    {KEY("plan.joint_limit", K_REAL, plan.joint_limit), GT(0)},
    {KEY("plan.torque_limit", K_REAL, plan.torque_limit), GE(0)},
    {KEY("plan.starts", K_INT, plan.starts), GE(1), LE(256)},
    {KEY("plan.derivative_check", K_BOOL, plan.derivative_check)},
    {KEY("plan.rtol", K_REAL, plan.rtol), GE(RR_RTOL_MIN), LE(RR_RTOL_MAX)},
    {KEY("plan.atol", K_REAL, plan.atol), GE(RR_ATOL_MIN), LE(RR_ATOL_MAX)},
    {KEY("plan.verify_rtol", K_REAL, plan.verify_rtol), GE(RR_RTOL_MIN), LE(RR_RTOL_MAX)},
    {KEY("plan.verify_atol", K_REAL, plan.verify_atol), GE(RR_ATOL_MIN), LE(RR_ATOL_MAX)},
    {KEY("plan.sens_errcon", K_BOOL, plan.sens_errcon)},
    {KEY("plan.derivatives", K_ENUM, plan.derivatives), .names = DERIV_NAMES},
    {KEY("plan.energy_smoothing", K_REAL, plan.energy_smoothing), GT(0)},
    {KEY("plan.threads", K_INT, plan.threads), GE(0), LE(256)},
    {KEY("plan.solver", K_STRING, solver), .check = check_solver},
    {KEY("plan.ipopt", K_OPTIONS, plan.ipopt)},
    SECTION("plan.nlopt"),
    {KEY("plan.nlopt.maxeval", K_LONG, plan.nlopt.maxeval), GE(1)},
    {KEY("plan.nlopt.xtol_rel", K_REAL, plan.nlopt.xtol_rel), GE(0)},
    {KEY("plan.nlopt.ftol_abs", K_REAL, plan.nlopt.ftol_abs), GE(0)},
    {KEY("plan.nlopt.maxtime", K_REAL, plan.nlopt.maxtime), GE(0)},
    {KEY("plan.nlopt.weight_heading", K_REAL, plan.nlopt.weight_heading), GE(0)},
    {KEY("plan.nlopt.weight_objective", K_REAL, plan.nlopt.weight_objective), GE(0)},
    {KEY("plan.nlopt.seed", K_INT, plan.nlopt.seed), GE(0)},

    {KEY("expect", K_ENUM, expect), .names = EXPECT_NAMES},

/* a grid axis: from, to (a number, or `free` where a target component may be),
 * count or step; the check on .count sees the whole axis */
#define AXIS(name, a, w)                                                                     \
  {.path = "library.grid." #name, .kind = K_SECTION, .flags = LIB},                           \
      {KEY("library.grid." #name ".from", K_REAL, library.axis[a].from), .flags = LIB,       \
       .word = (w), .word_value = NAN},                                                     \
      {KEY("library.grid." #name ".to", K_REAL, library.axis[a].to), .flags = LIB,           \
       .word = (w), .word_value = NAN},                                                     \
      {KEY("library.grid." #name ".count", K_INT, library.axis[a].count), .flags = LIB, GE(0), \
       LE(1000000), .check = check_axis_##name},                                            \
      {KEY("library.grid." #name ".step", K_REAL, library.axis[a].step), .flags = LIB, GE(0)}
    {.path = "library", .kind = K_SECTION, .flags = LIB},
    {KEY("library.kind", K_ENUM, library.kind), .flags = LIB, .names = LIBKIND_NAMES},
    {KEY("library.transient", K_REAL, library.transient), .flags = LIB, GE(0), LE(10000)},
    {KEY("library.max_transient", K_REAL, library.max_transient), .flags = LIB, GE(0), LE(10000),
     .check = check_max_transient},
    {KEY("library.settle", K_REAL, library.settle), .flags = LIB, GE(0)},
    {KEY("library.cycles", K_INT, library.cycles), .flags = LIB, GE(1), LE(1000)},
    {.path = "library.grid", .kind = K_SECTION, .flags = LIB},
    AXIS(amplitude, RR_AXIS_AMPLITUDE, NULL),
    AXIS(frequency, RR_AXIS_FREQUENCY, NULL),
    AXIS(phase_lag, RR_AXIS_PHASE_LAG, NULL),
    AXIS(offset, RR_AXIS_OFFSET, NULL),
    AXIS(x, RR_AXIS_X, "free"),
    AXIS(y, RR_AXIS_Y, "free"),
    AXIS(phi, RR_AXIS_PHI, "free"),
#undef AXIS
};

#define NKEYS (sizeof SCHEMA / sizeof SCHEMA[0])
#define PATH_LEN 256 /* longest dotted key path, with an index */
#define TEXT_LEN 128 /* longest scalar read as a number or a name */

static void problem_defaults(rr_Problem *p) {
  rr_ModelDef d = rr_default_model_def();
  p->links = d.nlinks;
  p->model = d;
  p->model.nominal = RR_NOMINAL_PPR; /* no singularity: the default for planning */
  p->model.length = p->model.mass = p->model.inertia = NULL;
  p->model.stiffness = p->model.damping = NULL;
  p->gait = rr_default_gait_params();
  p->phase0 = rr_default_gait_phase0();
  p->nominal_rates = RR_RATES_ZERO;
  p->sim = rr_default_sim_options();
  p->target = rr_default_target();
  p->plan = rr_default_plan_options();
  p->plan.horizon = 0.0; /* absent: simulation.duration (resolved after reading) */
  p->expect = RR_EXPECT_REACHABLE;
  p->library.kind = RR_LIBRARY_NONE;
  p->library.transient = 2.0;
  p->library.max_transient = 50.0;
  p->library.settle = 1e-4;
  p->library.cycles = 3;
  for (int a = 0; a < RR_NAXES; a++) {
    p->library.axis[a].from = p->library.axis[a].to = NAN; /* absent: the problem's value */
    p->library.axis[a].step = 0.0;
    p->library.axis[a].count = 0;
  }
}

/* ---- schema look-ups ------------------------------------------------------- */

static int find_key(const char *path) {
  for (size_t i = 0; i < NKEYS; i++)
    if (strcmp(SCHEMA[i].path, path) == 0) return (int)i;
  return -1;
}

/* length of the parent section's path ("robot" in "robot.links"; 0 at the top) */
static size_t parent_len(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot ? (size_t)(dot - path) : 0;
}

static const char *last_name(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot ? dot + 1 : path;
}

static int is_child(const Key *k, const char *section) {
  size_t n = strlen(section);
  return parent_len(k->path) == n && strncmp(k->path, section, n) == 0;
}

static int depth(const char *path) {
  int d = 0;
  for (; *path; path++) d += *path == '.';
  return d;
}

static int per_n(const Key *k) { return k->kind == K_REALS && k->count < 0; }

static void *field(rr_Problem *p, const Key *k) { return (char *)p + k->off; }
static const void *cfield(const rr_Problem *p, const Key *k) {
  return (const char *)p + k->off;
}

/* entries of a list key for a robot of p->links links */
static int list_count(const Key *k, const rr_Problem *p) {
  return k->count == PER_LINK ? p->links : k->count == PER_JOINT ? p->links - 1 : k->count;
}

/* out = section.name; 0 if it does not fit (then no key has that path) */
static int join_path(char *out, size_t len, const char *section, const char *name) {
  int n = snprintf(out, len, "%s%s%s", section, *section ? "." : "", name);
  return n >= 0 && (size_t)n < len;
}

/* optimal string alignment distance (a transposition counts as one edit) */
static int edit_distance(const char *a, const char *b) {
  enum { M = 48 };
  size_t n = strlen(a), m = strlen(b);
  if (n >= M || m >= M) return M;
  int d[M][M];
  for (size_t i = 0; i <= n; i++) d[i][0] = (int)i;
  for (size_t j = 0; j <= m; j++) d[0][j] = (int)j;
  for (size_t i = 1; i <= n; i++)
    for (size_t j = 1; j <= m; j++) {
      int sub = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
      int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
      int best = sub < del ? sub : del;
      best = best < ins ? best : ins;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
          d[i - 2][j - 2] + 1 < best)
        best = d[i - 2][j - 2] + 1;
      d[i][j] = best;
    }
  return d[n][m];
}

/* "unknown key 'lenght' (did you mean 'length'?)", or the keys allowed there */
static void unknown_key_text(const char *section, const char *name, char *msg, size_t len) {
  const char *best = NULL;
  int bestd = 3;
  for (size_t i = 0; i < NKEYS; i++) {
    if (!is_child(&SCHEMA[i], section)) continue;
    int d = edit_distance(name, last_name(SCHEMA[i].path));
    if (d < bestd && (size_t)d < strlen(name)) {
      bestd = d;
      best = last_name(SCHEMA[i].path);
    }
  }
  if (best) {
    snprintf(msg, len, "unknown key '%s' (did you mean '%s'?)", name, best);
    return;
  }
  int n = snprintf(msg, len, "unknown key '%s' (expected one of:", name);
  const char *sep = " ";
  for (size_t i = 0; i < NKEYS && n > 0 && (size_t)n < len; i++) {
    if (!is_child(&SCHEMA[i], section)) continue;
    n += snprintf(msg + n, len - (size_t)n, "%s%s", sep, last_name(SCHEMA[i].path));
    sep = ", ";
  }
  if (n > 0 && (size_t)n < len) snprintf(msg + n, len - (size_t)n, ")");
}

/* ---- the loader and its diagnostics ---------------------------------------- */

typedef struct Origin {
  const char *text; /* an override, as given after --set */
} Origin;

typedef struct Loader {
  const char *path;            /* the file, for messages */
  rr_ProblemError *err;        /* may be NULL */
  char *text;                  /* (len + 1) the file's contents */
  size_t len;
  struct fy_diag *diag;        /* collects libfyaml's errors */
  struct fy_parser *parser;
  struct fy_document *doc;
  struct fy_node *root;
  struct fy_node *value[NKEYS]; /* value node of each key in the document */
  struct fy_node *keyn[NKEYS];  /* its key node; NULL: the key is absent */
  Origin *origin;              /* (noverrides); node meta points here */
  rr_Problem *p;
} Loader;

/* what a message is about: an override, or a place in the file (line 0: none) */
typedef struct Where {
  const Origin *origin;
  int line, column;
} Where;

static const Where NOWHERE = {NULL, 0, 0};

static rr_Status vreport(Loader *L, rr_Status st, Where w, const char *key, const char *fmt,
                         va_list ap) {
  if (!L->err) return st;
  char msg[400], at[160];
  vsnprintf(msg, sizeof msg, fmt, ap);
  if (w.origin)
    snprintf(at, sizeof at, "--set %s", w.origin->text);
  else if (w.line > 0)
    snprintf(at, sizeof at, "%s:%d:%d", L->path, w.line, w.column);
  else
    snprintf(at, sizeof at, "%s", L->path);
  /* a message too long for the buffer is cut, not an error */
  if (snprintf(L->err->message, sizeof L->err->message, "%s: %s%s%s", at, key, *key ? ": " : "",
               msg) < 0)
    L->err->message[0] = '\0';
  if (snprintf(L->err->key, sizeof L->err->key, "%s", key) < 0) L->err->key[0] = '\0';
  L->err->line = w.origin ? 0 : w.line;
  L->err->column = w.origin ? 0 : w.column;
  return st;
}

/* Fill the error message (if asked for one) and return st. */
static PRINTF_LIKE(5, 6) rr_Status report(Loader *L, rr_Status st, Where w, const char *key,
                                          const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vreport(L, st, w, key, fmt, ap);
  va_end(ap);
  return st;
}

static Where locate(struct fy_node *n, struct fy_node *fb);

/* An input error at node n (or, if n has no position, at fb). */
static PRINTF_LIKE(5, 6) rr_Status fail_at(Loader *L, struct fy_node *n, struct fy_node *fb,
                                           const char *key, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vreport(L, RR_ERR_INPUT, L->err ? locate(n, fb) : NOWHERE, key, fmt, ap);
  va_end(ap);
  return RR_ERR_INPUT;
}

static rr_Status no_memory(Loader *L) {
  return report(L, RR_ERR_MEMORY, NOWHERE, "", "out of memory");
}

static void diag_sink(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  (void)diag;
  (void)user;
  (void)buf;
  (void)len;
}

/* A diagnostic object that collects errors and prints nothing. */
static struct fy_diag *quiet_diag(void) {
  struct fy_diag_cfg cfg;
  fy_diag_cfg_default(&cfg);
  cfg.fp = NULL;
  cfg.output_fn = diag_sink;
  cfg.user = NULL;
  cfg.colorize = false;
  struct fy_diag *d = fy_diag_create(&cfg);
  if (d) fy_diag_set_collect_errors(d, true);
  return d;
}

/* the index-th collected error (0: the first), or NULL */
static struct fy_diag_error *diag_error(struct fy_diag *d, int index) {
  void *it = NULL;
  struct fy_diag_error *e;
  while ((e = fy_diag_errors_iterate(d, &it)))
    if (index-- == 0) return e;
  return NULL;
}

static int diag_count(struct fy_diag *d) {
  void *it = NULL;
  int n = 0;
  while (fy_diag_errors_iterate(d, &it)) n++;
  return n;
}

/* The 1-based start of a node. Scalars carry a token; for collections the
 * public API's only route to a position is a node report, so one is made
 * into a throw-away collecting diag; failing that, the first child's. */
static const Origin *origin_of(struct fy_node *n);

static int position(struct fy_node *n, int *line, int *column) {
  if (!n) return 0;
  if (fy_node_is_scalar(n)) {
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    if (!m) return 0;
    /* a quoted scalar's token starts after its opening quote */
    int quoted = fy_node_get_style(n) == FYNS_SINGLE_QUOTED ||
                 fy_node_get_style(n) == FYNS_DOUBLE_QUOTED;
    *line = m->line + 1;
    *column = m->column + (quoted && m->column > 0 ? 0 : 1);
    return 1;
  }
  /* a mapping an override appended to spans two inputs, and libfyaml's
   * report on it can crash (a null key first and a --set after it: found by
   * fuzz_problem): such a mapping is placed by its first key instead */
  int mixed = 0;
  if (fy_node_is_mapping(n)) {
    void *pit = NULL;
    struct fy_node_pair *pp;
    while (!mixed && (pp = fy_node_mapping_iterate(n, &pit)))
      mixed = origin_of(fy_node_pair_key(pp)) || origin_of(fy_node_pair_value(pp));
  }
  struct fy_diag *d = mixed ? NULL : quiet_diag();
  struct fy_diag_error *e = NULL;
  if (d) {
    fy_diag_node_report(d, n, FYET_ERROR, "%s", "position");
    e = diag_error(d, 0);
    if (e && e->line > 0) {
      *line = e->line;
      *column = e->column;
    }
  }
  int found = e && e->line > 0;
  if (d) fy_diag_destroy(d);
  if (found) return 1;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr = fy_node_mapping_iterate(n, &it);
    return pr && position(fy_node_pair_key(pr), line, column);
  }
  return fy_node_is_sequence(n) && position(fy_node_sequence_iterate(n, &it), line, column);
}

/* the override a node came from, if any: it or an ancestor carries the meta */
static const Origin *origin_of(struct fy_node *n) {
  for (; n; n = fy_node_get_parent(n)) {
    void *m = fy_node_get_meta(n);
    if (m) return m;
  }
  return NULL;
}

/* where node n is (fallback: where fb is, e.g. the key of an empty value) */
static Where locate(struct fy_node *n, struct fy_node *fb) {
  Where w = NOWHERE;
  w.origin = origin_of(n ? n : fb);
  if (!w.origin && !position(n, &w.line, &w.column)) {
    w.origin = origin_of(fb);
    if (!w.origin && !position(fb, &w.line, &w.column)) w.line = 0;
  }
  return w;
}

/* where key i is, or the nearest enclosing mapping that is there */
static Where locate_key(const Loader *L, size_t i) {
  if (L->keyn[i]) return locate(L->value[i], L->keyn[i]);
  char parent[PATH_LEN];
  snprintf(parent, sizeof parent, "%s", SCHEMA[i].path);
  for (;;) {
    parent[parent_len(parent)] = '\0';
    if (!*parent) return locate(L->root, NULL);
    int j = find_key(parent);
    if (j >= 0 && L->keyn[j]) return locate(L->value[j], L->keyn[j]);
  }
}

/* ---- scalars --------------------------------------------------------------- */

static char *dup_text(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (!d) return NULL;
  memcpy(d, s, n);
  d[n] = '\0';
  return d;
}

static int is_plain(struct fy_node *n) { return fy_node_get_style(n) == FYNS_PLAIN; }

/* YAML 1.2 core schema null: no value, ~, null */
static int is_null(struct fy_node *n) {
  if (!n || fy_node_is_null(n)) return 1;
  if (!fy_node_is_scalar(n) || !is_plain(n)) return 0;
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len == 0) return 1;
  const char *names[] = {"~", "null", "Null", "NULL"};
  for (int i = 0; i < 4; i++)
    if (len == strlen(names[i]) && memcmp(s, names[i], len) == 0) return 1;
  return 0;
}

/* The text of a non-null scalar, NUL-terminated into buf; 0 if n is not one
 * or does not fit. */
static int scalar_text(struct fy_node *n, char *buf, size_t size) {
  if (!n || !fy_node_is_scalar(n) || is_null(n)) return 0;
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  if (!s || len >= size || memchr(s, '\0', len)) return 0;
  memcpy(buf, s, len);
  buf[len] = '\0';
  return 1;
}

static int digits(const char **s) {
  int n = 0;
  for (; **s >= '0' && **s <= '9'; (*s)++) n++;
  return n;
}

/* YAML 1.2 core int: [-+]?[0-9]+ */
static int is_integer_text(const char *s) {
  if (*s == '-' || *s == '+') s++;
  return digits(&s) > 0 && *s == '\0';
}

/* YAML 1.2 core float: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? */
static int is_number_text(const char *s) {
  if (*s == '-' || *s == '+') s++;
  int n = digits(&s);
  if (*s == '.') {
    s++;
    n += digits(&s);
  }
  if (n == 0) return 0;
  if (*s == 'e' || *s == 'E') {
    s++;
    if (*s == '-' || *s == '+') s++;
    if (digits(&s) == 0) return 0;
  }
  return *s == '\0';
}

/* YAML 1.2 core .inf and .nan */
static int is_nonfinite_text(const char *s) {
  const char *inf[] = {".inf", ".Inf", ".INF"}, *nan[] = {".nan", ".NaN", ".NAN"};
  const char *t = (*s == '-' || *s == '+') ? s + 1 : s;
  for (int i = 0; i < 3; i++)
    if (strcmp(t, inf[i]) == 0 || strcmp(s, nan[i]) == 0) return 1;
  return 0;
}

/* strtod in any locale: the file's decimal point is always '.' */
static double parse_double(const char *text) {
  char buf[TEXT_LEN];
  snprintf(buf, sizeof buf, "%s", text);
  const char *dp = localeconv()->decimal_point;
  if (dp && dp[0] && dp[0] != '.' && !dp[1])
    for (char *c = buf; *c; c++)
      if (*c == '.') *c = dp[0];
  return strtod(buf, NULL);
}

/* "null", "a list", "a mapping", 2.5, 'abc', the string "5" */
static const char *describe(struct fy_node *n, char *buf, size_t size) {
  char text[TEXT_LEN];
  if (is_null(n)) return "null";
  if (fy_node_is_sequence(n)) return "a list";
  if (fy_node_is_mapping(n)) return "a mapping";
  if (!scalar_text(n, text, sizeof text)) return "a long string";
  if (!is_plain(n))
    snprintf(buf, size, "the string \"%.60s\"", text);
  else if (is_number_text(text) || is_nonfinite_text(text))
    snprintf(buf, size, "%.60s", text);
  else
    snprintf(buf, size, "'%.60s'", text);
  return buf;
}

/* "must be > 0", "must be in [1e-15, 1)" */
static void range_text(const Key *k, char *buf, size_t size) {
  if (k->lo_kind && k->hi_kind)
    snprintf(buf, size, "must be in %c%.15g, %.15g%c", k->lo_kind == B_OPEN ? '(' : '[', k->lo,
             k->hi, k->hi_kind == B_OPEN ? ')' : ']');
  else if (k->lo_kind)
    snprintf(buf, size, "must be %s %.15g", k->lo_kind == B_OPEN ? ">" : ">=", k->lo);
  else
    snprintf(buf, size, "must be %s %.15g", k->hi_kind == B_OPEN ? "<" : "<=", k->hi);
}

static int in_range(const Key *k, double v) {
  if (k->lo_kind == B_OPEN && !(v > k->lo)) return 0;
  if (k->lo_kind == B_CLOSED && !(v >= k->lo)) return 0;
  if (k->hi_kind == B_OPEN && !(v < k->hi)) return 0;
  if (k->hi_kind == B_CLOSED && !(v <= k->hi)) return 0;
  return 1;
}

static rr_Status check_range(Loader *L, const Key *k, double v, const char *text,
                             struct fy_node *n, struct fy_node *fb, const char *path) {
  if (in_range(k, v)) return RR_OK;
  char must[96];
  range_text(k, must, sizeof must);
  return fail_at(L, n, fb, path, "%s, got %s", must, text);
}

/* A number (or the key's word) at node n; path names it in messages. */
static rr_Status read_number(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                             const char *path, double *out) {
  char text[TEXT_LEN], got[96], what[48];
  int ok = scalar_text(n, text, sizeof text);
  if (ok && k->word && strcmp(text, k->word) == 0) {
    *out = k->word_value;
    return RR_OK;
  }
  if (ok && is_plain(n) && is_nonfinite_text(text))
    return fail_at(L, n, fb, path, "not a finite number: %s", text);
  if (!ok || !is_plain(n) || !is_number_text(text)) {
    snprintf(what, sizeof what, "a number%s%s%s", k->word ? " or '" : "",
             k->word ? k->word : "", k->word ? "'" : "");
    return fail_at(L, n, fb, path, "expected %s, got %s", what, describe(n, got, sizeof got));
  }
  double v = parse_double(text);
  if (!isfinite(v))
    return fail_at(L, n, fb, path, "not a finite number: %s is out of range of a double", text);
  *out = v;
  return check_range(L, k, v, text, n, fb, path);
}

static rr_Status read_integer(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                              long min, long max, long *out) {
  char text[TEXT_LEN], got[96];
  if (!scalar_text(n, text, sizeof text) || !is_plain(n) || !is_integer_text(text))
    return fail_at(L, n, fb, k->path, "expected an integer, got %s", describe(n, got, sizeof got));
  errno = 0;
  long v = strtol(text, NULL, 10);
  if (errno == ERANGE || v < min || v > max)
    return fail_at(L, n, fb, k->path, "integer out of range: %s", text);
  *out = v;
  return check_range(L, k, (double)v, text, n, fb, k->path);
}

/* "RPR or PPR", "viscous, coulomb or none" */
static void names_text(const Name *names, char *buf, size_t size) {
  size_t len = 0;
  buf[0] = '\0';
  for (const Name *e = names; e->name && len < size; e++) {
    int n = snprintf(buf + len, size - len, "%s%s", e == names ? "" : e[1].name ? ", " : " or ",
                     e->name);
    if (n < 0) return;
    len += (size_t)n;
  }
}

static rr_Status read_enum(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                           int *out) {
  char text[TEXT_LEN], got[96], allowed[160];
  names_text(k->names, allowed, sizeof allowed);
  if (!scalar_text(n, text, sizeof text))
    return fail_at(L, n, fb, k->path, "expected %s, got %s", allowed, describe(n, got, sizeof got));
  for (const Name *e = k->names; e->name; e++)
    if (strcmp(text, e->name) == 0) {
      *out = e->value;
      return RR_OK;
    }
  return fail_at(L, n, fb, k->path, "unknown value '%.60s' (expected %s)", text, allowed);
}

static rr_Status read_string(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                             char **out) {
  char got[96];
  size_t len = 0;
  const char *s = (n && fy_node_is_scalar(n) && !is_null(n)) ? fy_node_get_scalar(n, &len) : NULL;
  if (!s) return fail_at(L, n, fb, k->path, "expected a string, got %s", describe(n, got, sizeof got));
  *out = dup_text(s, len);
  return *out ? RR_OK : no_memory(L);
}

static rr_Status read_bool(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                           int *out) {
  static const char *yes[] = {"true", "True", "TRUE"}, *no[] = {"false", "False", "FALSE"};
  char text[TEXT_LEN], got[96];
  if (scalar_text(n, text, sizeof text) && is_plain(n))
    for (int i = 0; i < 3; i++) {
      if (strcmp(text, yes[i]) == 0) return (*out = 1, RR_OK);
      if (strcmp(text, no[i]) == 0) return (*out = 0, RR_OK);
    }
  return fail_at(L, n, fb, k->path, "expected true or false, got %s", describe(n, got, sizeof got));
}

/* A free-form mapping of solver options: each value an integer, a number or
 * a word, kept as given for the solver to judge. */
static rr_Status read_options(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                              rr_SolverOptions *out) {
  char got[96], path[PATH_LEN], text[TEXT_LEN];
  out->n = 0;
  out->items = NULL;
  if (is_null(n)) return RR_OK;
  if (!fy_node_is_mapping(n))
    return fail_at(L, n, fb, k->path, "expected a mapping of solver options, got %s",
                   describe(n, got, sizeof got));
  int m = fy_node_mapping_item_count(n);
  out->items = calloc((size_t)(m > 0 ? m : 1), sizeof(rr_SolverOption));
  if (!out->items) return no_memory(L);
  void *it = NULL;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(n, &it))) {
    struct fy_node *kn = fy_node_pair_key(pr), *v = fy_node_pair_value(pr);
    rr_SolverOption *o = &out->items[out->n];
    if (!scalar_text(kn, o->name, sizeof o->name))
      return fail_at(L, kn, n, k->path, "option names must be short words, got %s",
                     describe(kn, got, sizeof got));
    snprintf(path, sizeof path, "%s.%s", k->path, o->name);
    if (!scalar_text(v, text, sizeof text) || strlen(text) >= sizeof o->string)
      return fail_at(L, v, kn, path, "expected a number or a word, got %s",
                     describe(v, got, sizeof got));
    if (is_plain(v) && is_nonfinite_text(text))
      return fail_at(L, v, kn, path, "not a finite number: %s", text);
    if (is_plain(v) && is_integer_text(text)) {
      errno = 0;
      o->integer = strtol(text, NULL, 10);
      if (errno == ERANGE) return fail_at(L, v, kn, path, "integer out of range: %s", text);
      o->type = RR_OPT_INTEGER;
    } else if (is_plain(v) && is_number_text(text)) {
      o->number = parse_double(text);
      if (!isfinite(o->number)) return fail_at(L, v, kn, path, "not a finite number: %s", text);
      o->type = RR_OPT_NUMBER;
    } else {
      memcpy(o->string, text, strlen(text) + 1); /* fits: checked above */
      o->type = RR_OPT_STRING;
    }
    out->n++;
  }
  return RR_OK;
}

/* ---- lists ----------------------------------------------------------------- */

/* "3 values", "9 values, one per link (robot.links = 9)" */
static void count_text(const Key *k, int count, char *buf, size_t size) {
  if (k->count == PER_LINK)
    snprintf(buf, size, "%d values, one per link (robot.links = %d)", count, count);
  else if (k->count == PER_JOINT)
    snprintf(buf, size, "%d values, one per joint (robot.links - 1 = %d)", count, count);
  else
    snprintf(buf, size, "%d values", count);
}

static rr_Status read_list(Loader *L, const Key *k, struct fy_node *n, struct fy_node *fb,
                           double *dst, int count) {
  char want[96], got[96], path[PATH_LEN];
  count_text(k, count, want, sizeof want);
  if (n && fy_node_is_sequence(n)) {
    int m = fy_node_sequence_item_count(n);
    if (m != count) return fail_at(L, n, fb, k->path, "expected %s, got %d", want, m);
    void *it = NULL;
    struct fy_node *item;
    for (int j = 0; (item = fy_node_sequence_iterate(n, &it)); j++) {
      snprintf(path, sizeof path, "%s[%d]", k->path, j);
      rr_Status st = read_number(L, k, item, n, path, &dst[j]);
      if (st) return st;
    }
    return RR_OK;
  }
  if ((k->flags & BCAST) && n && fy_node_is_scalar(n) && !is_null(n)) {
    double v = 0;
    rr_Status st = read_number(L, k, n, fb, k->path, &v);
    for (int j = 0; j < count && !st; j++) dst[j] = v;
    return st;
  }
  return fail_at(L, n, fb, k->path, "expected %s%s, got %s",
                 (k->flags & BCAST) ? "a number or a list of " : "a list of ", want,
                 describe(n, got, sizeof got));
}

/* an owned per-link or per-joint array, allocated here */
static rr_Status read_owned_list(Loader *L, const Key *k, struct fy_node *n, struct fy_node *kn) {
  int count = list_count(k, L->p);
  double **slot = field(L->p, k);
  *slot = calloc((size_t)(count > 0 ? count : 1), sizeof(double));
  if (!*slot) return no_memory(L);
  if (kn) return read_list(L, k, n, kn, *slot, count);
  double v = k->fill ? k->fill() : 0.0;
  for (int j = 0; j < count; j++) (*slot)[j] = v;
  return RR_OK;
}

/* ---- reading every key ------------------------------------------------------ */

/* Key k from value node n (key node kn; both NULL when the key is absent). */
static rr_Status read_key(Loader *L, const Key *k, struct fy_node *n, struct fy_node *kn) {
  void *dst = field(L->p, k);
  long v = 0;
  int e = 0;
  char text[TEXT_LEN];
  rr_Status st = RR_OK;
  if (!kn && (k->flags & REQ))
    return report(L, RR_ERR_INPUT, locate_key(L, (size_t)(k - SCHEMA)), k->path,
                  "required key is missing");
  if (per_n(k)) return read_owned_list(L, k, n, kn);
  if (!kn) {
    /* absent: the default stays; strings are never NULL */
    if (k->kind != K_STRING) return RR_OK;
    *(char **)dst = dup_text("", 0);
    return *(char **)dst ? RR_OK : no_memory(L);
  }
  switch (k->kind) {
    case K_SECTION: return RR_OK;
    case K_INT:
      if (k->word && scalar_text(n, text, sizeof text) && is_plain(n) && !strcmp(text, k->word)) {
        *(int *)dst = (int)k->word_value; /* plan.segments: auto */
        return RR_OK;
      }
      st = read_integer(L, k, n, kn, INT_MIN, INT_MAX, &v);
      if (!st) *(int *)dst = (int)v;
      return st;
    case K_LONG:
      st = read_integer(L, k, n, kn, LONG_MIN, LONG_MAX, &v);
      if (!st) *(long *)dst = v;
      return st;
    case K_REAL: return read_number(L, k, n, kn, k->path, dst);
    case K_REALS: return read_list(L, k, n, kn, dst, k->count);
    case K_ENUM:
      st = read_enum(L, k, n, kn, &e);
      if (!st) memcpy(dst, &e, sizeof e);
      return st;
    case K_STRING: return read_string(L, k, n, kn, dst);
    case K_BOOL: return read_bool(L, k, n, kn, dst);
    case K_OPTIONS: return read_options(L, k, n, kn, dst);
  }
  return RR_OK;
}

/* Every key in table order (so robot.links is known before the lists it
 * sizes), then the checks that involve several keys. */
static rr_Status read_all(Loader *L) {
  for (size_t i = 0; i < NKEYS; i++) {
    rr_Status st = read_key(L, &SCHEMA[i], L->value[i], L->keyn[i]);
    if (st) return st;
  }
  char msg[256];
  for (size_t i = 0; i < NKEYS; i++)
    if (SCHEMA[i].check && SCHEMA[i].check(L->p, msg, sizeof msg))
      return report(L, RR_ERR_INPUT, locate_key(L, i), SCHEMA[i].path, "%s%s", msg,
                    L->keyn[i] ? "" : " (the default)");
  return RR_OK;
}

static void link_model(rr_Problem *p) {
  if (!(p->plan.horizon > 0)) p->plan.horizon = p->sim.duration;
  if (p->solver && !p->solver[0]) {
    free(p->solver);
    p->solver = dup_text("ipopt", 5);
  }
  snprintf(p->plan.solver, sizeof p->plan.solver, "%s", p->solver ? p->solver : "ipopt");
  p->model.nlinks = p->links;
  p->model.length = p->length;
  p->model.mass = p->mass;
  p->model.inertia = p->inertia;
  p->model.stiffness = p->stiffness;
  p->model.damping = p->damping;
  for (int a = 0; a < RR_NAXES; a++)
    axis_resolved(p, a, &p->library.axis[a].from, &p->library.axis[a].to);
}

/* A library check's message, "KEY: reason" when it names a key: reported at
 * that key's line and column (or its override), else at the file. */
static rr_Status report_check(Loader *L, const char *fallback_key, const char *msg) {
  const char *colon = strstr(msg, ": ");
  if (colon && (size_t)(colon - msg) < PATH_LEN) {
    char key[PATH_LEN];
    snprintf(key, sizeof key, "%.*s", (int)(colon - msg), msg);
    int i = find_key(key);
    if (i >= 0 && SCHEMA[i].kind != K_SECTION)
      return report(L, RR_ERR_INPUT, locate_key(L, (size_t)i), SCHEMA[i].path, "%s%s", colon + 2,
                    L->keyn[i] ? "" : " (the default)");
  }
  return report(L, RR_ERR_INPUT, NOWHERE, fallback_key, "%s", msg);
}

/* The library's own checks, so that nothing the schema missed slips through. */
static rr_Status library_checks(Loader *L) {
  char msg[256] = "";
  rr_Model *m = rr_model_create(&L->p->model, msg, (int)sizeof msg);
  if (!m) return report(L, RR_ERR_INPUT, NOWHERE, "", "model: %s", msg);
  rr_model_destroy(m);
  if (rr_sim_options_check(&L->p->sim, msg, (int)sizeof msg) != RR_OK)
    return report_check(L, "", msg);
  if (rr_plan_options_check(&L->p->plan, NULL, msg, (int)sizeof msg) != RR_OK)
    return report_check(L, "plan", msg);
  rr_Gait g;
  rr_problem_gait(L->p, &g);
  if (rr_gait_check(&g, msg, (int)sizeof msg) != RR_OK) return report_check(L, "", msg);
  char key[64] = "library";
  if (L->p->library.kind != RR_LIBRARY_NONE &&
      rr_library_spec_check(L->p, key, sizeof key, msg, (int)sizeof msg) != RR_OK) {
    int i = find_key(key);
    return report(L, RR_ERR_INPUT, i >= 0 ? locate_key(L, (size_t)i) : NOWHERE, key, "%s", msg);
  }
  return RR_OK;
}

/* ---- the document ---------------------------------------------------------- */

static rr_Status read_file(Loader *L) {
  FILE *f = fopen(L->path, "rb");
  if (!f) return report(L, RR_ERR_IO, NOWHERE, "", "cannot open: %s", strerror(errno));
  size_t cap = 4096;
  int error = 0;
  L->text = malloc(cap);
  while (L->text) {
    errno = 0;
    size_t n = fread(L->text + L->len, 1, cap - L->len - 1, f);
    L->len += n;
    if (n == 0) {
      error = ferror(f) ? (errno ? errno : EIO) : 0;
      break;
    }
    char *t = L->len + 1 < cap ? L->text : realloc(L->text, cap *= 2);
    if (!t) free(L->text);
    L->text = t;
  }
  fclose(f);
  if (!L->text) return no_memory(L);
  if (error) return report(L, RR_ERR_IO, NOWHERE, "", "cannot read: %s", strerror(error));
  L->text[L->len] = '\0';
  return RR_OK;
}

/* One UTF-8 character at s (avail bytes): its length, or 0 when the bytes
 * are not UTF-8 (overlong forms and surrogates included). */
static size_t utf8_char(const unsigned char *s, size_t avail, unsigned long *cp) {
  unsigned long v, min;
  size_t n;
  if (s[0] < 0x80) {
    *cp = s[0];
    return 1;
  }
  if (s[0] >= 0xC2 && s[0] <= 0xDF) n = 2, v = s[0] & 0x1Fu, min = 0x80;
  else if (s[0] >= 0xE0 && s[0] <= 0xEF) n = 3, v = s[0] & 0x0Fu, min = 0x800;
  else if (s[0] >= 0xF0 && s[0] <= 0xF4) n = 4, v = s[0] & 0x07u, min = 0x10000;
  else return 0;
  if (avail < n) return 0;
  for (size_t k = 1; k < n; k++) {
    if ((s[k] & 0xC0) != 0x80) return 0;
    v = v << 6 | (s[k] & 0x3Fu);
  }
  if (v < min || v > 0x10FFFF || (v >= 0xD800 && v <= 0xDFFF)) return 0;
  *cp = v;
  return n;
}

/* YAML 1.2's c-printable: tab, line breaks, and no other control characters */
static int printable(unsigned long c) {
  return c == 0x09 || c == 0x0A || c == 0x0D || (c >= 0x20 && c <= 0x7E) || c == 0x85 ||
         (c >= 0xA0 && c <= 0xD7FF) || (c >= 0xE000 && c <= 0xFFFD) || c >= 0x10000;
}

/* A YAML stream is printable Unicode in UTF-8. Checked before libfyaml sees
 * the text: it loops forever on some invalid UTF-8 (in a directive), and
 * skips other bytes to report an empty document. 0, or the 1-based place
 * of the first bad character in *line, *col and a reason in msg. */
static int check_text(const char *text, size_t len, int *line, int *col, char *msg, size_t size) {
  const unsigned char *s = (const unsigned char *)text;
  *line = *col = 1;
  for (size_t i = 0; i < len;) {
    unsigned long c = 0;
    size_t n = utf8_char(s + i, len - i, &c);
    if (n == 0) {
      snprintf(msg, size, "byte 0x%02x is not UTF-8 (not a text file?)", s[i]);
      return 1;
    }
    if (!printable(c)) {
      snprintf(msg, size, "control character U+%04lX is not allowed in YAML (not a text file?)", c);
      return 1;
    }
    if (c == '\n') *line += 1, *col = 1;
    else *col += 1;
    i += n;
  }
  return 0;
}

static rr_Status syntax_error(Loader *L, struct fy_diag_error *e) {
  Where w = {NULL, e->line, e->column};
  return report(L, RR_ERR_INPUT, w, "", "YAML syntax error: %s", e->msg ? e->msg : "?");
}

/* Duplicate keys anywhere under node n (at key path `path`). */
static rr_Status duplicates(Loader *L, struct fy_node *n, const char *path) {
  char name[PATH_LEN], prev[PATH_LEN], sub[PATH_LEN];
  void *it = NULL;
  if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    for (int j = 0; (item = fy_node_sequence_iterate(n, &it)); j++) {
      snprintf(sub, sizeof sub, "%s[%d]", path, j);
      rr_Status st = duplicates(L, item, sub);
      if (st) return st;
    }
    return RR_OK;
  }
  if (!fy_node_is_mapping(n)) return RR_OK;
  struct fy_node_pair *pr;
  while ((pr = fy_node_mapping_iterate(n, &it))) {
    struct fy_node *kn = fy_node_pair_key(pr);
    int known = scalar_text(kn, name, sizeof name);
    void *it2 = NULL;
    struct fy_node_pair *q;
    while (known && (q = fy_node_mapping_iterate(n, &it2)) != pr)
      if (scalar_text(fy_node_pair_key(q), prev, sizeof prev) && strcmp(prev, name) == 0) {
        if (!join_path(sub, sizeof sub, path, name)) snprintf(sub, sizeof sub, "%s", name);
        return fail_at(L, kn, n, sub, "duplicate key (first given at line %d)",
                       locate(fy_node_pair_key(q), NULL).line);
      }
    if (!join_path(sub, sizeof sub, path, known ? name : "?")) snprintf(sub, sizeof sub, "...");
    rr_Status st = duplicates(L, fy_node_pair_value(pr), sub);
    if (st) return st;
  }
  return RR_OK;
}

/* ---- alias expansion ---------------------------------------------------- */

/* Aliases are resolved into copies, so ten nested lists of ten aliases each
 * (a "billion laughs") would take all memory; the expanded size is counted
 * first, each anchored node once. A problem file has a few thousand nodes
 * (a 1000-link robot with every list written out: about 6000). */
enum { MAX_EXPANDED_NODES = 100000, MAX_ANCHORS = 4096 };

typedef struct Anchored {
  struct fy_node *node;
  double size; /* nodes once expanded; -1 while being counted (a cycle) */
} Anchored;

typedef struct Expansion {
  Anchored memo[MAX_ANCHORS];
  int n;
  struct fy_document *doc;
} Expansion;

/* Two anchors of one name: YAML lets the later shadow the earlier for the
 * aliases after it, which the expansion bound below (it finds an alias's
 * node by name) would miscount, so that a document it passes could still
 * expand exponentially (found by fuzz_problem). A problem file has no use
 * for shadowed anchors: they are refused. */
static rr_Status duplicate_anchors(Loader *L) {
  void *it = NULL;
  struct fy_anchor *a;
  int count = 0;
  while ((a = fy_document_anchor_iterate(L->doc, &it))) {
    if (++count > MAX_ANCHORS)
      return fail_at(L, fy_anchor_node(a), NULL, "", "more than %d anchors", MAX_ANCHORS);
    size_t la = 0;
    const char *ta = fy_anchor_get_text(a, &la);
    void *jt = NULL;
    struct fy_anchor *b;
    while (ta && (b = fy_document_anchor_iterate(L->doc, &jt)) && b != a) {
      size_t lb = 0;
      const char *tb = fy_anchor_get_text(b, &lb);
      if (tb && la == lb && memcmp(ta, tb, la) == 0) {
        Where first = locate(fy_anchor_node(b), NULL);
        return fail_at(L, fy_anchor_node(a), NULL, "",
                       "anchor &%.*s is defined twice (first at line %d): give each anchor "
                       "its own name",
                       (int)(la < 64 ? la : 64), ta, first.line);
      }
    }
  }
  return RR_OK;
}

static double expanded_size(Expansion *x, struct fy_node *n, int depth) {
  if (!n || depth > 1000) return 1; /* libfyaml reports what is wrong there */
  if (fy_node_is_alias(n)) {
    size_t len = 0;
    const char *name = fy_node_get_scalar(n, &len);
    struct fy_anchor *a = name ? fy_document_lookup_anchor(x->doc, name, len) : NULL;
    return a ? expanded_size(x, fy_anchor_node(a), depth + 1) : 1;
  }
  int m = -1;
  if (fy_node_get_anchor(n)) {
    for (int i = 0; i < x->n && m < 0; i++)
      if (x->memo[i].node == n) m = i;
    if (m >= 0) return x->memo[m].size < 0 ? 1 : x->memo[m].size; /* a cycle: reported later */
    if (x->n == MAX_ANCHORS) return MAX_EXPANDED_NODES + 1.0;
    m = x->n++;
    x->memo[m] = (Anchored){n, -1};
  }
  double size = 1;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)) && size <= MAX_EXPANDED_NODES)
      size += expanded_size(x, fy_node_pair_key(pr), depth + 1) +
              expanded_size(x, fy_node_pair_value(pr), depth + 1);
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it)) && size <= MAX_EXPANDED_NODES)
      size += expanded_size(x, item, depth + 1);
  }
  if (m >= 0) x->memo[m].size = size;
  return size;
}

/* Parse the file's one document, which must be a mapping. */
static rr_Status parse_document(Loader *L) {
  char got[96], bad[96];
  Where at = {NULL, 1, 1};
  if (check_text(L->text, L->len, &at.line, &at.column, bad, sizeof bad))
    return report(L, RR_ERR_INPUT, at, "", "%s", bad);
  struct fy_parse_cfg cfg;
  memset(&cfg, 0, sizeof cfg);
  /* duplicates are let through, and anchors resolved only later, so that
   * duplicates() can report them with their key path */
  cfg.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS);
  cfg.diag = L->diag = quiet_diag();
  if (L->diag) L->parser = fy_parser_create(&cfg);
  if (!L->parser || fy_parser_set_string(L->parser, L->text, L->len) != 0) return no_memory(L);
  L->doc = fy_parse_load_document(L->parser);
  struct fy_diag_error *e = diag_error(L->diag, 0);
  if (e) return syntax_error(L, e);
  L->root = L->doc ? fy_document_root(L->doc) : NULL;
  Where top = {NULL, 1, 1};
  if (!L->root)
    return report(L, RR_ERR_INPUT, top, "",
                  "empty problem file (expected a mapping with robot:, gait:, initial:, simulation:)");
  struct fy_document *next = fy_parse_load_document(L->parser);
  if (next) {
    Where w = locate(fy_document_root(next), NULL);
    fy_parse_document_destroy(L->parser, next);
    return report(L, RR_ERR_INPUT, w.line ? w : top, "",
                  "a problem file holds one YAML document, found a second");
  }
  if ((e = diag_error(L->diag, 0))) return syntax_error(L, e);
  if (!fy_node_is_mapping(L->root))
    return fail_at(L, L->root, NULL, "",
                   "the document must be a mapping of sections (robot:, gait:, ...), got %s",
                   describe(L->root, got, sizeof got));
  rr_Status st = duplicates(L, L->root, "");
  if (!st) st = duplicate_anchors(L);
  if (st) return st;
  Expansion *x = calloc(1, sizeof *x);
  if (!x) return no_memory(L);
  x->doc = L->doc;
  double size = expanded_size(x, L->root, 0);
  free(x);
  if (size > MAX_EXPANDED_NODES)
    return report(L, RR_ERR_INPUT, top, "",
                  "aliases expand the document to more than %d nodes", MAX_EXPANDED_NODES);
  /* aliases and merge keys (<<) */
  if (fy_document_resolve(L->doc) != 0) {
    e = diag_error(L->diag, 0);
    return e ? syntax_error(L, e) : report(L, RR_ERR_INPUT, top, "", "cannot resolve aliases");
  }
  L->root = fy_document_root(L->doc);
  return RR_OK;
}

/* Check every key of a mapping against the schema and remember its nodes. */
static rr_Status walk(Loader *L, struct fy_node *map, const char *section) {
  void *it = NULL;
  struct fy_node_pair *pr;
  char name[PATH_LEN], path[PATH_LEN], msg[400], got[96];
  while ((pr = fy_node_mapping_iterate(map, &it))) {
    struct fy_node *kn = fy_node_pair_key(pr), *v = fy_node_pair_value(pr);
    if (!scalar_text(kn, name, sizeof name))
      return fail_at(L, kn, map, section, "keys must be names, got %s",
                     describe(kn, got, sizeof got));
    int i = join_path(path, sizeof path, section, name) && !strchr(name, '.') ? find_key(path) : -1;
    if (i < 0) {
      unknown_key_text(section, name, msg, sizeof msg);
      return fail_at(L, kn, map, path, "%s", msg);
    }
    L->value[i] = v;
    L->keyn[i] = kn;
    if (SCHEMA[i].kind != K_SECTION || is_null(v)) continue; /* an empty section is fine */
    if (!fy_node_is_mapping(v))
      return fail_at(L, v, kn, path, "expected a mapping, got %s", describe(v, got, sizeof got));
    rr_Status st = walk(L, v, path);
    if (st) return st;
  }
  return RR_OK;
}

/* ---- overrides --------------------------------------------------------------- */

/* Every component of an override's key must be in the schema, and all but the
 * last must be sections. */
static rr_Status check_override_key(Loader *L, Where w, const char *key) {
  char section[PATH_LEN] = "", path[PATH_LEN], name[PATH_LEN], msg[300];
  for (const char *c = key;;) {
    const char *dot = strchr(c, '.');
    size_t n = dot ? (size_t)(dot - c) : strlen(c);
    if (n == 0) return report(L, RR_ERR_INPUT, w, key, "empty name in the key");
    snprintf(name, sizeof name, "%.*s", (int)n, c);
    int i = join_path(path, sizeof path, section, name) ? find_key(path) : -1;
    if (i < 0) {
      unknown_key_text(section, name, msg, sizeof msg);
      return report(L, RR_ERR_INPUT, w, path, "%s", msg);
    }
    if (!dot) return RR_OK;
    if (SCHEMA[i].kind == K_OPTIONS && !strchr(dot + 1, '.') && dot[1])
      return RR_OK; /* a solver option: the solver judges its name */
    if (SCHEMA[i].kind != K_SECTION)
      return report(L, RR_ERR_INPUT, w, key, "%s takes a value, not keys", path);
    snprintf(section, sizeof section, "%s", path);
    c = dot + 1;
  }
}

/* Mark n and everything in it as coming from override o. Keys of a mapping
 * have no parent to find the mark through, and a node of an override has no
 * place in the file (asking libfyaml for one crashes it: found by
 * fuzz_problem), so every node carries it. 0 if a mark could not be set. */
static int mark_tree(struct fy_node *n, Origin *o) {
  if (!n) return 1;
  if (fy_node_set_meta(n, o) != 0) return 0;
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *pr;
    while ((pr = fy_node_mapping_iterate(n, &it)))
      if (!mark_tree(fy_node_pair_key(pr), o) || !mark_tree(fy_node_pair_value(pr), o)) return 0;
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it)))
      if (!mark_tree(item, o)) return 0;
  }
  return 1;
}

/* n marked as coming from override o (NULL if n is NULL or cannot be marked) */
static struct fy_node *marked(struct fy_node *n, Origin *o) {
  if (n && !mark_tree(n, o)) {
    fy_node_free(n);
    n = NULL;
  }
  return n;
}

/* Append name: value to map; value is freed on failure. */
static rr_Status put_pair(Loader *L, Origin *o, struct fy_node *map, const char *name, size_t len,
                          struct fy_node *value) {
  struct fy_node *k = marked(fy_node_create_scalar_copy(L->doc, name, len), o);
  if (k && fy_node_mapping_append(map, k, value) == 0) return RR_OK;
  if (k) fy_node_free(k);
  fy_node_free(value);
  return no_memory(L);
}

/* Set the value of an existing pair; value is freed on failure. */
static rr_Status set_pair(Loader *L, struct fy_node_pair *pr, struct fy_node *value) {
  if (fy_node_pair_set_value(pr, value) == 0) return RR_OK;
  fy_node_free(value);
  return no_memory(L);
}

/* *map becomes the mapping of section key[start..end) inside it, made if absent. */
static rr_Status enter_section(Loader *L, Origin *o, struct fy_node **map, const char *key,
                               size_t start, size_t end) {
  char got[96], path[PATH_LEN];
  struct fy_node_pair *pr = fy_node_mapping_lookup_pair_by_string(*map, key + start, end - start);
  struct fy_node *v = pr ? fy_node_pair_value(pr) : NULL;
  if (pr && !is_null(v)) {
    snprintf(path, sizeof path, "%.*s", (int)end, key);
    if (!fy_node_is_mapping(v))
      return fail_at(L, v, fy_node_pair_key(pr), path, "expected a mapping, got %s",
                     describe(v, got, sizeof got));
    *map = v;
    return RR_OK;
  }
  struct fy_node *sub = marked(fy_node_create_mapping(L->doc), o);
  if (!sub) return no_memory(L);
  rr_Status st = pr ? set_pair(L, pr, sub) : put_pair(L, o, *map, key + start, end - start, sub);
  if (!st) *map = sub;
  return st;
}

/* Put value at the dotted key, making the sections on the way; value is
 * freed on failure. */
static rr_Status place(Loader *L, Origin *o, const char *key, struct fy_node *value) {
  struct fy_node *map = L->root;
  size_t start = 0;
  for (const char *dot; (dot = strchr(key + start, '.')); start = (size_t)(dot - key) + 1) {
    rr_Status st = enter_section(L, o, &map, key, start, (size_t)(dot - key));
    if (st) {
      fy_node_free(value);
      return st;
    }
  }
  const char *name = key + start;
  struct fy_node_pair *pr = fy_node_mapping_lookup_pair_by_string(map, name, strlen(name));
  return pr ? set_pair(L, pr, value) : put_pair(L, o, map, name, strlen(name), value);
}

static rr_Status apply_override(Loader *L, Origin *o) {
  Where w = {o, 0, 0};
  char key[PATH_LEN];
  const char *eq = strchr(o->text, '=');
  if (!eq) return report(L, RR_ERR_INPUT, w, "", "expected KEY=VALUE");
  size_t klen = (size_t)(eq - o->text);
  if (klen == 0) return report(L, RR_ERR_INPUT, w, "", "empty key, expected KEY=VALUE");
  if (klen >= sizeof key) return report(L, RR_ERR_INPUT, w, "", "key too long");
  snprintf(key, sizeof key, "%.*s", (int)klen, o->text);
  rr_Status st = check_override_key(L, w, key);
  if (st) return st;
  const char *val = eq + 1;
  if (!*val) return report(L, RR_ERR_INPUT, w, key, "empty value (write '' for an empty string)");
  char bad[96];
  int line, col;
  if (check_text(val, strlen(val), &line, &col, bad, sizeof bad))
    return report(L, RR_ERR_INPUT, w, key, "value is not valid YAML: %s", bad);
  int before = diag_count(L->diag);
  struct fy_node *n = fy_node_build_from_string(L->doc, val, strlen(val));
  if (!n) {
    struct fy_diag_error *e = diag_error(L->diag, before);
    return report(L, RR_ERR_INPUT, w, key, "value is not valid YAML: %s",
                  e && e->msg ? e->msg : "cannot parse it");
  }
  n = marked(n, o);
  return n ? place(L, o, key, n) : no_memory(L);
}

static rr_Status apply_overrides(Loader *L, const char *const *ov, int n) {
  if (n == 0) return RR_OK;
  L->origin = calloc((size_t)n, sizeof *L->origin);
  if (!L->origin) return no_memory(L);
  for (int i = 0; i < n; i++) {
    L->origin[i].text = ov[i] ? ov[i] : "";
    rr_Status st = apply_override(L, &L->origin[i]);
    if (st) return st;
  }
  return RR_OK;
}

/* ---- loading ------------------------------------------------------------------- */

static rr_Status new_problem(Loader *L) {
  L->p = calloc(1, sizeof *L->p);
  if (L->p) L->p->source = dup_text(L->path, strlen(L->path));
  if (!L->p || !L->p->source) return no_memory(L);
  problem_defaults(L->p);
  return RR_OK;
}

static void loader_free(Loader *L) {
  rr_problem_free(L->p);
  if (L->doc) fy_parse_document_destroy(L->parser, L->doc);
  if (L->parser) fy_parser_destroy(L->parser);
  if (L->diag) fy_diag_destroy(L->diag);
  free(L->text);
  free(L->origin);
}

/* Load from L->text (read from the file unless given), then everything after. */
static rr_Status load(Loader *L, const char *const *overrides, int noverrides, rr_Problem **out) {
  rr_Status st = L->text ? RR_OK : read_file(L);
  if (!st) st = parse_document(L);
  if (!st) st = apply_overrides(L, overrides, noverrides);
  if (!st) st = walk(L, L->root, "");
  if (!st) st = new_problem(L);
  if (!st) st = read_all(L);
  if (!st) link_model(L->p);
  if (!st) st = library_checks(L);
  if (!st) {
    *out = L->p;
    L->p = NULL;
  }
  loader_free(L);
  return st;
}

rr_Status rr_problem_parse(const char *text, size_t len, const char *name,
                           const char *const *overrides, int noverrides, rr_Problem **out,
                           rr_ProblemError *err) {
  Loader L;
  memset(&L, 0, sizeof L);
  L.path = name ? name : "(string)";
  L.err = err;
  if (err) memset(err, 0, sizeof *err);
  if (out) *out = NULL;
  if (!text || !out || noverrides < 0 || (noverrides > 0 && !overrides))
    return report(&L, RR_ERR_INPUT, NOWHERE, "", "invalid arguments to rr_problem_parse");
  L.text = dup_text(text, len);
  if (!L.text) return no_memory(&L);
  L.len = len;
  return load(&L, overrides, noverrides, out);
}

rr_Status rr_problem_load(const char *path, const char *const *overrides, int noverrides,
                          rr_Problem **out, rr_ProblemError *err) {
  Loader L;
  memset(&L, 0, sizeof L);
  L.path = path ? path : "(null)";
  L.err = err;
  if (err) memset(err, 0, sizeof *err);
  if (out) *out = NULL;
  if (!path || !out || noverrides < 0 || (noverrides > 0 && !overrides))
    return report(&L, RR_ERR_INPUT, NOWHERE, "", "invalid arguments to rr_problem_load");
  return load(&L, overrides, noverrides, out);
}

void rr_problem_free(rr_Problem *p) {
  if (!p) return;
  for (size_t i = 0; i < NKEYS; i++) {
    if (SCHEMA[i].kind == K_STRING) free(*(char **)field(p, &SCHEMA[i]));
    if (per_n(&SCHEMA[i])) free(*(double **)field(p, &SCHEMA[i]));
    if (SCHEMA[i].kind == K_OPTIONS) free(((rr_SolverOptions *)field(p, &SCHEMA[i]))->items);
  }
  free(p->source);
  free(p);
}

rr_Status rr_problem_gait(const rr_Problem *p, rr_Gait *out) {
  if (!p || !out) return RR_ERR_INPUT;
  *out = rr_gait_constant(&p->gait, p->phase0);
  return RR_OK;
}

/* ---- writing --------------------------------------------------------------------- */

/* %.17g with '.' for the decimal point whatever the locale */
static void format_double(char *buf, size_t size, double v) {
  snprintf(buf, size, "%.17g", v);
  const char *dp = localeconv()->decimal_point;
  if (dp && dp[0] && dp[0] != '.' && !dp[1])
    for (char *c = buf; *c; c++)
      if (*c == dp[0]) *c = '.';
}

static void write_real(FILE *f, const Key *k, double v) {
  char buf[40];
  if (k->word && (v == k->word_value || (isnan(v) && isnan(k->word_value)))) {
    fputs(k->word, f);
    return;
  }
  if (isnan(v))
    snprintf(buf, sizeof buf, ".nan");
  else if (isinf(v))
    snprintf(buf, sizeof buf, "%s.inf", v < 0 ? "-" : "");
  else
    format_double(buf, sizeof buf, v);
  fputs(buf, f);
}

static void write_reals(FILE *f, const Key *k, const double *v, int n) {
  if (!v) n = 0; /* a problem filled by hand */
  int same = (k->flags & BCAST) && n > 0;
  for (int j = 1; j < n && same; j++) same = v[j] == v[0];
  if (same) {
    write_real(f, k, v[0]);
    return;
  }
  fputc('[', f);
  for (int j = 0; j < n; j++) {
    if (j) fputs(", ", f);
    write_real(f, k, v[j]);
  }
  fputc(']', f);
}

/* a YAML double-quoted scalar */
static void write_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c == '\n')
      fputs("\\n", f);
    else if (c == '\t')
      fputs("\\t", f);
    else if (c < 0x20 || c == 0x7f)
      fprintf(f, "\\x%02x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

static const char *enum_name(const Key *k, int v) {
  for (const Name *e = k->names; e->name; e++)
    if (e->value == v) return e->name;
  return "?";
}

static void write_key(FILE *f, const rr_Problem *p, const Key *k) {
  const void *src = cfield(p, k);
  int e = 0;
  if (k->kind == K_SECTION && depth(k->path) == 0) fputc('\n', f);
  fprintf(f, "%*s%s:", 2 * depth(k->path), "", last_name(k->path));
  if (k->kind != K_SECTION) fputc(' ', f);
  switch (k->kind) {
    case K_SECTION: break;
    case K_INT:
      if (k->word && *(const int *)src == (int)k->word_value) fputs(k->word, f);
      else fprintf(f, "%d", *(const int *)src);
      break;
    case K_LONG: fprintf(f, "%ld", *(const long *)src); break;
    case K_REAL: write_real(f, k, *(const double *)src); break;
    case K_REALS:
      write_reals(f, k, per_n(k) ? *(const double *const *)src : (const double *)src,
                  list_count(k, p));
      break;
    case K_ENUM:
      memcpy(&e, src, sizeof e);
      fputs(enum_name(k, e), f);
      break;
    case K_STRING: write_string(f, *(const char *const *)src); break;
    case K_BOOL: fputs(*(const int *)src ? "true" : "false", f); break;
    case K_OPTIONS: {
      const rr_SolverOptions *o = src;
      if (o->n == 0) fputs("{}", f);
      for (int i = 0; i < o->n; i++) {
        const rr_SolverOption *it = &o->items[i];
        fprintf(f, "\n%*s%s: ", 2 * depth(k->path) + 2, "", it->name);
        if (it->type == RR_OPT_INTEGER) fprintf(f, "%ld", it->integer);
        else if (it->type == RR_OPT_NUMBER) write_real(f, k, it->number);
        else write_string(f, it->string);
      }
      break;
    }
  }
  fputc('\n', f);
}

rr_Status rr_problem_write_yaml(const rr_Problem *p, FILE *f) {
  if (!p || !f) return RR_ERR_INPUT;
  fputs("# rootless problem, resolved: every key with its value\n", f);
  for (size_t i = 0; i < NKEYS; i++)
    if (!(SCHEMA[i].flags & LIB) || p->library.kind != RR_LIBRARY_NONE) write_key(f, p, &SCHEMA[i]);
  return ferror(f) ? RR_ERR_IO : RR_OK;
}

/* The resolved problem as JSON (for plan results): our YAML, re-emitted by
 * libfyaml in JSON mode. */
char *rr_problem_to_json(const rr_Problem *p) {
  FILE *f = tmpfile();
  if (!f) return NULL;
  char *text = NULL, *json = NULL;
  long len = -1;
  if (rr_problem_write_yaml(p, f) == RR_OK && fflush(f) == 0) len = ftell(f);
  if (len >= 0 && (text = malloc((size_t)len + 1)) != NULL) {
    rewind(f);
    if (fread(text, 1, (size_t)len, f) == (size_t)len) {
      text[len] = '\0';
      struct fy_parse_cfg cfg;
      memset(&cfg, 0, sizeof cfg);
      cfg.flags = FYPCF_QUIET;
      cfg.diag = quiet_diag();
      struct fy_document *doc = fy_document_build_from_string(&cfg, text, (size_t)len);
      if (doc) {
        json = fy_emit_document_to_string(doc, FYECF_MODE_JSON | FYECF_WIDTH_INF);
        fy_document_destroy(doc);
      }
      if (cfg.diag) fy_diag_destroy(cfg.diag);
    }
  }
  free(text);
  fclose(f);
  return json;
}
