#!/usr/bin/env bash
# test_bench_cli.sh: `rootless bench` and the NLopt baselines through the CLI
# on two fast problems (tests/data/bench: 5 links, prescribed joints, ~1 ms
# a simulation) and a malformed one. Statuses are checked, never times.
. "$(dirname "$0")/lib.sh"

DATA="$SRC/tests/data/bench"
ALL="ipopt nlopt:cobyla nlopt:bobyqa nlopt:neldermead nlopt:sbplx nlopt:direct nlopt:crs2 nlopt:isres"
HEADER="problem,solver,status,position_error,heading_error,objective,wall_time_s,iterations,simulations,rhs_evaluations"

# field F of the row for problem P and solver S in CSV FILE
field() { awk -F, -v p="$2" -v s="$3" -v f="$4" '$1 == p && $2 == s { print $f }' "$1"; }

# --- the whole directory, every solver: the malformed file skipped by name -------
cp "$DATA"/*.yaml "$WORK/"
# the outputs replace earlier ones by rename: a hard link to the old file keeps it
mkdir -p "$WORK/res" && echo old >"$WORK/old.csv" && ln "$WORK/old.csv" "$WORK/res/bench.csv"
run 2 -- bench "$WORK" --jobs 2 --out "$WORK/res"
[ "$(cat "$WORK/old.csv")" = old ] || fail "bench.csv was written in place, not by rename"
ls "$WORK/res"/*.tmp.* >/dev/null 2>&1 && fail "temporary files left in the output directory"
stderr_has "skipping broken: .*broken.yaml:[0-9]+:[0-9]+: simulation.durration: unknown key"
stderr_has "1 problem file did not load and was skipped"
stderr_has "\[16/16\] problem  [12] of 2" # the last to finish: either, with two jobs
CSV="$WORK/res/bench.csv"
[ -f "$CSV" ] || fail "no bench.csv"
[ "$(head -1 "$CSV")" = "$HEADER" ] || fail "bench.csv header: $(head -1 "$CSV")"
[ "$(wc -l <"$CSV")" = 17 ] || fail "bench.csv: expected 16 rows, got $(($(wc -l <"$CSV") - 1))"
grep -q '^broken,' "$CSV" && fail "the malformed problem has rows"
for s in $ALL; do
  for p in reach unreachable; do
    st=$(field "$CSV" $p $s 3)
    case "$st" in
      reached | not_reached | infeasible) ;;
      *) fail "$p with $s: status '$st'" ;;
    esac
    # work is counted: at least one simulation and some RHS evaluations
    awk -v n="$(field "$CSV" $p $s 9)" -v r="$(field "$CSV" $p $s 10)" \
      'BEGIN { exit !(n >= 1 && r > 100) }' || fail "$p with $s: no work counted"
  done
  # an unreachable target is never reported reached
  [ "$(field "$CSV" unreachable $s 3)" != reached ] || fail "unreachable reported reached by $s"
  [ -f "$WORK/res/runs/reach.${s/:/-}.json" ] || fail "no plan result for reach with $s"
done
# Ipopt and the local baselines reach the reachable one (verified)
for s in ipopt nlopt:cobyla nlopt:bobyqa nlopt:neldermead nlopt:sbplx; do
  [ "$(field "$CSV" reach $s 3)" = reached ] || fail "reach with $s: $(field "$CSV" reach $s 3)"
  awk -v e="$(field "$CSV" reach $s 4)" 'BEGIN { exit !(e <= 1e-3) }' || fail "reach with $s: error $(field "$CSV" reach $s 4)"
done
grep -q '"name":	"nlopt:bobyqa"' "$WORK/res/runs/reach.nlopt-bobyqa.json" ||
  fail "the result names its solver"
SUM="$WORK/res/summary.md"
[ -f "$SUM" ] || fail "no summary.md"
grep -Eq '^\| ipopt \| 1/1 \(100%\) \| 1/1 \|' "$SUM" || fail "summary: ipopt's row: $(grep '^| ipopt' "$SUM")"
grep -Eq '^\| nlopt:bobyqa \| 1/1 \(100%\) \| 1/1 \| .* \| 1 \| [0-9.e+-]+ \| [0-9.e+-]+ \| [0-9.e+-]+ \| [01] of 1 \|$' "$SUM" ||
  fail "summary: bobyqa's row: $(grep '^| nlopt:bobyqa' "$SUM")"
grep -q 'skipped: `.*broken.yaml`' "$SUM" || fail "summary does not name the skipped file"

# --- files given one by one, repeated: the same results every time ----------------
run 0 -- bench "$DATA/reach.yaml" "$DATA/unreachable.yaml" --solvers ipopt,nlopt:crs2,nlopt:isres \
  --repeat 2 --out "$WORK/again" --quiet
[ -s "$WORK/err" ] && fail "--quiet printed: $(head -c 300 "$WORK/err")"
grep -q 'different results across repeats' "$WORK/again/summary.md" && fail "repeats disagree"
strip() { grep -E ",(ipopt|nlopt:crs2|nlopt:isres)," "$1" | cut -d, -f1-6,8-10 | sort; }
diff <(strip "$CSV") <(strip "$WORK/again/bench.csv") >"$WORK/diff" ||
  fail "a second bench gave other results: $(head -c 400 "$WORK/diff")"

# --- a run past --timeout is stopped and counted failed ---------------------------
run 0 -- bench "$DATA/unreachable.yaml" --solvers nlopt:isres --timeout 0.5 --out "$WORK/slow" \
  --set plan.nlopt.maxeval=1000000
[ "$(field "$WORK/slow/bench.csv" unreachable nlopt:isres 3)" = failed ] || fail "a timed-out run is not failed"
stderr_has "timed out after"

# --- nothing loads: nothing run, nothing written, earlier results untouched -------
mkdir -p "$WORK/kept/runs"
echo committed >"$WORK/kept/bench.csv"
echo committed >"$WORK/kept/summary.md"
kept() {
  [ "$(cat "$WORK/kept/bench.csv")" = committed ] || fail "$LAST: bench.csv overwritten"
  [ "$(cat "$WORK/kept/summary.md")" = committed ] || fail "$LAST: summary.md overwritten"
  [ -z "$(ls -A "$WORK/kept/runs")" ] || fail "$LAST: wrote into runs/"
}
run 2 -- bench "$SRC/problems/bnch" --out "$WORK/kept"
stderr_has "skipping bnch: .*bnch: cannot open"
stderr_has "no problem loaded: nothing run, and nothing written"
kept
run 2 -- bench /nonexistent --out "$WORK/kept"
stderr_has "no problem loaded"
kept
run 2 -- bench /nonexistent --out "$WORK/never"
[ -e "$WORK/never" ] && fail "$LAST: made the output directory"
# an override that fails for every problem is one usage error, not n skips
run 2 -- bench "$DATA/reach.yaml" "$DATA/unreachable.yaml" --set plan.bogus=1 --out "$WORK/kept"
stderr_has "^rootless bench: --set plan.bogus=1: plan.bogus: unknown key 'bogus'.*same for every problem"
grep -q skipping "$WORK/err" && fail "$LAST: a bad --set reported as skipped problems"
[ "$(wc -l <"$WORK/err")" = 1 ] || fail "$LAST: expected one line: $(head -c 400 "$WORK/err")"
kept
run 2 -- bench "$DATA" --set plan.bogus=1 --out "$WORK/kept"
kept

# --- the progress line on a terminal: finished and running counted apart ----------
# (script(1) gives the bench a pseudo-terminal; the line shows after 1 s)
if command -v script >/dev/null 2>&1; then
  CHECKS=$((CHECKS + 1))
  script -qec "'$ROOTLESS' bench '$DATA/reach.yaml' --solvers ipopt,nlopt:cobyla,nlopt:bobyqa,nlopt:isres \
    --timeout 2 --set plan.nlopt.maxeval=1000000 --out '$WORK/tty'" /dev/null >"$WORK/tty.txt" 2>&1
  tr '\r' '\n' <"$WORK/tty.txt" >"$WORK/tty.lines"
  grep -q '75\.0%  3 of 4 runs finished, 1 running (now: problem 1 of 1, reach nlopt:isres)' "$WORK/tty.lines" ||
    fail "progress line: $(grep '%' "$WORK/tty.lines" | tail -1)"
  grep -Eq 'run [0-9]+ of [0-9]+,' "$WORK/tty.lines" && fail "progress line still says 'run N of M'"
fi

# --- bad input ----------------------------------------------------------------------
run 2 -- bench "$DATA" --solvers ipopt,nlopt:simplex --out "$WORK/bad"
stderr_has "unknown solver 'nlopt:simplex'"
no_file "$WORK/bad/bench.csv"
for list in "ipopt,,nlopt:cobyla" "ipopt," ",ipopt" "" " " "ipopt, ,nlopt:cobyla"; do
  run 2 -- bench "$DATA" --solvers "$list" --out "$WORK/bad"
  stderr_has "--solvers: solver [0-9]+ of '.*' is empty"
  no_file "$WORK/bad/bench.csv"
done
for list in "ipopt,ipopt" "nlopt:cobyla,ipopt, nlopt:cobyla"; do
  run 2 -- bench "$DATA" --solvers "$list" --out "$WORK/bad"
  stderr_has "--solvers: '.*' given twice"
  no_file "$WORK/bad/bench.csv"
done
run 2 -- bench "$WORK/no-such-dir" --out "$WORK/bad"
run 2 -- bench "$DATA" --repeat 0 --out "$WORK/bad"
run 2 -- bench "$DATA" --jobs x --out "$WORK/bad"
run 2 -- bench "$DATA" --frobnicate
run 0 -- bench --help
stdout_has "--solvers"

# --- plan with a baseline -----------------------------------------------------------
run 0 -- plan "$DATA/reach.yaml" --set plan.solver=nlopt:bobyqa --out "$WORK/r.json"
stderr_has "solver +nlopt:bobyqa: STOPVAL_REACHED"
grep -q '"status":	"reached"' "$WORK/r.json" || fail "plan with bobyqa: not reached"
run 3 -- plan "$DATA/unreachable.yaml" --set plan.solver=nlopt:cobyla --quiet --out "$WORK/u.json"
grep -q '"status":	"not_reached"' "$WORK/u.json" || fail "plan with cobyla on the unreachable target"
run 2 -- plan "$DATA/reach.yaml" --set plan.solver=nlopt:simplex
stderr_has "plan.solver: unknown solver 'nlopt:simplex'"

finish
