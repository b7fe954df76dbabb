/* rootless/library.h: gait libraries, precomputed tables of gaits kept in SQLite.
 *
 * A library spec is a problem file (rootless/problem.h) with a `library:`
 * section, read by the same schema: the robot, ground, drive, simulation and
 * plan settings of the problem, and a grid.
 *
 *   motion   the forward map. Over a grid of gait parameters (A, omega, beta,
 *            gamma), simulate gait cycles until the start-up transient has
 *            died out, then measure
 *            library.cycles more: the net motion per cycle in the body frame
 *            (forward, lateral, turn), the mean speed and the cost of transport.
 *   targets  the inverse map. Over a grid of target poses (x, y, phi), plan
 *            each with rr_plan from the problem's initial pose and record the
 *            verified gait, status, errors, objective and energy.
 *
 * Grid entries are numbered 0 .. n-1 in row-major order of the kind's axes
 * (motion: amplitude, frequency, phase_lag, offset; targets: x, y, phi; the
 * last varies fastest). An entry is computed by an rr_LibraryWorker (one per
 * thread; a worker owns its model and integrator) into an rr_LibraryEntry, a
 * plain struct that can be copied byte for byte through a pipe or an MPI
 * message, and stored by rr_library_put, one transaction per entry.
 *
 * The start-up transient. The robot starts from rest with its joints on the
 * reference. The cycles skipped are the fewest s >= library.transient for
 * which cycle s moves the body as cycle s - 1 did, to library.settle (m, in
 * the motion metric below), but at most library.max_transient (then the
 * entry says it did not settle); library.settle 0 skips library.transient.
 *
 * The body frame of the motion library. At the start of every measured
 * cycle (times t_k = (s + k) 2 pi / omega, the same gait phase) the
 * frame F_k has its origin at the centre of mass and its x axis along the mean
 * absolute link angle (1/N) sum phi_i. The motion of cycle k is F_k^-1 F_{k+1}:
 * forward and lateral (left positive) displacement of the centre of mass in
 * F_k (m) and the turn (rad, counter-clockwise), averaged over the cycles.
 *   distance  sum over the cycles of |c_{k+1} - c_k| (m)
 *   speed     distance / (cycles * period) (m/s)
 *   energy    positive drive work over the measured cycles, the integral of
 *             sum_j max(tau_j q_dot_j, 0) (RR_QUAD_ENERGY, smoothing 1e-9 W) (J)
 *   cot       cost of transport energy / (M g distance), M the total mass and g
 *             friction.g: dimensionless; NaN (NULL) when distance is 0
 *   spread    largest distance (the motion metric below) of one cycle's motion
 *             from the mean: 0 for a periodic steady state
 *
 * Metrics of the queries. Poses (x, y, phi) and motions (forward, lateral,
 * turn) are compared by
 *   d = sqrt(dx^2 + dy^2 + (rho dphi)^2)
 * with dphi wrapped to [-pi, pi] for poses (not for turns per cycle) and rho
 * (m/rad) the heading scale, by default L / sqrt(12) with L the robot's total
 * length: the root-mean-square displacement of the points of a straight body
 * of length L turned by dphi about its middle. A free component (NaN) of
 * either pose is left out.
 *
 * The database (SQLite, WAL journal, synchronous FULL) is described with its
 * tables in README.md ("`rootless library`") and at the top of src/library_db.c. */
#ifndef ROOTLESS_LIBRARY_H
#define ROOTLESS_LIBRARY_H

#include <signal.h>
#include <stdio.h>

#include "rootless/plan.h"
#include "rootless/problem.h"
#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RR_LIBRARY_SCHEMA_VERSION 2 /* 2: motion.transient and motion.settled */
#define RR_LIBRARY_MAX_NODES 64         /* schedule nodes a targets entry stores */
#define RR_LIBRARY_MAX_ENTRIES 100000000L /* grid entries a library may have */

/* --- specs and grids ---------------------------------------------------------- */

/* Check a spec's library section beyond the schema (the grid fits the kind,
 * frequencies > 0 for motion, a target to plan, sizes). On failure key gets
 * the dotted key at fault and msg why. Called by the problem loader. */
rr_Status rr_library_spec_check(const rr_Problem *spec, char *key, int keylen, char *msg,
                                int msglen);

/* Number of values of axis a (RR_AXIS_*) and its i-th value (NaN: free). */
int rr_library_axis_count(const rr_Problem *spec, int a);
double rr_library_axis_value(const rr_Problem *spec, int a, int i);

/* Number of grid entries (the product of the kind's axis counts). */
long rr_library_size(const rr_Problem *spec);

