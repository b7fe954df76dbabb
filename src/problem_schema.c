/* problem_schema.c: the table of problem-file keys, the one truth about them.
 *
 * Each row of SCHEMA is a dotted key, the kind of value it takes, where the
 * value goes in rr_Problem, whether it is required, the range of its numbers,
 * the checks that involve other keys, and which parts of a library spec its
 * line enters (the spec and robot hashes, and the comparisons that keep a
 * database tied to its spec). Reading (problem_read.c), --set overrides
 * (problem_override.c), unknown-key suggestions, writing, hashing and
 * comparing (problem_write.c) all walk this table.
 *
 * How to add a key
 *   1. Give it a home in rr_Problem (problem.h) and, unless zero will do, a
 *      default in rr__problem_defaults() below.
 *   2. Add a row to SCHEMA after its section's row (a new section is a
 *      SECTION("name", parts) row; sections nest: "plan.bounds.amplitude"):
 *        {KEY("plan.horizon", K_REAL, plan.horizon), .flags = REQ | TGT, GT(0)},
 *      KEY(path, kind, field) names the key and the rr_Problem field;
 *      .flags: REQ (required), BCAST (a scalar is broadcast to the list), and
 *      the spec parts its line enters: PHYS (robot, friction, drive: every
 *      part), BODY (both library kinds), MOT (motion entries), TGT (targets
 *      entries), none (labels such as name, and settings that do not change
 *      results such as plan.threads);
 *      GT/GE/LT/LE: the range of every number; .names: an enum's spellings;
 *      .count: list length (> 0, or PER_LINK / PER_JOINT for owned arrays);
 *      .word/.word_value: a word accepted in place of a number (friction.cr:
 *      `auto`, a target's `free`); .fill: the entry of an owned per-link
 *      list when the key is absent; .check: a test involving other keys;
 *      .angle: an angle in radians (warned about beyond 2 pi).
 *   3. Document it in its reference page's table (docs/problem-files.md, or
 *      docs/libraries.md for library.*): test_problem's test_schema_documented
 *      fails for a row that is not there.
 *   4. Nothing else: unknown-key detection, suggestions, types, ranges,
 *      --set overrides, rr_problem_write_yaml, the library hashes and
 *      rr_problem_free follow from the row. A key that enters a library
 *      part changes the hash of every spec (old databases would no longer
 *      open): give it no part, or bump RR_LIBRARY_SCHEMA_VERSION.
 *   5. A new kind of value (a free-form mapping of solver options such as
 *      plan.ipopt) is one Kind constant plus a case in read_key()
 *      (problem_read.c), rr__value_text() (problem_write.c) and, if it owns
 *      memory, rr_problem_free(); rr__walk() only descends into K_SECTION, so
 *      a free-form mapping's keys are not checked against the schema. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "problem_impl.h"

#define KEY(p, k, field) .path = (p), .kind = (k), .off = offsetof(rr_Problem, field)
#define SECTION(p, parts) {.path = (p), .kind = K_SECTION, .flags = (parts)}
#define GT(x) .lo_kind = B_OPEN, .lo = (x)
#define GE(x) .lo_kind = B_CLOSED, .lo = (x)
#define LT(x) .hi_kind = B_OPEN, .hi = (x)
#define LE(x) .hi_kind = B_CLOSED, .hi = (x)
/* the parts a line enters */
#define PHYS (IN_ROBOT | IN_MOTION | IN_TARGETS)
#define BODY (IN_MOTION | IN_TARGETS)
#define MOT IN_MOTION
#define TGT IN_TARGETS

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
static const Name POLISH_NAMES[] = {{"descent", RR_POLISH_DESCENT}, {"ipopt", RR_POLISH_IPOPT}, {NULL, 0}};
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
void rr__axis_resolved(const rr_Problem *p, int a, double *from, double *to) {
  const rr_LibraryAxis *x = &p->library.axis[a];
  *from = isnan(x->from) ? axis_base(p, a) : x->from;
  *to = isnan(x->to) ? *from : x->to;
}
static int check_axis(const rr_Problem *p, int a, char *msg, size_t len) {
  const rr_LibraryAxis *x = &p->library.axis[a];
  double from, to;
  rr__axis_resolved(p, a, &from, &to);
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
const Key rr__schema[] = {
    {KEY("name", K_STRING, name)},
    {KEY("description", K_STRING, description)},

    SECTION("robot", PHYS),
    {KEY("robot.links", K_INT, links), .flags = REQ | PHYS, GE(2), LE(RR_MAX_LINKS)},
    {KEY("robot.length", K_REALS, length), .flags = REQ | BCAST | PHYS, .count = PER_LINK, GT(0)},
    {KEY("robot.mass", K_REALS, mass), .flags = REQ | BCAST | PHYS, .count = PER_LINK, GT(0)},
    {KEY("robot.inertia", K_REALS, inertia), .flags = REQ | BCAST | PHYS, .count = PER_LINK, GT(0)},

    SECTION("nominal", BODY),
    {KEY("nominal.type", K_ENUM, model.nominal), .flags = BODY, .names = NOMINAL_NAMES},
    {KEY("nominal.base", K_REALS, model.base), .flags = BODY, .count = 2, GE(-RR_MAX_COORDINATE),
     LE(RR_MAX_COORDINATE)},
    {KEY("nominal.singular_distance", K_REAL, model.singular_distance), .flags = BODY, GT(0)},

    SECTION("friction", PHYS),
    {KEY("friction.model", K_ENUM, model.friction.model), .flags = PHYS, .names = FRICTION_NAMES},
    {KEY("friction.ct", K_REAL, model.friction.ct), .flags = PHYS, GE(0)},
    {KEY("friction.cn", K_REAL, model.friction.cn), .flags = PHYS, GE(0)},
    {KEY("friction.cr", K_REAL, model.friction.cr), .flags = PHYS, GE(0), .word = "auto", .word_value = -1.0},
    {KEY("friction.mu_t", K_REAL, model.friction.mu_t), .flags = PHYS, GE(0)},
    {KEY("friction.mu_n", K_REAL, model.friction.mu_n), .flags = PHYS, GE(0)},
    {KEY("friction.eps", K_REAL, model.friction.eps), .flags = PHYS, GT(0)},
    {KEY("friction.g", K_REAL, model.friction.g), .flags = PHYS, GE(0)},

    SECTION("drive", PHYS),
    {KEY("drive.type", K_ENUM, model.drive), .flags = PHYS, .names = DRIVE_NAMES},
    {KEY("drive.stiffness", K_REALS, stiffness), .flags = BCAST | PHYS, .count = PER_JOINT, GE(0),
     .fill = fill_stiffness},
    {KEY("drive.damping", K_REALS, damping), .flags = BCAST | PHYS, .count = PER_JOINT, GE(0),
     .fill = fill_damping},

    SECTION("gait", BODY),
    {KEY("gait.amplitude", K_REAL, gait.amplitude), .flags = REQ | BODY, .angle = ANGLE_ALL},
    {KEY("gait.frequency", K_REAL, gait.frequency), .flags = REQ | BODY},
    {KEY("gait.phase_lag", K_REAL, gait.phase_lag), .flags = REQ | BODY, .angle = ANGLE_ALL},
    {KEY("gait.offset", K_REAL, gait.offset), .flags = BODY, .angle = ANGLE_ALL},
    {KEY("gait.phase0", K_REAL, phase0), .flags = BODY, .angle = ANGLE_ALL},

    SECTION("initial", BODY),
    {KEY("initial.head", K_REALS, head), .flags = REQ | BODY, .count = 3, GE(-RR_MAX_COORDINATE),
     LE(RR_MAX_COORDINATE), .angle = ANGLE_THIRD},
    {KEY("initial.nominal_rates", K_ENUM, nominal_rates), .flags = BODY, .names = RATES_NAMES},

    SECTION("simulation", MOT),
    {KEY("simulation.duration", K_REAL, sim.duration), .flags = REQ | MOT, GT(0)},
    {KEY("simulation.output_step", K_REAL, sim.output_step), .flags = MOT, GT(0), .check = check_output_step},
    {KEY("simulation.rtol", K_REAL, sim.rtol), .flags = MOT, GE(RR_RTOL_MIN), LE(RR_RTOL_MAX)},
    {KEY("simulation.atol", K_REAL, sim.atol), .flags = MOT, GE(RR_ATOL_MIN), LE(RR_ATOL_MAX)},
    {KEY("simulation.method", K_ENUM, sim.method), .flags = MOT, .names = METHOD_NAMES},
    {KEY("simulation.linear_solver", K_ENUM, sim.linear_solver), .flags = MOT, .names = LINSOL_NAMES},
    {KEY("simulation.max_steps", K_LONG, sim.max_steps), .flags = MOT, GE(1)},
    {KEY("simulation.max_step", K_REAL, sim.max_step), .flags = MOT, GE(0)},

    SECTION("target", TGT),
    {KEY("target.pose", K_REALS, target.pose), .flags = TGT, .count = 3, .word = "free", .word_value = NAN,
     .angle = ANGLE_THIRD},
    {KEY("target.point", K_ENUM, target.point), .flags = TGT, .names = POINT_NAMES},
    SECTION("target.tolerance", TGT),
    {KEY("target.tolerance.position", K_REAL, target.tol_position), .flags = TGT, GT(0)},
    {KEY("target.tolerance.heading", K_REAL, target.tol_heading), .flags = TGT, GT(0), .angle = ANGLE_ALL},

    SECTION("plan", TGT),
    {KEY("plan.horizon", K_REAL, plan.horizon), .flags = TGT, GT(0)},
    {KEY("plan.horizon_bounds", K_REALS, plan.horizon_bounds), .flags = TGT, .count = 2, GT(0),
     .check = check_horizon_bounds},
    {KEY("plan.segments", K_INT, plan.segments), .flags = TGT, GE(1), LE(1000), .word = "auto",
     .word_value = RR_PLAN_SEGMENTS_AUTO},
    {KEY("plan.nodes", K_INT, plan.nodes), .flags = TGT, GE(0), LE(1000)},
    {KEY("plan.mode", K_ENUM, plan.mode), .flags = TGT, .names = MODE_NAMES},
    {KEY("plan.objective", K_ENUM, plan.objective), .flags = TGT, .names = OBJECTIVE_NAMES,
     .check = check_objective},
    {KEY("plan.terminal", K_ENUM, plan.terminal), .flags = TGT, .names = TERMINAL_NAMES},
    /* not TGT, as plan.newton: where a start begins, not what is solved (an
     * entry is a verified plan either way), and a targets library stored
     * before the key existed must still open with its hash */
    {KEY("plan.guess", K_ENUM, plan.guess), .names = GUESS_NAMES},
    SECTION("plan.bounds", TGT),
    {KEY("plan.bounds.amplitude", K_REALS, plan.bounds[0]), .flags = TGT, .count = 2, GE(0),
     .check = check_amplitude, .angle = ANGLE_ALL},
    {KEY("plan.bounds.frequency", K_REALS, plan.bounds[1]), .flags = TGT, .count = 2, .check = check_frequency},
    {KEY("plan.bounds.phase_lag", K_REALS, plan.bounds[2]), .flags = TGT, .count = 2, .check = check_phase_lag,
     .angle = ANGLE_ALL},
    {KEY("plan.bounds.offset", K_REALS, plan.bounds[3]), .flags = TGT, .count = 2, .check = check_offset,
     .angle = ANGLE_ALL},
    {KEY("plan.joint_limit", K_REAL, plan.joint_limit), .flags = TGT, GT(0), .angle = ANGLE_ALL},
    {KEY("plan.torque_limit", K_REAL, plan.torque_limit), .flags = TGT, GE(0)},
    {KEY("plan.starts", K_INT, plan.starts), .flags = TGT, GE(1), LE(256)},
    {KEY("plan.derivative_check", K_BOOL, plan.derivative_check), .flags = TGT},
    {KEY("plan.rtol", K_REAL, plan.rtol), .flags = TGT, GE(RR_RTOL_MIN), LE(RR_RTOL_MAX)},
    {KEY("plan.atol", K_REAL, plan.atol), .flags = TGT, GE(RR_ATOL_MIN), LE(RR_ATOL_MAX)},
    {KEY("plan.verify_rtol", K_REAL, plan.verify_rtol), .flags = TGT, GE(RR_RTOL_MIN), LE(RR_RTOL_MAX)},
    {KEY("plan.verify_atol", K_REAL, plan.verify_atol), .flags = TGT, GE(RR_ATOL_MIN), LE(RR_ATOL_MAX)},
    {KEY("plan.sens_errcon", K_BOOL, plan.sens_errcon), .flags = TGT},
    /* not TGT, as plan.threads: an entry is a verified plan either way; with
     * objective none it picks which reaching gait is found, not whether one is */
    {KEY("plan.newton", K_BOOL, plan.newton)},
    /* not TGT either: how a reached gait is minimized, not what is solved */
    {KEY("plan.polish", K_ENUM, plan.polish), .names = POLISH_NAMES},
    {KEY("plan.derivatives", K_ENUM, plan.derivatives), .flags = TGT, .names = DERIV_NAMES},
    {KEY("plan.energy_smoothing", K_REAL, plan.energy_smoothing), .flags = TGT, GT(0)},
    {KEY("plan.threads", K_INT, plan.threads), GE(0), LE(256)},
    {KEY("plan.solver", K_STRING, solver), .flags = TGT, .check = check_solver},
    {KEY("plan.ipopt", K_OPTIONS, plan.ipopt), .flags = TGT},
    SECTION("plan.nlopt", TGT),
    {KEY("plan.nlopt.maxeval", K_LONG, plan.nlopt.maxeval), .flags = TGT, GE(1)},
    {KEY("plan.nlopt.xtol_rel", K_REAL, plan.nlopt.xtol_rel), .flags = TGT, GE(0)},
    {KEY("plan.nlopt.ftol_abs", K_REAL, plan.nlopt.ftol_abs), .flags = TGT, GE(0)},
    {KEY("plan.nlopt.maxtime", K_REAL, plan.nlopt.maxtime), .flags = TGT, GE(0)},
    {KEY("plan.nlopt.weight_heading", K_REAL, plan.nlopt.weight_heading), .flags = TGT, GE(0)},
    {KEY("plan.nlopt.weight_objective", K_REAL, plan.nlopt.weight_objective), .flags = TGT, GE(0)},
    {KEY("plan.nlopt.seed", K_INT, plan.nlopt.seed), .flags = TGT, GE(0)},

    {KEY("expect", K_ENUM, expect), .names = EXPECT_NAMES},

/* a grid axis: from, to (a number, or `free` where a target component may be),
 * count or step; the check on .count sees the whole axis; `in` the parts its
 * lines enter, `ang` whether its values are angles */
#define AXIS(name, a, w, in, ang)                                                                    \
  {.path = "library.grid." #name, .kind = K_SECTION, .flags = LIB | (in)},                       \
      {KEY("library.grid." #name ".from", K_REAL, library.axis[a].from), .flags = LIB | (in), \
       .word = (w), .word_value = NAN, .angle = (ang)},                                                 \
      {KEY("library.grid." #name ".to", K_REAL, library.axis[a].to), .flags = LIB | (in), \
       .word = (w), .word_value = NAN, .angle = (ang)},                                                 \
      {KEY("library.grid." #name ".count", K_INT, library.axis[a].count), .flags = LIB | (in), GE(0), \
       LE(1000000), .check = check_axis_##name},                                            \
      {KEY("library.grid." #name ".step", K_REAL, library.axis[a].step), .flags = LIB | (in), GE(0), \
       .angle = (ang)}
    {.path = "library", .kind = K_SECTION, .flags = LIB | BODY},
    {KEY("library.kind", K_ENUM, library.kind), .flags = LIB | BODY, .names = LIBKIND_NAMES},
    {KEY("library.transient", K_REAL, library.transient), .flags = LIB | MOT, GE(0), LE(10000)},
    {KEY("library.max_transient", K_REAL, library.max_transient), .flags = LIB | MOT, GE(0), LE(10000),
     .check = check_max_transient},
    {KEY("library.settle", K_REAL, library.settle), .flags = LIB | MOT, GE(0)},
    {KEY("library.cycles", K_INT, library.cycles), .flags = LIB | MOT, GE(1), LE(1000)},
    {.path = "library.grid", .kind = K_SECTION, .flags = LIB | BODY},
    AXIS(amplitude, RR_AXIS_AMPLITUDE, NULL, MOT, ANGLE_ALL),
    AXIS(frequency, RR_AXIS_FREQUENCY, NULL, MOT, 0),
    AXIS(phase_lag, RR_AXIS_PHASE_LAG, NULL, MOT, ANGLE_ALL),
    AXIS(offset, RR_AXIS_OFFSET, NULL, MOT, ANGLE_ALL),
    AXIS(x, RR_AXIS_X, "free", TGT, 0),
    AXIS(y, RR_AXIS_Y, "free", TGT, 0),
    AXIS(phi, RR_AXIS_PHI, "free", TGT, ANGLE_ALL),
#undef AXIS
};

const size_t rr__nkeys = sizeof rr__schema / sizeof rr__schema[0];

void rr__problem_defaults(rr_Problem *p) {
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

int rr__find_key(const char *path) {
  for (size_t i = 0; i < NKEYS; i++)
    if (strcmp(SCHEMA[i].path, path) == 0) return (int)i;
  return -1;
}

/* length of the parent section's path ("robot" in "robot.links"; 0 at the top) */
size_t rr__parent_len(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot ? (size_t)(dot - path) : 0;
}

const char *rr__last_name(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot ? dot + 1 : path;
}

static int is_child(const Key *k, const char *section) {
  size_t n = strlen(section);
  return rr__parent_len(k->path) == n && strncmp(k->path, section, n) == 0;
}

int rr__depth(const char *path) {
  int d = 0;
  for (; *path; path++) d += *path == '.';
  return d;
}

int rr__per_n(const Key *k) { return k->kind == K_REALS && k->count < 0; }

void *rr__field(rr_Problem *p, const Key *k) { return (char *)p + k->off; }
const void *rr__cfield(const rr_Problem *p, const Key *k) {
  return (const char *)p + k->off;
}

/* entries of a list key for a robot of p->links links */
int rr__list_count(const Key *k, const rr_Problem *p) {
  return k->count == PER_LINK ? p->links : k->count == PER_JOINT ? p->links - 1 : k->count;
}

/* out = section.name; 0 if it does not fit (then no key has that path) */
int rr__join_path(char *out, size_t len, const char *section, const char *name) {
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
void rr__unknown_key_text(const char *section, const char *name, char *msg, size_t len) {
  const char *best = NULL;
  int bestd = 3;
  for (size_t i = 0; i < NKEYS; i++) {
    if (!is_child(&SCHEMA[i], section)) continue;
    int d = edit_distance(name, rr__last_name(SCHEMA[i].path));
    if (d < bestd && (size_t)d < strlen(name)) {
      bestd = d;
      best = rr__last_name(SCHEMA[i].path);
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
    n += snprintf(msg + n, len - (size_t)n, "%s%s", sep, rr__last_name(SCHEMA[i].path));
    sep = ", ";
  }
  if (n > 0 && (size_t)n < len) snprintf(msg + n, len - (size_t)n, ")");
}

const char *rr__enum_name(const Key *k, int v) {
  for (const Name *e = k->names; e->name; e++)
    if (e->value == v) return e->name;
  return "?";
}

/* ---- warnings: angles in degrees by mistake --------------------------------- */

int rr_angle_suspicious(const char *key, double value, char *msg, size_t len) {
  const double two_pi = 6.283185307179586;
  if (!(fabs(value) > two_pi)) return 0; /* NaN too */
  if (msg && len > 0)
    snprintf(msg, len, "%s: %.15g rad is beyond 2 pi: given in degrees?", key ? key : "", value);
  return 1;
}

int rr_problem_warnings(const rr_Problem *p, void (*warn)(void *user, const char *msg),
                        void *user) {
  char msg[320], path[PATH_LEN];
  int n = 0;
  if (!p) return 0;
  for (size_t i = 0; i < NKEYS; i++) {
    const Key *k = &SCHEMA[i];
    if (!k->angle || ((k->flags & LIB) && p->library.kind == RR_LIBRARY_NONE)) continue;
    const double *v = rr__cfield(p, k);
    int count = k->kind == K_REALS ? rr__list_count(k, p) : 1;
    for (int j = k->angle == ANGLE_THIRD ? 2 : 0; j < count; j++) {
      if (k->kind == K_REALS)
        snprintf(path, sizeof path, "%s[%d]", k->path, j);
      else
        snprintf(path, sizeof path, "%s", k->path);
      if (rr_angle_suspicious(path, v[j], msg, sizeof msg) && ++n && warn) warn(user, msg);
    }
  }
  double reach = fabs(p->gait.amplitude) + fabs(p->gait.offset);
  if (reach > p->plan.joint_limit && !rr_angle_suspicious("", p->gait.amplitude, NULL, 0)) {
    snprintf(msg, sizeof msg,
             "gait.amplitude: %.15g rad (+ |gait.offset| %.15g) swings the joints beyond "
             "plan.joint_limit = %.15g rad (an angle in degrees?)",
             p->gait.amplitude, fabs(p->gait.offset), p->plan.joint_limit);
    n++;
    if (warn) warn(user, msg);
  }
  return n;
}
