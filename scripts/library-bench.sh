#!/usr/bin/env bash
# library-bench.sh: entries per second of `rootless library build` with 1 and
# 2 jobs and with mpirun -np 2, for the shipped motion and targets specs
# (results/BENCHMARKS.md). Each configuration builds a fresh database REPS
# times (default 3) and the medians are shown: the wall time of the whole
# command (start-up, mpirun's launch, database creation and every commit
# included) and entries/s from it; entries/s of the build loop alone (the
# build's own summary: first task to last commit); the CPU time of every
# process (user + sys); the load average before the first run. As root the
# builds run at nice -10, so that other work on the machine disturbs them less.
#   scripts/library-bench.sh [BUILD_DIR] [REPS]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=$(realpath "${1:-build}")/rootless
REPS=${2:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
NICE=""
[ "$(id -u)" = 0 ] && NICE="nice -n -10"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
median() { sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
cpu() { awk '{ print $14 + $15 + $16 + $17 }' /proc/$$/stat; }
one() { # LABEL SPEC PREFIX ARGS: REPS fresh builds of `PREFIX rootless library build SPEC ARGS`
  local label=$1 spec=$2 prefix=$3 args=$4
  local walls="" loops="" cpus="" load n=0 t0 t1 c0 c1
  load=$(cut -d' ' -f1 /proc/loadavg)
  for _ in $(seq "$REPS"); do
    rm -f "$TMP"/b.db*
    t0=$(date +%s.%N)
    c0=$(cpu)
    # shellcheck disable=SC2086
    $NICE $prefix "$BIN" library build "$spec" --db "$TMP/b.db" $args 2>"$TMP/err"
    t1=$(date +%s.%N)
    c1=$(cpu)
    walls="$walls $(echo "$t1 - $t0" | bc -l)"
    cpus="$cpus $(echo "($c1 - $c0) / $(getconf CLK_TCK)" | bc -l)"
    loops="$loops $(sed -n 's/.*computed now in .* s (\([0-9.]*\) entries\/s).*/\1/p' "$TMP/err")"
    n=$(sed -n 's/.*: \([0-9]*\) of [0-9]* entries stored.*/\1/p' "$TMP/err")
  done
  local wall loop c
  wall=$(tr ' ' '\n' <<<"$walls" | grep . | median)
  loop=$(tr ' ' '\n' <<<"$loops" | grep . | median)
  c=$(tr ' ' '\n' <<<"$cpus" | grep . | median)
  printf '| %-46s | %4d | %7.2f | %8.1f | %8.1f | %7.2f | %4s |\n' "$label" "$n" "$wall" \
    "$(echo "$n / $wall" | bc -l)" "$loop" "$c" "$load"
}
echo "| configuration | entries | wall (s) | entries/s | build loop entries/s | CPU (s) | load |"
echo "|---|---|---|---|---|---|---|"
MPI=0
"$BIN" library build --help | grep -q "(available in this build)" && command -v mpirun >/dev/null && MPI=1
for spec in problems/library/motion.yaml problems/library/targets.yaml; do
  k=$(basename "$spec" .yaml)
  one "$k: --jobs 1" "$spec" "" "--jobs 1"
  one "$k: --jobs 2" "$spec" "" "--jobs 2"
  if [ "$k" = motion ]; then
    one "$k: --jobs 2 --workers processes" "$spec" "" "--jobs 2 --workers processes"
    one "$k: --jobs 1 --sync normal" "$spec" "" "--jobs 1 --sync normal"
    one "$k: --jobs 2 --sync normal" "$spec" "" "--jobs 2 --sync normal"
  fi
  [ $MPI = 1 ] && one "$k: mpirun -np 2 (rank 0: --jobs 1)" "$spec" "mpirun --oversubscribe -np 2" "--jobs 1"
  [ $MPI = 1 ] && [ "$k" = motion ] && \
    one "$k: mpirun -np 2 (rank 0: --jobs 1) --sync normal" "$spec" "mpirun --oversubscribe -np 2" "--jobs 1 --sync normal"
done
# the writer's ceiling: entries of a quarter of a millisecond (a 2-link robot,
# one cycle, no transient), so that the commits are all the time there is
TINY="--set robot.links=2 --set drive.type=prescribed --set library.settle=0 --set library.transient=0
  --set library.cycles=1 --set library.grid.amplitude.count=10 --set library.grid.frequency.count=10"
one "writer ceiling: tiny entries, --sync full" problems/library/motion.yaml "" "$TINY"
one "writer ceiling: tiny entries, --sync normal" problems/library/motion.yaml "" "$TINY --sync normal"