/* The grid point of entry idx: the gait (motion; the problem's gait values
 * for axes that are not gridded) or the target pose (targets), and the index
 * along each axis (RR_NAXES; 0 for axes of the other kind). */
rr_Status rr_library_point(const rr_Problem *spec, long idx, rr_GaitParams *gait,
                           double target[3], int index[RR_NAXES]);

/* The robot's total length (m) and the default heading scale L / sqrt(12) (m/rad). */
double rr_library_default_heading_scale(const rr_Problem *spec);

/* Hashes (FNV-1a 64, 16 hex digits; identification, not security) of the
 * resolved spec and of its physical robot (the robot, friction and drive
 * sections). The spec hash covers the lines of its YAML that entries depend
 * on: not name, description, plan.threads or expect; for motion not plan.*,
 * target.* or the x, y, phi axes; for targets not simulation.*,
 * library.transient, max_transient, settle, cycles or the gait axes.
 * out: 17 chars. */
rr_Status rr_library_spec_hash(const rr_Problem *spec, char out[17]);
rr_Status rr_library_robot_hash(const rr_Problem *spec, char out[17]);

/* --- entries --------------------------------------------------------------------- */

typedef enum rr_MotionStatus {
  RR_MOTION_OK = 0,
  RR_MOTION_FAILED = 1 /* the simulation failed (message says why) */
} rr_MotionStatus;

typedef struct rr_MotionResult {
  double forward, lateral, turn; /* mean motion per cycle in the body frame (m, m, rad) */
  double speed;                  /* m/s */
  double distance;               /* m, over the measured cycles */
  double period;                 /* 2 pi / omega (s) */
  double energy;                 /* positive drive work over the measured cycles (J) */
  double drive_work;             /* net drive work tau_e . theta_dot over them (J) */
  double effort;                 /* integral of sum tau_j^2 over them (N^2 m^2 s) */
  double cot;                    /* energy / (M g distance); NaN when distance is 0 */
  double spread;                 /* cycle-to-cycle variation (m, in the motion metric) */
  double transient;              /* gait cycles skipped before measuring */
  int settled;                   /* the transient settled within library.max_transient */
} rr_MotionResult;

typedef struct rr_TargetResult {
  double reached[3];             /* the verified terminal pose (of the target point) */
  double err_position, err_heading;
  double objective;              /* the plan's verified objective (plan.objective) */
  double energy;                 /* positive drive work of the planned motion (J) */
  double cot;                    /* energy / (M g |centre of mass displacement|) */
  double horizon;                /* s */
  int nnodes;                    /* 1 (constant) or the schedule's nodes */
  rr_GaitParams params[RR_LIBRARY_MAX_NODES];
  double times[RR_LIBRARY_MAX_NODES], phases[RR_LIBRARY_MAX_NODES];
  double phase0;
  int iterations;
  double simulations;
  char solver_status[64];
} rr_TargetResult;

/* One computed grid entry. A plain struct: no pointers. */
typedef struct rr_LibraryEntry {
  long idx;                      /* grid index */
  rr_LibraryKind kind;
  int status;                    /* rr_MotionStatus, or rr_PlanStatus for targets */
  int index[RR_NAXES];           /* position along each axis */
  rr_GaitParams gait;            /* motion: the grid gait; targets: the first node of the plan */
  double target[3];              /* targets: the grid pose (NaN: free) */
  double wall_time;              /* s spent computing it */
  char message[384];
  rr_MotionResult motion;
  rr_TargetResult plan;
} rr_LibraryEntry;

const char *rr_library_kind_str(rr_LibraryKind k);       /* "motion", "targets", "none" */
const char *rr_library_status_str(rr_LibraryKind k, int status); /* "ok", "reached", ... */

/* --- computing entries ------------------------------------------------------------ */

typedef struct rr_LibraryWorker rr_LibraryWorker;

/* A worker for the spec (which must outlive it): model, integrator and
 * scratch of its own, so workers in different threads do not share state.
 * Targets workers run rr_plan, which uses Ipopt: keep them in separate
 * processes (Ipopt 3.11 with MUMPS is not known to be thread-safe). NULL on
 * failure, with err. */
rr_LibraryWorker *rr_library_worker_create(const rr_Problem *spec, char *err, size_t errlen);
void rr_library_worker_destroy(rr_LibraryWorker *w);

/* Compute entry idx into *out. A numerical failure is an entry with a
 * failed status (RR_OK is returned); RR_ERR_INTERRUPTED when interrupt (may
 * be NULL) became nonzero; other errors (input, memory) with err. */
rr_Status rr_library_compute(rr_LibraryWorker *w, long idx, const volatile sig_atomic_t *interrupt,
                             rr_LibraryEntry *out, char *err, size_t errlen);

/* --- the database -------------------------------------------------------------------- */

