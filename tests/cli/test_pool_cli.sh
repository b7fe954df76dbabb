#!/usr/bin/env bash
# test_pool_cli.sh: the worker processes of plan and bench die with their
# parent (a real kill -9), and an interrupted bench over an earlier run
# leaves that run whole, its stopped runs reported as stopped.
. "$(dirname "$0")/lib.sh"

DATA="$SRC/tests/data/bench"
F="$SRC/problems/forward.yaml"

# gone PID: the process has ended (a zombie not yet reaped by init counts)
gone() {
  [ -r "/proc/$1/stat" ] || return 0
  [ "$(awk '{ print $3 }' "/proc/$1/stat" 2>/dev/null)" = Z ]
}
# children PID: its child processes, once it has any (30 s at most)
children() {
  local i kids
  for i in $(seq 300); do
    kids=$(pgrep -P "$1" | tr '\n' ' ')
    [ -n "$kids" ] && { echo "$kids"; return 0; }
    sleep 0.1
  done
  return 1
}
# orphans_die WHAT -- ARGS...: start rootless ARGS, wait for its workers,
# kill -9 it, and expect every worker gone within 5 s
orphans_die() {
  local what=$1; shift 2
  CHECKS=$((CHECKS + 1))
  "$ROOTLESS" "$@" >"$WORK/out" 2>"$WORK/err" &
  local pid=$! kids k i
  kids=$(children "$pid") || { fail "$what: no worker started"; kill -9 "$pid"; wait "$pid"; return; }
  sleep 0.5
  kill -9 "$pid"
  wait "$pid" 2>/dev/null
  for i in $(seq 50); do
    local left=""
    for k in $kids; do gone "$k" || left="$left $k"; done
    [ -z "$left" ] && return 0
    sleep 0.1
  done
  fail "$what: worker(s)$left still running after kill -9 of their parent"
  for k in $left; do kill -9 "$k" 2>/dev/null; done
}

# --- kill -9 of plan with two starts in worker processes ---------------------------
orphans_die "plan, starts 2" -- plan "$F" --set plan.starts=2 --set plan.threads=2 \
  --set plan.ipopt.max_iter=3000 --quiet --out "$WORK/p.json"
no_file "$WORK/p.json"

# --- kill -9 of bench: its workers stop, and write nothing more ---------------------
orphans_die "bench" -- bench "$DATA/unreachable.yaml" --solvers nlopt:isres,nlopt:crs2 --jobs 2 \
  --set plan.nlopt.maxeval=100000000 --quiet --out "$WORK/killed"
sleep 1
[ -e "$WORK/killed/bench.csv" ] && fail "a killed bench wrote bench.csv"
[ -n "$(ls -A "$WORK/killed/runs" 2>/dev/null)" ] && fail "a killed bench wrote into runs/"
# what it left (its temporary run directory) goes with the next bench there
run 0 -- bench "$DATA/reach.yaml" --solvers ipopt --quiet --out "$WORK/killed"
[ -n "$(ls -A "$WORK/killed" | grep '^\.bench\.')" ] && fail "the killed bench's temporary directory was not swept"
[ -f "$WORK/killed/runs/reach.ipopt.json" ] || fail "no run written after the sweep"

# --- an interrupted bench over an earlier run: the earlier run is kept whole --------
run 0 -- bench "$DATA/reach.yaml" --solvers ipopt,nlopt:cobyla --quiet --out "$WORK/res"
echo "my notes" >"$WORK/res/README.md"
snapshot() { (cd "$WORK/res" && find . -type f | sort | xargs md5sum); }
snapshot >"$WORK/before"
CHECKS=$((CHECKS + 1))
# the last run, isres on the unreachable target, runs for ever
sed 's/maxeval: 150/maxeval: 100000000/' "$DATA/unreachable.yaml" >"$WORK/unreachable.yaml"
"$ROOTLESS" bench "$DATA/reach.yaml" "$WORK/unreachable.yaml" --solvers ipopt,nlopt:isres \
  --out "$WORK/res" >"$WORK/out" 2>"$WORK/err" &
pid=$!
for i in $(seq 600); do grep -q '\[ *3/4\]' "$WORK/err" && break; sleep 0.1; done
grep -q '\[ *3/4\]' "$WORK/err" || fail "the bench's first runs never finished: $(head -c 300 "$WORK/err")"
sleep 0.5
kill -INT "$pid" # the bench alone: it stops its workers
wait "$pid"
got=$?
[ "$got" = 130 ] || fail "interrupted bench: exit $got, expected 130"
snapshot >"$WORK/after"
diff "$WORK/before" "$WORK/after" >"$WORK/diff" || fail "the earlier run was changed: $(head -c 400 "$WORK/diff")"
[ -n "$(ls -A "$WORK/res" | grep '^\.bench\.')" ] && fail "an interrupted bench left its temporary directory"
grep -q "nothing written: the earlier run" "$WORK/err" || fail "the interrupt message: $(tail -c 300 "$WORK/err")"
# the run stopped by the interrupt: stopped, not failed after N s
grep -E 'unreachable +nlopt:isres' "$WORK/err" | grep -q ' stopped ' ||
  fail "the stopped run is not reported stopped: $(grep -E 'unreachable' "$WORK/err")"
grep -E 'unreachable +nlopt:isres' "$WORK/err" | grep -q 'failed' && fail "the stopped run is reported failed"

# --- a finished bench replaces the earlier run whole, other files kept --------------
run 0 -- bench "$DATA/reach.yaml" --solvers ipopt --quiet --out "$WORK/res"
[ -f "$WORK/res/runs/reach.nlopt-cobyla.json" ] && fail "the earlier run's files outlived the new run"
[ -f "$WORK/res/runs/reach.ipopt.json" ] || fail "the new run is not in place"
[ "$(cat "$WORK/res/README.md")" = "my notes" ] || fail "a file that bench did not write was touched"
[ "$(wc -l <"$WORK/res/bench.csv")" = 2 ] || fail "bench.csv is not the new run's"

finish
