#!/usr/bin/env python3
"""stall-replay.py RUNS_DIR: replay other stall rules on the recorded Ipopt
histories of a reach-race bench run (the runs/ directory `rootless bench`
leaves, one result JSON per plan).

The capped reach from a map guess stops (`Stalled`) from iteration FROM on at
the first iteration whose least violation so far is not below RATIO times the
least WINDOW iterations earlier (src/solve_ipopt.c; shipped: 10, 0.5, 10).
For each rule this prints how many Ipopt iterations it would have cut from
the starts that did not win, and which winning starts (the one a reached
plan returned) it would have stopped before they reached. A replay, not a
re-run: a start stopped earlier could change which later start runs, so the
lost winners are what the rule puts at risk, not a count of lost plans."""
import collections
import glob
import json
import os
import sys

RULES = [(10, 0.5, 10), (7, 0.5, 7), (6, 0.6, 6), (5, 0.5, 5), (5, 0.7, 5), (5, 0.5, 8),
         (4, 0.5, 6)]


def stop_at(viol, window, ratio, first):
    least, low = [], float("inf")
    for i, x in enumerate(viol):
        low = min(low, x)
        least.append(low)
        if i >= first and i >= window and not least[i] < ratio * least[i - window]:
            return i
    return None


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit("usage: stall-replay.py RUNS_DIR (a rootless bench run's runs/)")
    plans = []
    for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.ipopt.reach.json"))):
        with open(f) as fh:
            r = json.load(fh)
        starts = collections.OrderedDict()
        for e in r.get("history", []):
            if e["phase"] == 0:
                starts.setdefault(e["start"], []).append(e["infeasibility"])
        plans.append((os.path.basename(f).split(".")[0], r["status"], r["starts"].get("best"), starts))
    print(f"{len(plans)} plans")
    print("| window, ratio, from | iterations cut from starts that did not win | winning starts stopped before they reached |")
    print("|---|---|---|")
    for window, ratio, first in RULES:
        cut = total = 0
        lost = []
        for name, status, best, starts in plans:
            for k, viol in starts.items():
                its = len(viol) - 1
                if its < 1:
                    continue  # landed by Gauss-Newton: one entry
                total += its
                s = stop_at(viol, window, ratio, first)
                if s is None or s >= its:
                    continue
                if status == "reached" and k == best:
                    lost.append(f"{name} (start {k + 1}: at {s} of {its})")
                else:
                    cut += its - s
        print(f"| {window}, {ratio}, {first} | {cut} of {total} | {len(lost)}: {'; '.join(lost) or '-'} |")


if __name__ == "__main__":
    main()
