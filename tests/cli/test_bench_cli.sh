#!/usr/bin/env bash
# test_bench_cli.sh: `rootless bench` and the NLopt baselines through the CLI
# on two fast problems (tests/data/bench: 5 links, prescribed joints, ~1 ms
# a simulation) and a malformed one. Statuses are checked, never times.
. "$(dirname "$0")/lib.sh"

DATA="$SRC/tests/data/bench"
ALL="ipopt nlopt:cobyla nlopt:bobyqa nlopt:neldermead nlopt:sbplx nlopt:direct nlopt:crs2 nlopt:isres"
HEADER="problem,solver,mode,status,position_error,heading_error,objective,wall_time_s,iterations,simulations,rhs_evaluations"

# field F of the row for problem P, solver S and mode M (default reach) in CSV FILE
# (F counts the columns: 4 status, 5 position error, 7 objective, 10 simulations,
# 11 RHS evaluations)
field() { awk -F, -v p="$2" -v s="$3" -v f="$4" -v m="${5:-reach}" '$1 == p && $2 == s && $3 == m { print $f }' "$1"; }

# --- the whole directory, every solver: the malformed file skipped by name -------
cp "$DATA"/*.yaml "$WORK/"
# the outputs replace earlier ones by rename: a hard link to the old file keeps it
mkdir -p "$WORK/res" && echo old >"$WORK/old.csv" && ln "$WORK/old.csv" "$WORK/res/bench.csv"
run 2 -- bench "$WORK" --jobs 2 --out "$WORK/res"
[ "$(cat "$WORK/old.csv")" = old ] || fail "bench.csv was written in place, not by rename"
ls "$WORK/res"/*.tmp.* >/dev/null 2>&1 && fail "temporary files left in the output directory"
stderr_has "skipping broken: .*broken.yaml:[0-9]+:[0-9]+: simulation.durration: unknown key"
stderr_has "1 problem file did not load and was skipped"
stderr_has "\[32/32\] problem  [12] of 2" # the last to finish: either, with two jobs
CSV="$WORK/res/bench.csv"
[ -f "$CSV" ] || fail "no bench.csv"
[ "$(head -1 "$CSV")" = "$HEADER" ] || fail "bench.csv header: $(head -1 "$CSV")"
[ "$(wc -l <"$CSV")" = 33 ] || fail "bench.csv: expected 32 rows, got $(($(wc -l <"$CSV") - 1))"
# both races, every problem and solver in each
[ "$(grep -c ',reach,' "$CSV")" = 16 ] || fail "bench.csv: expected 16 reach rows"
[ "$(grep -c ',effort,' "$CSV")" = 16 ] || fail "bench.csv: expected 16 effort rows"
grep -q '^broken,' "$CSV" && fail "the malformed problem has rows"
for m in reach effort; do
  for s in $ALL; do
    for p in reach unreachable; do
      st=$(field "$CSV" $p $s 4 $m)
      case "$st" in
        reached | not_reached | infeasible) ;;
        *) fail "$p with $s ($m): status '$st'" ;;
      esac
      # work is counted: at least one simulation and some RHS evaluations
      awk -v n="$(field "$CSV" $p $s 10 $m)" -v r="$(field "$CSV" $p $s 11 $m)" \
        'BEGIN { exit !(n >= 1 && r > 100) }' || fail "$p with $s ($m): no work counted"
    done
    # an unreachable target is never reported reached
    [ "$(field "$CSV" unreachable $s 4 $m)" != reached ] || fail "unreachable reported reached by $s ($m)"
    [ -f "$WORK/res/runs/reach.${s/:/-}.$m.json" ] || fail "no plan result for reach with $s ($m)"
  done
done
# Ipopt and the local baselines reach the reachable one (verified), in both races
for m in reach effort; do
  for s in ipopt nlopt:cobyla nlopt:bobyqa nlopt:neldermead nlopt:sbplx; do
    [ "$(field "$CSV" reach $s 4 $m)" = reached ] || fail "reach with $s ($m): $(field "$CSV" reach $s 4 $m)"
    awk -v e="$(field "$CSV" reach $s 5 $m)" 'BEGIN { exit !(e <= 1e-3) }' || fail "reach with $s ($m): error $(field "$CSV" reach $s 5 $m)"
  done
done
# reach: no objective minimized (objective none: 0); effort: Ipopt minimized the
# effort, and its verified effort is at or below every baseline's that reached
awk -v j="$(field "$CSV" reach ipopt 7 reach)" 'BEGIN { exit !(j == 0) }' || fail "reach mode: Ipopt's objective is not none"
J=$(field "$CSV" reach ipopt 7 effort)
awk -v j="$J" 'BEGIN { exit !(j > 0) }' || fail "effort mode: Ipopt's objective '$J' is not the effort"
for s in nlopt:cobyla nlopt:bobyqa nlopt:neldermead nlopt:sbplx; do
  awk -v j="$J" -v b="$(field "$CSV" reach $s 7 effort)" 'BEGIN { exit !(j <= b * (1 + 1e-6)) }' ||
    fail "effort mode: $s's effort $(field "$CSV" reach $s 7 effort) below Ipopt's $J"
done
grep -q '"name":	"nlopt:bobyqa"' "$WORK/res/runs/reach.nlopt-bobyqa.reach.json" ||
  fail "the result names its solver"
grep -q '"objective":	"effort"' "$WORK/res/runs/reach.ipopt.effort.json" ||
  fail "the effort race's result does not say it minimized the effort"
SUM="$WORK/res/summary.md"
[ -f "$SUM" ] || fail "no summary.md"
[ "$(grep -Ec '^\| ipopt \| 1/1 \(100%\) \| 1/1 \|' "$SUM")" = 2 ] || fail "summary: ipopt's rows: $(grep '^| ipopt' "$SUM")"
grep -q '^## Reach: ' "$SUM" || fail "summary: no reach section"
grep -q '^## Effort: ' "$SUM" || fail "summary: no effort section"
[ "$(grep -c '^### Time ratios to Ipopt, per problem' "$SUM")" = 2 ] || fail "summary: no time ratios per mode"
grep -q '^### Objectives' "$SUM" || fail "summary: no objectives in the effort race"
grep -Eq '^\| nlopt:bobyqa \| 1/1 \(100%\) \| 1/1 \| .* \| 1 \| [0-9.e+-]+ \| [0-9.e+-]+ \| [0-9.e+-]+ \| [01] of 1 \|$' "$SUM" ||
  fail "summary: bobyqa's row: $(grep '^| nlopt:bobyqa' "$SUM")"
grep -q 'skipped: .*broken.yaml' "$SUM" || fail "summary does not name the skipped file"

# --- files given one by one, repeated: the same results every time ----------------
run 0 -- bench "$DATA/reach.yaml" "$DATA/unreachable.yaml" --solvers ipopt,nlopt:crs2,nlopt:isres \
  --repeat 2 --out "$WORK/again" --quiet
[ -s "$WORK/err" ] && fail "--quiet printed: $(head -c 300 "$WORK/err")"
grep -q 'different results across repeats' "$WORK/again/summary.md" && fail "repeats disagree"
strip() { grep -E ",(ipopt|nlopt:crs2|nlopt:isres),(reach|effort)," "$1" | cut -d, -f1-7,9-11 | sort; }
diff <(strip "$CSV") <(strip "$WORK/again/bench.csv") >"$WORK/diff" ||
  fail "a second bench gave other results: $(head -c 400 "$WORK/diff")"

# --- a run past --timeout is stopped and counted failed ---------------------------
run 0 -- bench "$DATA/unreachable.yaml" --solvers nlopt:isres --timeout 0.5 --out "$WORK/slow" \
  --set plan.nlopt.maxeval=1000000
[ "$(field "$WORK/slow/bench.csv" unreachable nlopt:isres 4)" = failed ] || fail "a timed-out run is not failed"
stderr_has "timed out after"

# --- a problem stem with a comma, a quote and a bar: CSV-quoted, Markdown-escaped --
mkdir -p "$WORK/odd"
ODD='we,ird"na|me'
cp "$DATA/reach.yaml" "$WORK/odd/$ODD.yaml"
run 0 -- bench "$WORK/odd" --solvers ipopt,nlopt:bobyqa --modes effort --out "$WORK/oddres" --quiet
grep -q '^"we,ird""na|me",ipopt,effort,reached,' "$WORK/oddres/bench.csv" ||
  fail "the stem is not CSV-quoted: $(sed -n 2p "$WORK/oddres/bench.csv")"
# every row has the header's 11 fields once the quoted field is read as one
awk -F, 'NR > 1 { line = $0; gsub(/"[^"]*("")?[^"]*"/, "Q", line); if (split(line, a, ",") != 11) bad = 1 }
  END { exit bad }' "$WORK/oddres/bench.csv" || fail "a quoted row does not have 11 fields"
grep -q ',effort,' "$WORK/oddres/bench.csv" && ! grep -q ',reach,' "$WORK/oddres/bench.csv" ||
  fail "--modes effort ran another race"
grep -Fq '| we,ird"na\|me |' "$WORK/oddres/summary.md" || fail "the bar in the stem is not escaped in the summary"
grep -q '^## Reach' "$WORK/oddres/summary.md" && fail "--modes effort: the summary has a reach section"
[ -f "$WORK/oddres/runs/$ODD.ipopt.effort.json" ] || fail "no plan result for the odd stem"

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
    --modes reach --timeout 2 --set plan.nlopt.maxeval=1000000 --out '$WORK/tty'" /dev/null >"$WORK/tty.txt" 2>&1
  tr '\r' '\n' <"$WORK/tty.txt" >"$WORK/tty.lines"
  grep -q '75\.0%  3 of 4 runs finished, 1 running (now: problem 1 of 1, reach nlopt:isres reach)' "$WORK/tty.lines" ||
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
for list in "reach,reach" "reach,fast" "" "effort,"; do
  run 2 -- bench "$DATA" --modes "$list" --out "$WORK/bad"
  stderr_has "--modes: "
  no_file "$WORK/bad/bench.csv"
done
for w in 0 -1 x nan inf; do
  run 2 -- bench "$DATA" --effort-weight "$w" --out "$WORK/bad"
  stderr_has "--effort-weight: expected a number > 0"
  no_file "$WORK/bad/bench.csv"
done
run 2 -- bench "$WORK/no-such-dir" --out "$WORK/bad"
run 2 -- bench "$DATA" --repeat 0 --out "$WORK/bad"
run 2 -- bench "$DATA" --jobs x --out "$WORK/bad"
run 2 -- bench "$DATA" --frobnicate
# "--" ends the options: what follows is a problem path, even "--modes"
run 2 -- bench --out "$WORK/bad" -- "$WORK/no-such.yaml" --modes walk
stderr_has "skipping --modes: --modes: cannot open"
stderr_has "skipping walk: walk: cannot open"
no_file "$WORK/bad/bench.csv"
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
