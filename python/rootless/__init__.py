"""rootless: simulate and plan gaits of snake-like rootless robots.

A Python interface to the rootless C library (the same library the
``rootless`` command-line program uses), with numpy arrays:

    import rootless
    p = rootless.load("problems/turn.yaml", set={"robot.links": 9})
    tr = p.simulate()                      # a Trajectory: tr.columns, tr.array, tr["x"]
    result = p.plan(target=(-0.35, 0.4, 1.5708))   # a dict, as `rootless plan --out` writes
    planned = p.simulate(plan=result)      # the planned motion
    hits = rootless.Library("turns.db").query(target=(0.3, 0.2, 0.5), k=5)

Errors: ProblemError (a ValueError) for bad input, with the command line's
``FILE:LINE:COL: key: reason`` message; SimulationError for numerical
failures; KeyboardInterrupt stops a simulation or a plan at once.
"""
from ._errors import ProblemError, RootlessError, SimulationError
from ._ffi import ffi as _ffi, lib as _lib
from ._library import Library
from ._problem import Problem, load
from ._trajectory import Trajectory, columns

__version__ = _ffi.string(_lib.rr_version()).decode()  # the C library's (rootless/version.h)

__all__ = ["load", "Problem", "Trajectory", "Library", "columns", "ProblemError",
           "RootlessError", "SimulationError", "__version__"]
