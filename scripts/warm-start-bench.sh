#!/usr/bin/env bash
# warm-start-bench.sh: simulations of warm-started plans (issue 14.3,
# results/BENCHMARKS.md "Warm starts"). Builds the shipped targets library
# (problems/library/targets.yaml) unless DB exists, then plans
# problems/forward.yaml to targets inside its grid three ways: from the
# library with the Gauss-Newton correction (the default, plan.newton true),
# from the library with Ipopt alone (plan.newton false), and cold (no warm
# start). Prints per target the simulations (horizon equivalents, the
# verification included), the solver status and the verified effort of each;
# counts, not times, so the numbers repeat on a busy machine. COLD=1 adds the
# cold plans (slow: up to 1000 simulations each); TARGETS="X,Y ..." picks targets.
#   [COLD=1] [TARGETS=...] scripts/warm-start-bench.sh [BUILD_DIR] [DB]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=$(realpath "${1:-build}")/rootless
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
DB=${2:-$TMP/targets.db}
[ -s "$DB" ] || "$BIN" library build problems/library/targets.yaml --db "$DB" --jobs 2 --quiet
# field of a plan result: the first "KEY": VALUE line
field() { awk -F'\t' -v k="\"$2\":" '{ for (i = 1; i < NF; i++) if ($i == k) { v = $(i + 1); gsub(/[",]/, "", v); print v; exit } }' "$1"; }
effort() { awk '/"objective":/ { o = 1 } o && /"value":/ { v = $2; gsub(/,/, "", v); print v; exit }' "$1"; }
printf '%-18s | %-34s | %-34s | %s\n' target "library, plan.newton true" "library, plan.newton false" "${COLD:+cold}"
printf '%-18s | %-34s | %-34s | %s\n' "" "sims status/solver effort" "sims status/solver effort" "${COLD:+sims status/solver effort}"
for t in ${TARGETS:-0.27,-0.02 0.22,0.03 0.28,0.01 0.21,-0.04 0.29,-0.03 0.26,0.02 0.23,-0.01 0.25,0}; do
  row=""
  for how in "--library $DB" "--library $DB --set plan.newton=false" ${COLD:+""}; do
    # shellcheck disable=SC2086
    if "$BIN" plan problems/forward.yaml $how --target "$t,free" --quiet --out "$TMP/r.json" 2>/dev/null ||
      [ -s "$TMP/r.json" ]; then
      st=$(awk -F'\t' '/"solver":/ { s = 1 } s { for (i = 1; i < NF; i++) if ($i == "\"status\":") { v = $(i + 1); gsub(/[",]/, "", v); print v; exit } }' "$TMP/r.json")
      cell="$(field "$TMP/r.json" simulations) $(field "$TMP/r.json" status)/$st $(effort "$TMP/r.json")"
    else
      cell="failed"
    fi
    row="$row | $(printf '%-34s' "$cell")"
    rm -f "$TMP/r.json"
  done
  printf '%-18s%s\n' "$t" "$row"
done
