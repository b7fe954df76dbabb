"""Problem.simulate() equals `rootless simulate` to the last printed digit."""
import csv
import math
import os
import signal
import threading

import numpy as np
import pytest

import rootless
from conftest import cli, problem


def csv_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_same(tr, path):
    header, rows = csv_rows(path)
    assert list(tr.columns) == header
    assert tr.array.shape == (len(rows), len(header))
    for i, row in enumerate(rows):
        for j, cell in enumerate(row):
            v = tr.array[i, j]
            # the CSV prints %.15g; an empty cell (RPR undefined) is NaN here
            got = "" if math.isnan(v) else "%.15g" % v
            assert got == cell, f"row {i + 1}, column {header[j]}: {got!r} here, {cell!r} in the CSV"


@pytest.mark.parametrize("name,sets", [
    ("paper-8r.yaml", {}),
    ("turn.yaml", {}),
    ("forward.yaml", {"robot.links": 5, "simulation.duration": 2}),
])
def test_trajectory_equals_cli(tmp, name, sets):
    out = tmp / "cli.csv"
    args = [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    cli("simulate", problem(name), *args, "--out", str(out), "--quiet")
    tr = rootless.load(problem(name), set=sets).simulate()
    assert_same(tr, out)


def test_plan_replay_equals_cli_trajectory(tmp):
    """simulate(plan=result) is what `rootless plan --trajectory` writes."""
    out, traj = tmp / "r.json", tmp / "t.csv"
    cli("plan", problem("turn.yaml"), "--out", str(out), "--trajectory", str(traj), "--quiet")
    import json
    result = json.loads(out.read_text())
    tr = rootless.load(problem("turn.yaml")).simulate(plan=result)
    assert_same(tr, traj)
    assert tr.replay and "plan" in repr(tr)


def test_columns_and_access():
    p = rootless.load(problem("turn.yaml"), set={"simulation.duration": 0.5})
    tr = p.simulate()
    assert tr.columns == rootless.columns(p.links - 1)
    assert tr.columns[:4] == ("t", "x", "y", "phi") and tr.columns[-1] == "ke"
    assert len(tr) == 51 and tr["t"][-1] == 0.5
    assert np.array_equal(tr["x"], tr.array[:, 1])
    with pytest.raises(KeyError, match="no column 'nope'"):
        tr["nope"]
    assert tr.quadratures["effort"] > 0 and tr.stats["steps"] > 0
    assert not tr.array.flags.writeable
    assert repr(tr).startswith("<rootless.Trajectory of 'turn'") and "51 samples" in repr(tr)
    assert repr(p).startswith("<rootless.Problem 'turn'") and "9 links" in repr(p)


def test_ctrl_c_stops_a_simulation():
    """SIGINT during a long run raises KeyboardInterrupt at once (the sample
    callback lets Python's handler in), not after the run."""
    p = rootless.load(problem("paper-8r.yaml"), set={"simulation.duration": 1000})
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            p.simulate()
    finally:
        timer.cancel()


def test_version_is_the_c_librarys():
    out = cli("--version").stdout
    assert out.split()[1] == rootless.__version__
    import re
    from conftest import SRC
    with open(os.path.join(SRC, "include", "rootless", "version.h")) as f:
        nums = dict(re.findall(r"#define ROOTLESS_VERSION_(MAJOR|MINOR|PATCH) (\d+)", f.read()))
    assert rootless.__version__ == "{MAJOR}.{MINOR}.{PATCH}".format(**nums)


def test_docstrings():
    for f in (rootless.load, rootless.Problem.simulate, rootless.Problem.plan,
              rootless.Library.query, rootless.Trajectory):
        assert f.__doc__ and len(f.__doc__) > 100
    assert "FILE:LINE:COL" in rootless.load.__doc__
