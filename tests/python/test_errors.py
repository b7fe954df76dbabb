"""Bad input raises ProblemError (a ValueError) with the CLI's message."""
import pytest

import rootless
from conftest import cli, problem


def cli_message(*args):
    """The message `rootless simulate` prints for bad input (exit 2)."""
    err = cli("simulate", *args, "--quiet", code=2).stderr.strip()
    assert err.startswith("rootless simulate: ")
    return err[len("rootless simulate: "):]


def test_bad_file_has_the_cli_message(tmp):
    bad = tmp / "bad.yaml"
    bad.write_text("robot:\n  links: 9\n  length: -0.1\n  mass: 0.1\n  inertia: 0.1\n")
    with pytest.raises(rootless.ProblemError) as e:
        rootless.load(bad)
    assert str(e.value) == cli_message(str(bad))
    assert str(e.value).startswith(f"{bad}:3:11: robot.length")
    assert isinstance(e.value, ValueError)
    assert e.value.key == "robot.length" and e.value.line == 3 and e.value.column == 11


def test_bad_override_has_the_cli_message():
    with pytest.raises(rootless.ProblemError) as e:
        rootless.load(problem("paper-8r.yaml"), set={"robot.links": 1})
    assert str(e.value) == cli_message(problem("paper-8r.yaml"), "--set", "robot.links=1")
    with pytest.raises(rootless.ProblemError) as e:
        rootless.load(problem("paper-8r.yaml"), set=["friction.model=ice"])
    assert str(e.value) == cli_message(problem("paper-8r.yaml"), "--set", "friction.model=ice")


def test_missing_file():
    with pytest.raises(rootless.ProblemError) as e:
        rootless.load("/no/such/problem.yaml")
    assert str(e.value) == cli_message("/no/such/problem.yaml")


@pytest.mark.parametrize("sets,match", [
    ({"robot.links": float("nan")}, "finite"),
    ({"": 1}, "dotted key"),
    ({"robot.links": object()}, "expected a number"),
])
def test_bad_python_values(sets, match):
    with pytest.raises(rootless.ProblemError, match=match):
        rootless.load(problem("paper-8r.yaml"), set=sets)


def test_bad_plan_arguments():
    p = rootless.load(problem("turn.yaml"))
    with pytest.raises(rootless.ProblemError, match=r"expected \(x, y, phi\)"):
        p.plan(target=(1, 2))
    with pytest.raises(rootless.ProblemError, match="plan.solver"):
        p.plan(solver="nlopt:nope")


def test_not_a_library(tmp):
    f = tmp / "x.db"
    f.write_text("not a database")
    with pytest.raises(rootless.ProblemError) as e:
        rootless.Library(f)
    err = cli("library", "info", "--db", str(f), code=2).stderr.strip()
    assert str(e.value) in err
