"""The paper's robot: its serpenoid gait simulated, and a planned 90 degree turn.

Loads problems/paper-8r.yaml (the 8R robot of Li, Jiang, Xing and Zhang under
the paper's gait) and simulates it; loads problems/turn.yaml (the same robot
with damped joints), plans the gait that turns it 90 degrees to its left onto
the target, replays the planned gait, and draws the head path of both runs
with matplotlib.

As a script:    PYTHONPATH=build/python python3 examples/paper_turn.py [OUT.png]
In a notebook:  run the file as a cell from the source tree's top directory
                (with build/python on sys.path); the figure shows inline and is
                also saved to paper_turn.png.
"""
import os
import sys

import matplotlib

notebook = "ipykernel" in sys.modules  # a cell: draw inline, ignore the kernel's argv
if not notebook and "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")  # a script draws to the file, needing no display
import matplotlib.pyplot as plt
import numpy as np

import rootless

# the source tree: this file's parent, or (a notebook, which has no __file__)
# the working directory
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) if "__file__" in globals() \
    else os.getcwd()
problems = os.path.join(root, "problems")
out = sys.argv[1] if not notebook and len(sys.argv) > 1 else "paper_turn.png"

# the paper's gait, as `rootless simulate problems/paper-8r.yaml` runs it
paper = rootless.load(os.path.join(problems, "paper-8r.yaml"))
walk = paper.simulate()

# the turn: plan (as `rootless plan problems/turn.yaml`), then replay the planned gait
turn = rootless.load(os.path.join(problems, "turn.yaml"))
iterations = []
result = turn.plan(callback=lambda it: iterations.append(it["infeasibility"]))
planned = turn.simulate(plan=result)
error = result.get("error")  # absent when the plan failed: nothing was verified
print(f"{turn.name}: {result['status']} after {result['iterations']} iterations"
      + (f", error {error['position']:.2e} m, {error['heading']:.2e} rad" if error else ""))
print("gait:", ", ".join(f"{k} = {result['gait'][k]:.4f}"
                         for k in ("amplitude", "frequency", "phase_lag", "offset")))



def body(problem, tr, row):
    """The joint positions of the body at one sample (MODEL.md section 1):
    from the head tip p_0 back along each link, phi_{i+1} = phi_i + q_i."""
    n = problem.links
    length = np.broadcast_to(np.asarray(problem.data["robot"]["length"], float), (n,))
    phi = tr["phi"][row] + np.concatenate(([0.0], np.cumsum(
        [tr[f"q{j}"][row] for j in range(1, n)])))
    steps = -length[:, None] * np.column_stack((np.cos(phi), np.sin(phi)))
    start = np.array([[tr["x"][row], tr["y"][row]]])
    return np.vstack((start, start + np.cumsum(steps, axis=0)))


fig, axes = plt.subplots(1, 2, figsize=(11, 5), layout="constrained")
for ax, tr, title in ((axes[0], walk, f"{paper.name}: the paper's gait, {walk['t'][-1]:g} s"),
                      (axes[1], planned, f"{turn.name}: the planned turn, {planned['t'][-1]:g} s")):
    ax.plot(tr["x"], tr["y"], lw=1.2, label="head path")
    ax.plot(tr["comx"], tr["comy"], lw=1.0, ls="--", label="centre of mass")
    ax.plot(tr["x"][0], tr["y"][0], "o", color="k", ms=5, label="start")
    problem = paper if tr is walk else turn
    for row, shade, what in ((0, "0.65", "body at the start"), (-1, "0.25", "body at the end")):
        xy = body(problem, tr, row)
        ax.plot(xy[:, 0], xy[:, 1], "-o", color=shade, lw=1.5, ms=2.5, label=what)
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
x, y, phi = result["target"]["pose"]
axes[1].plot(x, y, "*", color="C3", ms=12, label="target")
axes[1].annotate("", xy=(x + 0.08 * np.cos(phi), y + 0.08 * np.sin(phi)), xytext=(x, y),
                 arrowprops={"arrowstyle": "->", "color": "C3"})
for ax in axes:
    ax.legend(loc="best", fontsize=8)
fig.savefig(out, dpi=120)
print("wrote", out)
