"""The C declarations the package uses, and the shared librootless they are
loaded from (cffi in ABI mode: no compiler needed at import).

The declarations copy those of include/rootless/*.h. Structures the package
allocates or reads are declared in full; tests/python/test_layout.py checks
their sizes and field offsets against the C compiler's (tests/python/layout.c),
so a header change that is not mirrored here fails the tests instead of
corrupting memory. Opaque types are only ever passed by pointer.
"""
import os

import cffi

CDEF = """
typedef int sig_atomic_t;
typedef int rr_Status;
const char *rr_status_str(rr_Status status);
const char *rr_version(void);

/* rootless/problem.h */
typedef struct rr_Problem rr_Problem;
typedef struct rr_ProblemError {
  char message[512];
  char key[128];
  int line, column;
} rr_ProblemError;
rr_Status rr_problem_load(const char *path, const char *const *overrides, int noverrides,
                          rr_Problem **out, rr_ProblemError *err);
void rr_problem_free(rr_Problem *p);
char *rr_problem_to_json(const rr_Problem *p);

/* rootless/gait.h, rootless/plan.h */
typedef struct rr_GaitParams {
  double amplitude, frequency, phase_lag, offset;
} rr_GaitParams;
typedef struct rr_PlanIterate {
  int start;
  int phase;
  int iteration;
  double objective;
  double infeasibility;
} rr_PlanIterate;
typedef struct rr_PlanResult {
  int status;
  char solver[32];
  int solver_code;
  char solver_status[64];
  char message[512];
  int mode;
  int nnodes;
  rr_GaitParams *params;
  double *times;
  double *phases;
  double phase0;
  double horizon;
  double reached[3];
  double head[3];
  double com[2];
  double err_position;
  double err_heading;
  double objective;
  double solver_objective;
  int iterations;
  double simulations;
  long rhs_evaluations;
  double wall_time;
  int start;
  int starts;
  double jacobian_check;
  double peak_torque;
  double peak_torque_time;
  int peak_torque_joint;
  int segments;
  char guess[16];
  rr_GaitParams guess_gait;
  int nhistory;
  rr_PlanIterate *history;
  char map[16];
  double map_simulations;
  char map_note[256];
} rr_PlanResult;
void rr_plan_result_free(rr_PlanResult *r);
typedef struct rr_PlanProgress {
  int start, starts;
  int iteration;
  double objective;
  double infeasibility;
  double elapsed;
} rr_PlanProgress;
typedef int (*rr_PlanCallback)(const rr_PlanProgress *p, void *user);
rr_Status rr_problem_plan(const rr_Problem *p, const rr_PlanResult *warm, rr_PlanCallback cb,
                          void *user, const volatile sig_atomic_t *interrupt, rr_PlanResult *out,
                          char *err, int errlen);
const char *rr_plan_status_str(int s);

/* rootless/result.h */
char *rr_result_to_json(const rr_PlanResult *r, const rr_Problem *p, int partial);
rr_Status rr_result_parse_json(const char *text, const char *name, rr_PlanResult *r, char *err,
                               int errlen);

/* rootless/sim.h, rootless/run.h, rootless/trajectory.h */
typedef struct rr_Observation rr_Observation;
typedef struct rr_SimStats {
  long steps, rhs_evals, jac_evals, lin_setups, nonlin_iters, err_fails, sens_rhs_evals,
       tangent_evals;
  double last_step;
} rr_SimStats;
typedef struct rr_RunResult {
  rr_Status status;
  char message[1024];
  long samples;
  double t_end;
  double quad[4];
  rr_SimStats stats;
  double wall_time;
} rr_RunResult;
typedef int (*rr_SampleFn)(const rr_Observation *o, const double *y, void *user);
int rr_trajectory_ncols(int nj);
rr_Status rr_trajectory_column_name(int nj, int i, char *buf, size_t len);
long rr_problem_nsamples(const rr_Problem *p, const rr_PlanResult *plan);
rr_Status rr_problem_simulate(const rr_Problem *p, const rr_PlanResult *plan, double *rows,
                              long maxrows, rr_SampleFn fn, void *user,
                              const volatile sig_atomic_t *interrupt, rr_RunResult *res);

/* rootless/library.h */
typedef struct rr_Library rr_Library;
typedef struct rr_MotionResult {
  double forward, lateral, turn;
  double speed;
  double distance;
  double period;
  double energy;
  double drive_work;
  double effort;
  double cot;
  double spread;
  double transient;
  int settled;
} rr_MotionResult;
typedef struct rr_TargetResult {
  double reached[3];
  double err_position, err_heading;
  double objective;
  double energy;
  double cot;
  double horizon;
  int nnodes;
  rr_GaitParams params[64];
  double times[64], phases[64];
  double phase0;
  int iterations;
  double simulations;
  char solver_status[64];
} rr_TargetResult;
typedef struct rr_LibraryEntry {
  long idx;
  int kind;
  int status;
  int index[7];
  rr_GaitParams gait;
  double target[3];
  double wall_time;
  char message[384];
  rr_MotionResult motion;
  rr_TargetResult plan;
} rr_LibraryEntry;
typedef struct rr_LibraryHit {
  double distance;
  rr_LibraryEntry entry;
} rr_LibraryHit;
rr_Status rr_library_open(const char *path, rr_Library **out, char *err, int errlen);
void rr_library_close(rr_Library *lib);
int rr_library_kind(const rr_Library *lib);
const char *rr_library_kind_str(int k);
const char *rr_library_status_str(int k, int status);
const char *rr_library_error(const rr_Library *lib);
const rr_Problem *rr_library_spec(const rr_Library *lib);
rr_Status rr_library_count(rr_Library *lib, long *n, long by_status[4]);
rr_Status rr_library_nearest_target(rr_Library *lib, const double pose[3], double rho,
                                    int reached_only, int k, rr_LibraryHit *hits, int *nhits);
rr_Status rr_library_nearest_motion(rr_Library *lib, const double motion[3], double rho, int k,
                                    rr_LibraryHit *hits, int *nhits);

/* the C library's free(), for the strings the library returns */
void free(void *p);
"""

ffi = cffi.FFI()
ffi.cdef(CDEF)

# beside this file in the build tree and once installed; ROOTLESS_LIBRARY
# names another build (a sanitizer build, say)
LIBRARY_PATH = os.environ.get("ROOTLESS_LIBRARY") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "librootless.so")
lib = ffi.dlopen(LIBRARY_PATH)
libc = ffi.dlopen(None)


def take_string(p):
    """A malloc'd C string as a Python str, freed; None for NULL."""
    if p == ffi.NULL:
        return None
    try:
        return ffi.string(p).decode("utf-8", "replace")
    finally:
        libc.free(p)
