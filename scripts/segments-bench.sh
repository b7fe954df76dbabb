#!/usr/bin/env bash
# segments-bench.sh: the shipped problems over several shooting segment
# counts (results/BENCHMARKS.md "Condensed multiple shooting"). Plans
# problems/forward.yaml and problems/turn.yaml (constant gaits) and
# problems/sidestep.yaml (a schedule, plan.nodes = S + 1) with
# plan.segments S in SEGMENTS (default "1 2 3 5 10") and plan.objective
# OBJECTIVE (default none: the reach; effort: the default objective), and
# prints per plan the status, iterations, simulations (horizon equivalents,
# the verification included), RHS evaluations, wall time and the solver's
# status. Counts repeat exactly; wall times only compare within one run.
#   [SEGMENTS="1 2 ..."] [OBJECTIVE=none|effort] scripts/segments-bench.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=$(realpath "${1:-build}")/rootless
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
OBJ=${OBJECTIVE:-none}
# field of a plan result: the first "KEY": VALUE line
field() { awk -F'\t' -v k="\"$2\":" '{ for (i = 1; i < NF; i++) if ($i == k) { v = $(i + 1); gsub(/[",]/, "", v); print v; exit } }' "$1"; }
solver() { awk -F'\t' '/"solver":/ { s = 1 } s { for (i = 1; i < NF; i++) if ($i == "\"status\":") { v = $(i + 1); gsub(/[",]/, "", v); print v; exit } }' "$1"; }
printf '%-9s %3s %-12s %6s %8s %10s %8s  %s\n' problem S status iters sims rhs wall_s solver
for p in forward turn sidestep; do
  for S in ${SEGMENTS:-1 2 3 5 10}; do
    extra=()
    [ "$p" = sidestep ] && [ "$S" -gt 1 ] && extra=(--set "plan.nodes=$((S + 1))")
    rm -f "$TMP/r.json"
    "$BIN" plan "problems/$p.yaml" "${extra[@]}" --set "plan.segments=$S" --set "plan.objective=$OBJ" \
      --quiet --out "$TMP/r.json" 2>/dev/null || true
    if [ -s "$TMP/r.json" ]; then
      printf '%-9s %3s %-12s %6s %8.1f %10s %8.2f  %s\n' "$p" "$S" "$(field "$TMP/r.json" status)" \
        "$(field "$TMP/r.json" iterations)" "$(field "$TMP/r.json" simulations)" \
        "$(field "$TMP/r.json" rhs_evaluations)" "$(field "$TMP/r.json" wall_time_s)" "$(solver "$TMP/r.json")"
    else
      printf '%-9s %3s failed\n' "$p" "$S"
    fi
  done
done
