"""Problems: load a problem file, simulate it, plan it."""
import json
import math
import os

from ._errors import ProblemError, RootlessError, raise_for
from ._ffi import ffi, lib, take_string
from ._trajectory import Trajectory, simulate

_ERRLEN = 1024


def _override(key, value):
    """One ``key=value`` override from a Python value (str: as written, YAML)."""
    if not isinstance(key, str) or not key or "=" in key:
        raise ProblemError(f"set: expected a dotted key such as 'robot.links', got {key!r}")
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, (int, float)):
        text = _number(value)
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(_number(v) if isinstance(v, (int, float)) else str(v)
                               for v in value) + "]"
    elif isinstance(value, str):
        text = value
    else:
        raise ProblemError(f"set: {key}: expected a number, string or list, got {value!r}")
    return f"{key}={text}"


def _number(v):
    if isinstance(v, bool) or not math.isfinite(v):
        raise ProblemError(f"expected a finite number, got {v!r}")
    return repr(int(v)) if isinstance(v, int) else repr(float(v))  # repr: round-trips


def _load(path, sets):
    path = os.fspath(path)
    enc = [ffi.new("char[]", s.encode()) for s in sets]
    arr = ffi.new("const char *[]", enc) if enc else ffi.NULL
    out = ffi.new("rr_Problem **")
    err = ffi.new("rr_ProblemError *")
    st = lib.rr_problem_load(path.encode(), arr, len(enc), out, err)
    if st != 0:
        if st == -2:
            raise MemoryError("out of memory loading " + path)
        raise ProblemError(ffi.string(err.message).decode("utf-8", "replace"), st,
                           ffi.string(err.key).decode("utf-8", "replace"), err.line, err.column)
    return ffi.gc(out[0], lib.rr_problem_free)


def load(path, set=None):
    """Load a problem file (YAML, as ``rootless simulate PATH`` reads it).

    path -- the problem file.
    set  -- overrides applied before validation, as ``--set KEY=VALUE``: a
            mapping {"robot.links": 5, "nominal.type": "PPR"} or a list of
            "KEY=VALUE" strings. A string value is YAML flow syntax
            ("[0, 0, 1.57]"); numbers and lists of numbers are written exactly.

    Returns a Problem. Raises ProblemError (a ValueError) with the command
    line's message, ``FILE:LINE:COL: key: reason``, when the file or an
    override is wrong.

    >>> p = rootless.load("problems/paper-8r.yaml", set={"simulation.duration": 1})
    >>> p.simulate()["x"][-1]
    """
    if set is None:
        sets = []
    elif isinstance(set, dict):
        sets = [_override(k, v) for k, v in set.items()]
    elif isinstance(set, (list, tuple)):
        sets = [str(s) for s in set]
    else:
        raise ProblemError(f"set: expected a dict or a list of 'KEY=VALUE', got {set!r}")
    return Problem(_load(path, sets), os.fspath(path), sets)


