"""Gait libraries (rootless library build): open one and query it."""
import json
import math
import os

from ._errors import ProblemError, raise_for
from ._ffi import ffi, lib, take_string

_ERRLEN = 1024
_TARGET_KEYS = ("x", "y", "phi")
_GAIT_KEYS = ("amplitude", "frequency", "phase_lag", "offset")


def _float(v):
    return None if math.isnan(v) else v  # NULL in the database, null in JSON


def _str(s):
    return ffi.string(s).decode("utf-8", "replace")


class Library:
    """A gait library database, opened for reading and validated.

    Library(path) -- raises ProblemError when the file is not a rootless
    library. ``kind`` is "motion" or "targets"; ``spec`` the resolved spec it
    was built for (a dict, as Problem.data). Close with close() or use it as
    a context manager."""

    def __init__(self, path):
        self.path = os.fspath(path)
        out = ffi.new("rr_Library **")
        err = ffi.new("char[]", _ERRLEN)
        st = lib.rr_library_open(self.path.encode(), out, err, _ERRLEN)
        if st != 0:
            raise_for(st, _str(err))
        self._lib = ffi.gc(out[0], lib.rr_library_close)
        self._kind = lib.rr_library_kind(self._lib)
        self.kind = _str(lib.rr_library_kind_str(self._kind))
        self.spec = json.loads(take_string(lib.rr_problem_to_json(lib.rr_library_spec(self._lib))))

    def close(self):
        """Close the database (also done when the object is collected)."""
        if self._lib is not None:
            ffi.release(self._lib)  # rr_library_close, now rather than when collected
            self._lib = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __len__(self):
        n = ffi.new("long *")
        self._check(lib.rr_library_count(self._handle(), n, ffi.NULL))
        return n[0]

    def __repr__(self):
        state = f"{len(self)} entries" if self._lib is not None else "closed"
        return f"<rootless.Library {self.kind} {self.spec.get('name', '')!r} at {self.path!r}: {state}>"

    def _handle(self):
        if self._lib is None:
            raise ValueError("the library is closed")
        return self._lib

    def _check(self, st):
        if st != 0:
            raise_for(st, _str(lib.rr_library_error(self._lib)))

    def query(self, target=None, motion=None, k=5, reached=False, heading_scale=None):
        """The k entries nearest to a target pose or to a motion per cycle
        (``rootless library query``), nearest first, as dicts.

        target        -- (x, y, phi) for a targets library (a component None is free)
        motion        -- (forward, lateral, turn) per gait cycle for a motion library
        k             -- how many, 1 to 100000
        reached       -- targets: only entries whose plan reached its target
        heading_scale -- rho (m/rad) of the metric; None: the library's default

        Each dict holds rank, distance, idx, status, the gait (amplitude,
        frequency, phase_lag, offset) and, for targets, the grid target x, y,
        phi, reached_x/y/phi, err_position, err_heading, objective, energy,
        horizon, nnodes; for motion forward, lateral, turn, speed, travelled
        (the library's distance over the measured cycles), energy, cot,
        spread, transient, settled. A missing value is None."""
        if (target is None) == (motion is None):
            raise ProblemError("give exactly one of target=(x, y, phi) and "
                               "motion=(forward, lateral, turn)")
        v = tuple(target if target is not None else motion)
        if len(v) != 3 or any(
                (x is None and motion is not None) or
                (x is not None and (isinstance(x, bool) or not isinstance(x, (int, float))
                                    or not math.isfinite(x))) for x in v):
            raise ProblemError(f"{'target' if target is not None else 'motion'}: expected three "
                               f"finite numbers{' (or None: free)' if target is not None else ''}"
                               f", got {v!r}")
        if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= 100000:
            raise ProblemError(f"k: expected an integer in [1, 100000], got {k!r}")
        if heading_scale is not None and not (isinstance(heading_scale, (int, float))
                                              and heading_scale > 0):
            raise ProblemError(f"heading_scale: expected a number > 0 (m/rad), got {heading_scale!r}")
        if motion is not None and reached:
            raise ProblemError("reached is for targets libraries")
        hits = ffi.new("rr_LibraryHit[]", k)
        n = ffi.new("int *")
        arg = ffi.new("double[3]", [math.nan if x is None else float(x) for x in v])
        rho = float(heading_scale or 0)
        h = self._handle()
        if target is not None:
            st = lib.rr_library_nearest_target(h, arg, rho, 1 if reached else 0, k, hits, n)
        else:
            st = lib.rr_library_nearest_motion(h, arg, rho, k, hits, n)
        self._check(st)
        return [self._hit(i, hits[i]) for i in range(n[0])]

    def _hit(self, i, h):
        e = h.entry
        d = {"rank": i + 1, "distance": h.distance, "idx": e.idx,
             "status": _str(lib.rr_library_status_str(e.kind, e.status))}
        if self.kind == "targets":
            d.update({k: _float(e.target[j]) for j, k in enumerate(_TARGET_KEYS)})
            d.update({"reached_" + k: _float(e.plan.reached[j]) for j, k in enumerate(_TARGET_KEYS)})
            for k in ("err_position", "err_heading", "objective", "energy", "horizon"):
                d[k] = _float(getattr(e.plan, k))
            d["nnodes"] = e.plan.nnodes
        else:
            for k in ("forward", "lateral", "turn", "speed", "energy", "cot", "spread",
                      "transient"):
                d[k] = _float(getattr(e.motion, k))
            d["travelled"] = _float(e.motion.distance)  # "distance" is the query's
            d["settled"] = bool(e.motion.settled)
        d.update({k: getattr(e.gait, k) for k in _GAIT_KEYS})
        d["message"] = _str(e.message)
        return d