typedef struct rr_Library rr_Library;

/* Open a database for building spec: create it (with the schema, the
 * resolved spec and the hashes) if the file is absent or empty, otherwise
 * check that it is a library of this spec. A library of another robot or
 * spec is refused (RR_ERR_INPUT) with a message naming the first key that
 * differs. */
rr_Status rr_library_create(const char *path, const rr_Problem *spec, rr_Library **out, char *err,
                            int errlen);

/* Open an existing library for reading and validate it: a SQLite database
 * with this schema version, a stored spec that loads and matches its hash,
 * and the kind's table. The stored spec is available from rr_library_spec.
 * RR_ERR_IO when the file cannot be opened, RR_ERR_INPUT when it is not a
 * valid library. A fuzzing entry point (with rr_library_validate). */
rr_Status rr_library_open(const char *path, rr_Library **out, char *err, int errlen);

/* Open and check every row too: types, finite values, grid indices and
 * axis values consistent with the spec. RR_OK or RR_ERR_INPUT with err. */
rr_Status rr_library_validate(const char *path, char *err, int errlen);

void rr_library_close(rr_Library *lib);

const rr_Problem *rr_library_spec(const rr_Library *lib);   /* owned by lib */
rr_LibraryKind rr_library_kind(const rr_Library *lib);
const char *rr_library_error(const rr_Library *lib);        /* the last message, "" if none */
/* A meta value (format, kind, spec_hash, robot_hash, created, ...): malloc'd, or NULL. */
char *rr_library_meta(rr_Library *lib, const char *key);

/* Entries stored, and by status (by_status may be NULL; 4 counts, indexed
 * by rr_MotionStatus or rr_PlanStatus); done (rr_library_size bytes) gets 1
 * for each stored entry. */
rr_Status rr_library_count(rr_Library *lib, long *n, long by_status[4]);
rr_Status rr_library_done(rr_Library *lib, unsigned char *done);

/* How commits reach the disk: full (1, the default: the WAL is synced at
 * every commit, so an entry survives a power loss once stored) or normal
 * (0: synced at checkpoints and on close; a power loss may roll back the
 * last entries stored, never corrupt or duplicate one, and a resumed build
 * computes them again; kill -9 loses nothing either way). */
rr_Status rr_library_set_sync(rr_Library *lib, int full);

/* Store one entry in its own transaction (durable as rr_library_set_sync says).
 * An entry already stored is an error (RR_ERR_INPUT): grid indices are unique. */
rr_Status rr_library_put(rr_Library *lib, const rr_LibraryEntry *e);

/* Read entry idx back (RR_ERR_INPUT if absent). */
rr_Status rr_library_get(rr_Library *lib, long idx, rr_LibraryEntry *e);

/* Record a build run (started/finished, workers) in the runs table;
 * rr_library_run_end updates the row rr_library_run_begin made. */
rr_Status rr_library_run_begin(rr_Library *lib, int jobs, int ranks, const char *workers, long *run);
rr_Status rr_library_run_end(rr_Library *lib, long run, long entries, const char *outcome);

/* A query hit: the entry and its distance. */
typedef struct rr_LibraryHit {
  double distance;
  rr_LibraryEntry entry;
} rr_LibraryHit;

/* The k nearest entries of a targets library to pose (x, y, phi; NaN: free)
 * by the pose metric with heading scale rho (<= 0: the default), among the
 * reached ones only when reached_only. hits (k) sorted by distance, ties by
 * grid index; *nhits <= k. Uses the (x, y) index: a window grown until it
 * holds k entries within its half-width. */
rr_Status rr_library_nearest_target(rr_Library *lib, const double pose[3], double rho,
                                    int reached_only, int k, rr_LibraryHit *hits, int *nhits);

/* The k entries of a motion library (status ok) nearest to a wanted motion
 * per cycle (forward, lateral, turn) by the motion metric. */
rr_Status rr_library_nearest_motion(rr_Library *lib, const double motion[3], double rho, int k,
                                    rr_LibraryHit *hits, int *nhits);

/* Every entry as CSV (a header row, then one row per entry in grid order;
 * an empty cell for NULL). */
rr_Status rr_library_export_csv(rr_Library *lib, FILE *f);

/* Is problem p for the library's robot (the robot, friction and drive
 * sections, as rr_library_robot_hash sees them)? 1 if so; 0 with why
 * naming the first difference. */
int rr_library_same_robot(const rr_Library *lib, const rr_Problem *p, char *why, int whylen);

/* The stored spec (resolved YAML) as rr_problem_write_yaml wrote it. */
rr_Status rr_library_write_spec(rr_Library *lib, FILE *f);

#ifdef __cplusplus
}
#endif
#endif
