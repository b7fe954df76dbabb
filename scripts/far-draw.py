#!/usr/bin/env python3
"""far-draw.py: draw a fresh set of far targets that nobody tuned the planner for.

    python3 scripts/far-draw.py [--rootless ./build/rootless] [--seed 1] [--count 12] OUTDIR

problems/far is what the planner's far-target work was measured on; a change
judged on it alone may be tuned to it. This draws another set the same way:
on the same three robots (their files' robot, friction, drive and initial
state, read from problems/far), a constant gait drawn at random inside the
default plan bounds, a horizon drawn from 10 to 30 s, the gait simulated over
it (rootless simulate at rtol 1e-10, as problems/far/check.sh does) and its
end head pose made the target, with the heading imposed on every other file.
Draws that end under 1.5 or over 10 body lengths from the start are drawn
again. Every file keeps the generic initial gait of problems/far and the
default plan settings but the horizon, and names its gait in a comment in
problems/far's form, so problems/far/check.sh checks these files too.

OUTDIR must not exist (nothing is overwritten); it is made, and holds only
the drawn files. Exit 0, or 1 with a message when a simulation fails, 2 on a
bad argument. The same seed draws the same set.
"""
import argparse
import math
import os
import random
import subprocess
import sys
import tempfile

ROBOTS = ("r8", "heavy10", "rod12")
# the robot's own lines of its problems/far files, read from this one
SOURCE = {"r8": "r8-ahead-20s.yaml", "heavy10": "heavy10-back-12s.yaml",
          "rod12": "rod12-ahead-10s.yaml"}
KEYS = ("robot:", "nominal:", "friction:", "drive:", "gait:", "initial:")
# the default plan bounds (rootless/plan.h), drawn inside with a margin, and
# |A| + |gamma| within the default joint limit q_max 1.2 rad
A_RANGE, OMEGA_RANGE, GAMMA_RANGE = (0.2, 0.95), (1.0, 11.0), (-0.3, 0.3)
Q_MAX = 1.2


def robot_lines(far_dir, robot):
    path = os.path.join(far_dir, SOURCE[robot])
    with open(path, encoding="utf-8") as f:
        lines = [ln.rstrip("\n") for ln in f if ln.startswith(KEYS)]
    if len(lines) != len(KEYS):
        sys.exit(f"far-draw.py: {path}: expected one line each of {', '.join(KEYS)}")
    body = None
    for ln in lines:
        if ln.startswith("robot:"):
            fields = dict((k.strip(), v.strip()) for k, v in
                          (kv.split(":") for kv in ln[len("robot:"):].strip(" {}").split(",")))
            body = int(fields["links"]) * float(fields["length"])
    return lines, body


def end_pose(rootless, text, gait, T, tmp):
    prob = os.path.join(tmp, "p.yaml")
    with open(prob, "w", encoding="utf-8") as f:
        f.write(text)
    out = os.path.join(tmp, "t.csv")
    A, w, b, g = gait
    cmd = [rootless, "simulate", prob, "--quiet", "--out", out,
           "--set", f"gait.amplitude={A!r}", "--set", f"gait.frequency={w!r}",
           "--set", f"gait.phase_lag={b!r}", "--set", f"gait.offset={g!r}",
           "--set", f"simulation.duration={T!r}", "--set", f"simulation.output_step={T!r}",
           "--set", "simulation.rtol=1e-10", "--set", "simulation.atol=1e-12"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"far-draw.py: rootless simulate failed (exit {run.returncode}): {run.stderr.strip()}")
    with open(out, encoding="utf-8") as f:
        last = f.read().strip().splitlines()[-1].split(",")
    return float(last[1]), float(last[2]), float(last[3])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="See the module's docstring (the file's head) for what is drawn.")
    ap.add_argument("outdir")
    ap.add_argument("--rootless", default="rootless", help="the rootless binary (default: rootless on PATH)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--count", type=int, default=12, help="files to draw (default 12)")
    ap.add_argument("--far", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                                  "problems", "far"),
                    help="problems/far, whose robots are used (default: the checkout's)")
    a = ap.parse_args()
    if a.count < 1 or a.count > 1000:
        ap.error("--count must be 1 to 1000")
    if os.path.lexists(a.outdir):
        ap.error(f"{a.outdir} exists: name a new directory")
    rng = random.Random(a.seed)
    robots = {r: robot_lines(a.far, r) for r in ROBOTS}
    drawn = []
    with tempfile.TemporaryDirectory() as tmp:
        tries = 0
        while len(drawn) < a.count:
            tries += 1
            if tries > 50 * a.count:
                sys.exit("far-draw.py: too many draws ended nearer than 1.5 or beyond 10 body lengths")
            robot = ROBOTS[len(drawn) % len(ROBOTS)]
            lines, body = robots[robot]
            A = rng.uniform(*A_RANGE)
            gamma = rng.uniform(*GAMMA_RANGE)
            if A + abs(gamma) > Q_MAX:
                continue
            gait = (round(A, 4), round(math.exp(rng.uniform(*map(math.log, OMEGA_RANGE))), 4),
                    round(rng.uniform(-math.pi, math.pi), 4), round(gamma, 4))
            T = rng.choice((10, 12, 15, 20, 25, 30))
            text = "\n".join(lines) + f"\nsimulation: {{duration: {T}, output_step: 0.01, rtol: 1.0e-8, " \
                "atol: 1.0e-10, method: bdf}\n"
            x, y, phi = end_pose(a.rootless, text, gait, T, tmp)
            dist = math.hypot(x, y)
            if not 1.5 * body <= dist <= 10 * body:
                continue
            heading = len(drawn) % 2 == 0
            drawn.append((robot, body, gait, T, (x, y, phi), heading, text, dist))
    os.makedirs(a.outdir)
    for i, (robot, body, gait, T, (x, y, phi), heading, text, dist) in enumerate(drawn):
        name = f"draw{a.seed}-{i + 1:02d}-{robot}-{T}s"
        pose = f"[{x:.6f}, {y:.6f}, {phi:.6f}]" if heading else f"[{x:.6f}, {y:.6f}, free]"
        imposed = "heading imposed" if heading else "heading free"
        with open(os.path.join(a.outdir, name + ".yaml"), "x", encoding="utf-8") as f:
            f.write(f"# {name}: a drawn far target (scripts/far-draw.py --seed {a.seed}), "
                    f"{dist:.2f} m ({dist / body:.1f} body lengths of {body:g} m) away in {T} s,\n"
                    f"# {imposed}.\n#\n"
                    f"# Reachable: it is the end head pose of the constant gait\n"
                    f"# (A, omega, beta, gamma) = ({gait[0]}, {gait[1]}, {gait[2]}, {gait[3]}), inside the "
                    f"default bounds,\n# simulated for {T} s from this initial state (rootless simulate "
                    f"at rtol 1e-10).\n# The initial gait is problems/far's generic one.\n"
                    f"name: {name}\ndescription: \"{robot}, {dist:.2f} m ({dist / body:.1f} body lengths) "
                    f"in {T} s, {imposed}\"\n{text}target:\n  pose: {pose}\nplan:\n  horizon: {T}\n"
                    f"expect: reachable\n")
    print(f"far-draw.py: {len(drawn)} files in {a.outdir} (seed {a.seed}, {tries} draws)")


if __name__ == "__main__":
    main()
