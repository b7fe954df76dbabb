#!/bin/bash
# test_far_problems: every reachable file of problems/far is the end pose of
# the constant gait its comment names (problems/far/check.sh), and the
# unreachable one ends not_reached quickly, beyond reach, exit 3; and on
# heavy10-back-12s the reach-first polish, stopped by its iteration cap
# before it was feasible again, is corrected onto the constraints, so the
# plan returns a gait of about a sixth of the reach's effort (112.7); and on
# r8-left-15s the landing pass corrects every map guess by Gauss-Newton
# before Ipopt runs from any: the third guess lands, so the reach costs
# under 150 simulations (308.7 when Ipopt spent 20 iterations on each of the
# first two); with plan.starts 2 there is no landing pass, on any number of
# cores: both starts run. A target no map guess reaches (rod12-ahead-10s's
# position with the heading turned back by pi) gets both rounds of guesses:
# the first three, then the other two (5 starts, 3 before the second
# round), the best start's capped reach stopped by the stall rule, exit 3,
# and the progress lines count the starts against those five.
source "$(dirname "$0")/lib.sh"

CHECKS=$((CHECKS + 1))
if ! sh "$SRC/problems/far/check.sh" "$ROOTLESS" >"$WORK/check.txt" 2>&1; then
  fail "problems/far/check.sh: $(grep -v ' ok ' "$WORK/check.txt" | head -c 400)"
fi
[ "$(grep -c ' ok ' "$WORK/check.txt")" = 12 ] || fail "expected 12 reachable files checked"

run 3 plan "$SRC/problems/far/rod12-too-far-10s.yaml" --out "$WORK/far.json" &&
  stderr_has "not_reached \(beyond reach: the target is 30 m from the start"
grep -q '"Not_Started"' "$WORK/far.json" || fail "rod12-too-far-10s: Ipopt ran"
sims=$(sed -n 's/^[[:space:]]*"simulations":[[:space:]]*\([0-9.e+-]*\),*$/\1/p' "$WORK/far.json" | head -1)
awk -v s="$sims" 'BEGIN { exit !(s != "" && s + 0 <= 20) }' ||
  fail "rod12-too-far-10s: $sims simulations for a target beyond reach (at most 20 expected)"

run 0 plan "$SRC/problems/far/heavy10-back-12s.yaml" --out "$WORK/back.json" --quiet
effort=$(sed -n '/"objective"/,/}/s/^[[:space:]]*"value":[[:space:]]*\([0-9.e+-]*\),*$/\1/p' "$WORK/back.json" | head -1)
awk -v e="$effort" 'BEGIN { exit !(e != "" && e + 0 < 50) }' ||
  fail "heavy10-back-12s: effort $effort (the polish's end corrected should give about 18)"

run 0 plan "$SRC/problems/far/r8-left-15s.yaml" --set plan.objective=none --out "$WORK/left.json" --quiet
sims=$(sed -n 's/^[[:space:]]*"simulations":[[:space:]]*\([0-9.e+-]*\),*$/\1/p' "$WORK/left.json" | head -1)
awk -v s="$sims" 'BEGIN { exit !(s != "" && s + 0 < 150) }' ||
  fail "r8-left-15s: $sims simulations to reach (the landing pass should need under 150)"
grep -q '"Newton_Converged"' "$WORK/left.json" || fail "r8-left-15s: not landed by Gauss-Newton"

run 0 plan "$SRC/problems/far/rod12-ahead-12s.yaml" --set plan.objective=none --set plan.starts=2 \
  --set plan.threads=1 --out "$WORK/two.json" --quiet
grep -A1 '"starts"' "$WORK/two.json" | grep -q '"run":[[:space:]]*2' ||
  fail "rod12-ahead-12s, plan.starts 2 on one thread: not both starts ran ($(grep -A1 '"starts"' "$WORK/two.json" | tr -d '\n'))"

run 3 plan "$SRC/problems/far/rod12-ahead-10s.yaml" --set 'target.pose=[1.829993, -0.064936, 2.72]' \
  --set plan.objective=none --out "$WORK/round2.json"
# the progress counts each start against the most the plan may run (5), not plan.starts (1)
counts=$(sed -n 's/^  start \([0-9]*\/[0-9]*\) .*/\1/p' "$WORK/err" | sort -u | tr '\n' ' ')
[ "$counts" = "1/5 2/5 3/5 4/5 5/5 " ] || fail "rod12-ahead-10s, heading turned back: progress shows starts $counts"
grep -A1 '"starts"' "$WORK/round2.json" | grep -q '"run":[[:space:]]*5' ||
  fail "rod12-ahead-10s, heading turned back: not every map guess ran ($(grep -A1 '"starts"' "$WORK/round2.json" | tr -d '\n'))"
grep -q 'Ipopt: Stalled' "$WORK/round2.json" || fail "rod12-ahead-10s, heading turned back: no start stopped by the stall rule"

finish
