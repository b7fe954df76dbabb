#!/bin/sh
# valgrind-check.sh BUILD_DIR: rootless simulate and rootless plan on shipped
# problems under valgrind memcheck, shortened (a fraction of a second
# simulated, two or three Ipopt iterations) so that the whole runs in a few
# minutes. Fails on any memcheck error: an invalid read or write, a use of
# an uninitialised value, a bad free, or a leak that is definitely,
# indirectly or possibly lost. "Still reachable" blocks are not errors: the
# ones seen are libgomp's thread pool and Ipopt's static registries, alive at
# exit by design. tests/valgrind.supp holds the one suppression, for the TLS
# of libgomp's pool threads, which is "possibly lost" (never our code).
set -eu
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/valgrind-check.sh BUILD_DIR}
bin="$build/rootless"
out=$(mktemp -d "${TMPDIR:-/tmp}/rootless-valgrind.XXXXXX")
trap 'rm -rf "$out"' EXIT
command -v valgrind >/dev/null || { echo "valgrind-check.sh: valgrind not found (apt-get install valgrind)" >&2; exit 1; }

status=0
# check EXIT NAME ARGS...: rootless ARGS under memcheck; EXIT is a regex (0|3)
check() {
  want=$1 name=$2
  shift 2
  log="$out/$name.log"
  set +e
  valgrind --quiet --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --track-origins=yes \
    --suppressions=tests/valgrind.supp --error-exitcode=99 --log-file="$log" "$bin" "$@" >/dev/null 2>"$out/$name.err"
  got=$?
  set -e
  if [ "$got" = 99 ] || [ -s "$log" ]; then
    echo "valgrind-check: $name: memcheck errors:" >&2
    cat "$log" >&2
    status=1
  elif ! echo "$got" | grep -Eqx "$want"; then
    echo "valgrind-check: $name: exit $got, expected $want:" >&2
    cat "$out/$name.err" >&2
    status=1
  else
    echo "valgrind-check: $name: clean (exit $got)"
  fi
}

check 0 simulate-paper-8r simulate problems/paper-8r.yaml --set simulation.duration=0.3 \
  --out "$out/paper.csv"
check 0 simulate-dense-coulomb simulate problems/forward.yaml --set simulation.duration=0.2 \
  --set simulation.linear_solver=dense --set friction.model=coulomb --out "$out/coulomb.csv"
check 0 analyze-paper-8r analyze problems/paper-8r.yaml --set simulation.duration=0.2 --at 0.1
# the planner stopped after a few iterations: a complete result, reached or not (0 or 3)
check '0|3' plan-forward plan problems/forward.yaml --set plan.ipopt.max_iter=3 --quiet \
  --out "$out/forward.json" --trajectory "$out/forward.csv"
check '0|3' plan-sidestep-schedule plan problems/sidestep.yaml --set plan.ipopt.max_iter=2 --quiet \
  --out "$out/sidestep.json"
check '0|3' plan-turn-segments plan problems/turn.yaml --set plan.segments=3 --set plan.threads=2 \
  --set plan.ipopt.max_iter=2 --quiet --out "$out/turn.json"
# the reach race's own guess, landed by Levenberg-Marquardt (plan_newton.c)
check 0 plan-reach-lm plan problems/bench/turn-right-45-soft-k1e2.yaml --set plan.objective=none \
  --quiet --out "$out/lm.json"
# a reach first from the gait-cycle map, polished by the descent along the constraints (plan_descent.c)
check 0 plan-descent plan problems/far/heavy10-back-12s.yaml --quiet --out "$out/descent.json"
# failure paths free what they made
check 2 simulate-bad-input simulate problems/paper-8r.yaml --set robot.links=1
check 3 simulate-singular simulate problems/paper-8r.yaml --set initial.head=[0,0,0] \
  --out "$out/singular.csv"
exit $status
