#!/usr/bin/env bash
# library-bench.sh: entries per second of `rootless library build` with 1 and
# 2 jobs and with mpirun -np 2, for the shipped motion and targets specs
# (results/BENCHMARKS.md). Each configuration builds a fresh database REPS
# times (default 3); the line shows the median wall time of the whole command
# (start-up, database creation and every commit included), entries/s from it,
# the CPU time (user + sys, all processes) and the load average before the run.
#   scripts/library-bench.sh [BUILD_DIR] [REPS]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build}/rootless
REPS=${2:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
entries() { "$BIN" library info --db "$1" | awk '/^stored/ { print $2 }'; }
one() { # LABEL SPEC PREFIX ARGS: REPS fresh builds of `PREFIX rootless library build SPEC ARGS`
  local label=$1 spec=$2 prefix=$3 args=$4
  local walls=() cpus=() load n
  load=$(cut -d' ' -f1 /proc/loadavg)
  for r in $(seq "$REPS"); do
    rm -f "$TMP"/b.db*
    local t0 t1 c0 c1
    t0=$(date +%s.%N)
    c0=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
    # shellcheck disable=SC2086
    $prefix "$BIN" library build "$spec" --db "$TMP/b.db" --quiet $args
    t1=$(date +%s.%N)
    c1=$(awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat)
    walls+=("$(echo "$t1 - $t0" | bc -l)")
    cpus+=("$(echo "($c1 - $c0) / $(getconf CLK_TCK)" | bc -l)")
  done
  n=$(entries "$TMP/b.db")
  local wall cpu
  wall=$(printf '%s\n' "${walls[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  cpu=$(printf '%s\n' "${cpus[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  printf '| %-44s | %5d | %8.2f | %8.2f | %8.2f | %5s |\n' "$label" "$n" "$wall" "$(echo "$n / $wall" | bc -l)" "$cpu" "$load"
}
echo "| configuration | entries | wall (s) | entries/s | CPU (s) | load |"
echo "|---|---|---|---|---|---|"
for spec in problems/library/motion.yaml problems/library/targets.yaml; do
  k=$(basename "$spec" .yaml)
  one "$k: --jobs 1" "$spec" "" "--jobs 1"
  one "$k: --jobs 2" "$spec" "" "--jobs 2"
  [ "$k" = motion ] && one "$k: --jobs 2 --workers processes" "$spec" "" "--jobs 2 --workers processes"
  if "$BIN" library build --help | grep -q "(available in this build)"; then
    one "$k: mpirun -np 2 (--jobs 1 on rank 0)" "$spec" "mpirun --oversubscribe -np 2" "--jobs 1"
  fi
done
