"""Library(path).query() finds what `rootless library query` finds."""
import pytest

import rootless
from conftest import cli, problem

SETS = ["library.grid.amplitude.count=2", "library.grid.frequency.count=2",
        "library.grid.phase_lag.step=4", "library.grid.offset.count=1",
        "library.grid.offset.from=0", "library.grid.offset.to=0", "library.cycles=1"]


@pytest.fixture(scope="module")
def motion_db(tmp_path_factory):
    db = tmp_path_factory.mktemp("lib") / "motion.db"
    args = [a for s in SETS for a in ("--set", s)]
    cli("library", "build", problem("library/motion.yaml"), "--db", str(db), *args, "--quiet")
    return db


def table(stdout):
    lines = stdout.strip().splitlines()
    head = lines[0].split()
    return [dict(zip(head, line.split())) for line in lines[1:]]


def test_motion_query_equals_cli(motion_db):
    want = table(cli("library", "query", "--db", str(motion_db), "--motion", "0.01,0,0",
                     "--k", "3").stdout)
    with rootless.Library(motion_db) as lib:
        assert lib.kind == "motion" and len(lib) == 8
        assert repr(lib).startswith("<rootless.Library motion 'motion'") and "8 entries" in repr(lib)
        hits = lib.query(motion=(0.01, 0, 0), k=3)
    assert len(hits) == len(want) == 3
    for h, w in zip(hits, want):
        assert str(h["rank"]) == w["rank"] and str(h["idx"]) == w["idx"]
        for key in ("distance", "forward", "lateral", "turn", "speed", "amplitude",
                    "frequency", "phase_lag", "offset"):
            assert "%.8g" % h[key] == w[key], key
        assert h["status"] == "ok"


def test_query_arguments(motion_db):
    lib = rootless.Library(motion_db)
    for kwargs, match in [({}, "exactly one"), ({"motion": (1, 2)}, "three finite"),
                          ({"motion": (0, 0, 0), "k": 0}, r"\[1, 100000\]"),
                          ({"motion": (0, 0, None)}, "three finite"),
                          ({"motion": (0, 0, 0), "heading_scale": -1}, "> 0"),
                          ({"motion": (0, 0, 0), "reached": True}, "targets libraries")]:
        with pytest.raises(rootless.ProblemError, match=match):
            lib.query(**kwargs)
    lib.close()
    assert "closed" in repr(lib)
    with pytest.raises(ValueError, match="closed"):
        lib.query(motion=(0, 0, 0))