class Problem:
    """A loaded problem: robot, ground, drive, gait, initial pose, simulation
    settings and (for planning) a target. Made by rootless.load().

    ``data`` is the fully resolved problem (every default filled in) as a
    dict of the problem file's sections; ``name``, ``source`` and ``links``
    are the most used of it."""

    def __init__(self, handle, source, sets):
        self._p = handle
        self._sets = list(sets)
        self.source = source
        self.data = json.loads(take_string(lib.rr_problem_to_json(handle)))
        self.name = self.data.get("name", "")
        self.links = int(self.data["robot"]["links"])

    def __repr__(self):
        sim = self.data["simulation"]
        sets = f" with {len(self._sets)} override{'s' if len(self._sets) != 1 else ''}" \
            if self._sets else ""
        return (f"<rootless.Problem {self.name or '(unnamed)'!r} from {self.source!r}{sets}: "
                f"{self.links} links, {self.data['nominal']['type']}, "
                f"{self.data['drive']['type']} drive, {sim['duration']:g} s>")

    def simulate(self, plan=None):
        """Simulate the problem from its initial pose; returns a Trajectory.

        plan -- None: the problem's own gait over simulation.duration (what
                ``rootless simulate`` writes). A plan result (the dict
                Problem.plan returns, or a plan JSON file read with json.load):
                its gait over its horizon at the plan's verification
                tolerances (what ``rootless plan --trajectory`` writes).

        Raises SimulationError when the integration fails or a value is not
        finite, KeyboardInterrupt on Ctrl-C (the run stops at once)."""
        return simulate(self, plan)

    def plan(self, target=None, solver=None, callback=None):
        """Plan a gait that takes the robot to a target pose (``rootless plan``).

        target   -- (x, y, phi) in m, m, rad (a component None is free), or
                    None for the problem's target.pose.
        solver   -- "ipopt" or "nlopt:ALG" (cobyla, bobyqa, neldermead, sbplx,
                    direct, crs2, isres), as ``--solver``; None: the problem's
                    plan.solver (ipopt unless the file says otherwise).
        callback -- None, or a function called once per solver iteration, in
                    this process, with a dict (start, starts, iteration,
                    objective, infeasibility, elapsed); returning True stops
                    the solver, whose last point is verified and returned
                    (solver status User_Requested_Stop). With a callback,
                    several starts (plan.starts) run one after another here
                    instead of in worker processes (plan.threads is set to 1).

        Ctrl-C stops the plan with KeyboardInterrupt (with several starts and
        no callback, once the worker processes end).

        Returns the result as a dict, equal to the JSON that ``rootless plan
        --out`` writes: status ("reached", "not_reached", "infeasible",
        "failed", or "interrupted" with partial True when the callback stopped
        it), reached and error (absent when failed: no verification run
        ended), gait, horizon, objective, ...,
        and the resolved problem. A target that is not reached is a result, not
        an exception. Raises ProblemError for bad input."""
        sets = list(self._sets)
        if target is not None:
            target = tuple(target)
            if len(target) != 3:
                raise ProblemError(f"target: expected (x, y, phi), got {target!r}")
            sets.append("target.pose=[" + ", ".join(
                "free" if v is None else _number(v) for v in target) + "]")
        if solver is not None:
            if not isinstance(solver, str):
                raise ProblemError(f"solver: expected a name such as 'ipopt', got {solver!r}")
            sets.append("plan.solver=" + json.dumps(solver))  # a quoted YAML scalar
        parallel = self.data["plan"]["starts"] > 1
        if callback is not None and parallel:
            sets.append("plan.threads=1")  # the starts in this process, the callback too
        p = _load(self.source, sets)
        # a Python callback (the user's, or one that only lets Ctrl-C in) runs
        # only where it is in this process
        return _plan(p, callback, callback is not None or not parallel)


def _plan(p, callback, in_process):
    caught = []

    def on_progress(prog, user):
        if callback is None:
            return 0
        stop = callback({"start": prog.start, "starts": prog.starts,
                         "iteration": prog.iteration, "objective": prog.objective,
                         "infeasibility": prog.infeasibility, "elapsed": prog.elapsed})
        return 1 if stop else 0

    def on_error(exc, value, tb):
        caught.append(value)
        return 1  # stop the plan; the exception is raised once it has

    cb = ffi.callback("rr_PlanCallback", on_progress, onerror=on_error) if in_process else ffi.NULL
    r = ffi.new("rr_PlanResult *")
    err = ffi.new("char[]", _ERRLEN)
    try:
        st = lib.rr_problem_plan(p, ffi.NULL, cb, ffi.NULL, ffi.NULL, r, err, _ERRLEN)
        if caught:
            raise caught[0]
        message = ffi.string(err).decode("utf-8", "replace")
        if st == -8:  # stopped by the callback
            if r.params == ffi.NULL:
                raise RootlessError("the callback stopped the plan before any start had "
                                    "finished; no result", st)
            starts = json.loads(take_string(lib.rr_problem_to_json(p)))["plan"]["starts"]
            r.message = (f"interrupted before all {starts} starts finished: the best "
                         f"finished start ({ffi.string(lib.rr_plan_status_str(r.status)).decode()})"
                         ).encode()[:511]
            return _result(r, p, 1)
        if st != 0:
            raise_for(st, message)
        return _result(r, p, 0)
    finally:
        lib.rr_plan_result_free(r)


def _result(r, p, partial):
    text = take_string(lib.rr_result_to_json(r, p, partial))
    if text is None:
        raise MemoryError("out of memory writing the plan result")
    return json.loads(text)
