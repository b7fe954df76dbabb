"""Trajectories: a simulation's samples as a numpy array."""
import json

import numpy as np

from ._errors import ProblemError, raise_for
from ._ffi import ffi, lib

QUADRATURES = ("effort", "energy", "drive_work", "friction_work")  # rootless/sim.h order


def columns(nj):
    """The trajectory columns for a robot of nj joints (the CSV header's names)."""
    buf = ffi.new("char[]", 32)
    out = []
    for i in range(lib.rr_trajectory_ncols(nj)):
        lib.rr_trajectory_column_name(nj, i, buf, 32)
        out.append(ffi.string(buf).decode())
    return tuple(out)


class Trajectory:
    """The samples of one simulation, one row per output time.

    columns      the column names, those of the trajectory CSV (t, x, y, phi,
                 q1.., dx, .., tau1.., ke; see rootless/trajectory.h)
    array        a numpy array (rows x columns); NaN where the CSV leaves a
                 cell empty (the RPR coordinates on the base point)
    trajectory["x"]  one column (a view into array)
    quadratures  {"effort", "energy", "drive_work", "friction_work"} over the run
    stats        the integrator's counts (steps, rhs_evals, ...)
    """

    def __init__(self, problem, array, cols, result, replay):
        self.problem = problem
        self.array = array
        self.array.flags.writeable = False
        self.columns = cols
        self._index = {c: i for i, c in enumerate(cols)}
        self.replay = replay
        self.quadratures = {k: result.quad[i] for i, k in enumerate(QUADRATURES)}
        self.stats = {k: getattr(result.stats, k) for k in (
            "steps", "rhs_evals", "jac_evals", "lin_setups", "nonlin_iters", "err_fails")}
        self.wall_time = result.wall_time

    def __getitem__(self, name):
        try:
            return self.array[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {', '.join(self.columns)}") \
                from None

    def __len__(self):
        return self.array.shape[0]

    def __repr__(self):
        what = "a plan's gait" if self.replay else "its gait"
        t = self.array[:, 0]
        return (f"<rootless.Trajectory of {self.problem.name or self.problem.source!r} under "
                f"{what}: {len(self)} samples x {len(self.columns)} columns, "
                f"t = {t[0]:g} .. {t[-1]:g} s>")


def _plan_result(plan):
    """A plan result dict (or its JSON text) as an rr_PlanResult (owned by the caller)."""
    text = plan if isinstance(plan, str) else json.dumps(plan)
    r = ffi.new("rr_PlanResult *")
    err = ffi.new("char[]", 512)
    st = lib.rr_result_parse_json(text.encode(), b"plan", r, err, 512)
    if st != 0:
        lib.rr_plan_result_free(r)
        raise ProblemError(ffi.string(err).decode("utf-8", "replace"), st)
    return r


def simulate(problem, plan=None):
    r = _plan_result(plan) if plan is not None else ffi.NULL
    try:
        n = lib.rr_problem_nsamples(problem._p, r)
        cols = columns(problem.links - 1)
        array = np.empty((n, len(cols)))
        caught = []

        # a Python call per sample lets Ctrl-C in: its KeyboardInterrupt stops the run
        def on_sample(o, y, user):
            return 0

        def on_error(exc, value, tb):
            caught.append(value)
            return 1

        cb = ffi.callback("rr_SampleFn", on_sample, onerror=on_error)
        res = ffi.new("rr_RunResult *")
        st = lib.rr_problem_simulate(problem._p, r, ffi.cast("double *", ffi.from_buffer(array)),
                                     n, cb, ffi.NULL, ffi.NULL, res)
        if caught:
            raise caught[0]
        if st != 0:
            raise_for(st, f"{problem.source}: " + ffi.string(res.message).decode("utf-8", "replace"))
        return Trajectory(problem, array, cols, res, plan is not None)
    finally:
        if r != ffi.NULL:
            lib.rr_plan_result_free(r)
