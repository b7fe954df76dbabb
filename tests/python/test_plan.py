"""Problem.plan() equals `rootless plan`, and its callback runs here."""
import json

import pytest

import rootless
from conftest import cli, problem


def without_times(d):
    d = dict(d)
    d.pop("wall_time_s")
    return d


@pytest.fixture(scope="module")
def cli_turn(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan") / "turn.json"
    cli("plan", problem("turn.yaml"), "--out", str(out), "--quiet")
    return json.loads(out.read_text())


def test_plan_equals_cli(cli_turn):
    calls = []
    r = rootless.load(problem("turn.yaml")).plan(callback=calls.append)
    assert r["status"] == cli_turn["status"] == "reached"
    assert r["gait"] == cli_turn["gait"]
    assert without_times(r) == without_times(cli_turn)
    # once per iteration, in this process, in order
    its = [c["iteration"] for c in calls]
    assert its == list(range(len(its))) and its[-1] == r["iterations"]
    assert all(set(c) == {"start", "starts", "iteration", "objective", "infeasibility",
                          "elapsed"} for c in calls)
    # the result's history is what the callback saw, iteration by iteration
    assert [(h["start"], h["iteration"], h["objective"], h["infeasibility"]) for h in r["history"]] \
        == [(c["start"], c["iteration"], c["objective"], c["infeasibility"]) for c in calls]
    assert r["history"][-1]["objective"] == r["objective"]["solver_value"]


def test_target_and_solver_equal_cli(tmp):
    out = tmp / "r.json"
    cli("plan", problem("turn.yaml"), "--target", "-0.3,0.35,free", "--solver", "nlopt:cobyla",
        "--set", "plan.nlopt.maxeval=40", "--out", str(out), "--quiet", code=3)
    p = rootless.load(problem("turn.yaml"), set={"plan.nlopt.maxeval": 40})
    r = p.plan(target=(-0.3, 0.35, None), solver="nlopt:cobyla")
    want = json.loads(out.read_text())
    assert r["status"] == want["status"] and r["gait"] == want["gait"]
    assert without_times(r) == without_times(want)
    assert r["target"]["pose"][2] is None


def test_callback_stops_the_plan():
    seen = []

    def stop_at_1(progress):
        seen.append(progress["iteration"])
        return progress["iteration"] >= 1

    r = rootless.load(problem("turn.yaml")).plan(callback=stop_at_1)
    assert seen[-1] == 1
    assert r["solver"]["status"] == "User_Requested_Stop" and r["iterations"] == 1
    assert r["status"] == "not_reached" and r["partial"] is False


def test_callback_exception_propagates():
    def boom(progress):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        rootless.load(problem("turn.yaml")).plan(callback=boom)


def test_callback_sees_every_start_here():
    """With several starts the callback still runs in this process (the
    starts one after another), for each of them."""
    seen = set()
    p = rootless.load(problem("turn.yaml"), set={"plan.starts": 2, "plan.ipopt.max_iter": 2})
    r = p.plan(callback=lambda it: seen.add((it["start"], it["starts"])))
    assert {s for s, _ in seen} == {0, 1} and {n for _, n in seen} == {2}
    assert r["starts"]["run"] == 2 and r["problem"]["plan"]["threads"] == 1
