#!/usr/bin/env bash
# rootless plan through the real binary: a plan that reaches its target and
# whose gait, re-simulated by `rootless simulate` from the same problem,
# lands within the tolerance; an unreachable target (exit 3, a clear reason,
# the result still written); bad targets (exit 2); warm starts; outputs.
. "$(dirname "$0")/lib.sh"

P="$SRC/problems/turn.yaml"
R="$WORK/turn.json"

json() { # json FILE EXPR: a value from a result, with the C locale's awk
  awk -v key="$2" '
    BEGIN { RS = "\0" }
    { if (match($0, "\"" key "\":[ \t]*[^,}\n]+")) { v = substr($0, RSTART, RLENGTH); sub(/^[^:]*:[ \t]*/, "", v); gsub(/"/, "", v); print v } }' "$1"
}

# --- help and bad targets ---
run 0 -- plan --help; stdout_has "usage: rootless plan"; stdout_has "--target"
run 2 -- plan "$P" --target 1,2 --out "$R"; stderr_has "--target: expected X,Y,PHI"; no_file "$R"
run 2 -- plan "$P" --target nan,0,0 --out "$R"; stderr_has "--target"; no_file "$R"
run 2 -- plan "$P" --target inf,0,0 --out "$R"; stderr_has "--target"; no_file "$R"
run 2 -- plan "$P" --target a,b,c --out "$R"; stderr_has "--target"; no_file "$R"
run 2 -- plan "$P" --target free,free,free --out "$R"; stderr_has "no target"; no_file "$R"
run 2 -- plan "$P" --set target.pose=[0,.nan,0] --out "$R"; stderr_has "target.pose"; no_file "$R"
run 2 -- plan "$P" --set plan.ipopt.no_such_option=3 --out "$R"; stderr_has "plan.ipopt.no_such_option"; no_file "$R"
run 2 -- plan "$P" --set plan.solver=magic --out "$R"; stderr_has "plan.solver"; no_file "$R"
run 2 -- plan "$P" --out "$WORK/missing/dir/r.json"; stderr_has "missing/dir"
run 2 -- plan "$P" --warm-start "$WORK/none.json" --out "$R"; stderr_has "none.json"; no_file "$R"

# --- a plan that reaches its target ---
run 0 -- plan "$P" --out "$R" --trajectory "$WORK/turn.csv" --animate "$WORK/turn.html"
stderr_has "reached"; stderr_has "iter"
[ "$(json "$R" status)" = reached ] || fail "status $(json "$R" status)"
for key in solver target reached error gait horizon objective iterations simulations \
           rhs_evaluations wall_time_s problem; do
  grep -q "\"$key\":" "$R" || fail "result lacks \"$key\""
done
grep -qi 'nan' "$R" && fail "NaN in the result"
# horizon equivalents are sums of segment shares: written without summation noise
grep -Eq '"simulations":[[:space:]]*[0-9]+(\.[0-9]{1,6})?,' "$R" || fail "simulations: $(grep '"simulations"' "$R")"
grep -q '"peak_torque":' "$R" || fail "result lacks \"peak_torque\""
[ -s "$WORK/turn.csv" ] || fail "no trajectory"
grep -q '<canvas' "$WORK/turn.html" || fail "no animation"
# the plan header counts its segments in English
stderr_has "constant mode, 1 segment, ipopt"
grep -q "1 segments" "$WORK/err" && fail "the plan header says '1 segments'"
# the trajectory is the verification run itself: its last row is the verified head pose,
# to every digit the CSV prints (the replay used to be a run of its own, 1e-8 m off)
head_json=$(awk '/"head":/ { sub(/^[^[]*\[/, ""); sub(/\].*$/, ""); gsub(/[ \t]/, ""); print; exit }' "$R")
tail -1 "$WORK/turn.csv" | awk -F, -v j="$head_json" '{
  split(j, h, ","); for (i = 1; i <= 3; i++) if (sprintf("%.15g", h[i]) != $(i + 1)) {
    print "column " i + 1 ": " $(i + 1) " against the verified " sprintf("%.15g", h[i]); exit 1 } }' \
  || fail "the trajectory's last row is not the verified pose"


# the reported gait, re-simulated by simulate with the same problem, lands there
A=$(json "$R" amplitude); W=$(json "$R" frequency); B=$(json "$R" phase_lag); G=$(json "$R" offset)
T=$(json "$R" horizon)
run 0 -- simulate "$P" --set gait.amplitude="$A" --set gait.frequency="$W" --set gait.phase_lag="$B" \
  --set gait.offset="$G" --set simulation.duration="$T" --set simulation.rtol=1e-10 \
  --set simulation.atol=1e-12 --out "$WORK/replay.csv"
tail -1 "$WORK/replay.csv" | awk -F, '{
  dx = $2 - (-0.35); dy = $3 - 0.40; dphi = $4 - 1.5707963267948966;
  if (sqrt(dx * dx + dy * dy) > 1e-3 || (dphi < 0 ? -dphi : dphi) > 1e-2) { print "missed: " $2 " " $3 " " $4; exit 1 } }' \
  || fail "re-simulating the planned gait misses the target"

# a warm start from a result of another robot is refused, naming the difference
run 2 -- plan "$SRC/problems/forward.yaml" --set robot.links=5 --warm-start "$R" --out "$WORK/w5.json"
stderr_has "robot of 9 links, this problem's has 5 \(robot.links\)"; no_file "$WORK/w5.json"
run 2 -- plan "$P" --set drive.stiffness=5000 --warm-start "$R" --out "$WORK/w5.json"
stderr_has "another robot"; no_file "$WORK/w5.json"

# a result of a plan with plan.segments auto (the default) warm-starts a plan:
# its problem, written in JSON, has segments "auto", a quoted string
run 0 -- plan "$P" --set plan.segments=auto --out "$WORK/auto.json" --quiet
grep -q '"segments":[[:space:]]*"auto"' "$WORK/auto.json" || fail "plan.segments auto not in the result's problem"
run 0 -- plan "$P" --set plan.segments=auto --warm-start "$WORK/auto.json" --out "$WORK/auto2.json" --quiet
[ "$(json "$WORK/auto2.json" status)" = reached ] || fail "warm start from an auto result: $(json "$WORK/auto2.json" status)"

# the planner follows the problem's integrator settings (simulation.*): a step
# bound no run can keep fails the plan, naming it; nothing was verified, so
# neither the summary nor the result gives a pose, an error or an objective
run 3 -- plan "$P" --set simulation.max_steps=5 --out "$WORK/steps.json"
grep -q "simulation.max_steps" "$WORK/steps.json" || fail "max_steps: $(json "$WORK/steps.json" message)"
stderr_has "^  reached       none verified"
grep -Eq "^  (error|reached +x =)" "$WORK/err" && fail "max_steps: the summary gives an unverified pose or error"
grep -Eq '"(reached|error|value)"' "$WORK/steps.json" && fail "max_steps: the result gives an unverified pose, error or objective"

# a schedule's summary shows its node values
run 0 -- plan "$SRC/problems/bench/sidestep-paper-schedule.yaml" --out "$WORK/sched.json"
stderr_has "a schedule of [0-9]+ nodes over"
stderr_has "^    t = +0\.0000 s  A = [0-9.]+ rad, omega = [0-9.]+ rad/s, beta = -?[0-9.]+ rad, gamma = -?[0-9.]+ rad, psi"
# plan.segments auto gives a schedule one segment of 11 nodes, and says so
run 0 -- plan "$SRC/problems/bench/sidestep-paper-schedule.yaml" --set plan.segments=auto \
  --set plan.nodes=0 --set plan.objective=none --out "$WORK/sched-auto.json"
stderr_has "schedule mode \(11 nodes\), 1 segment \(auto\)"
stderr_has "a schedule of 11 nodes over"
[ "$(json "$WORK/sched-auto.json" segments)" = 1 ] || fail "auto schedule: segments $(json "$WORK/sched-auto.json" segments)"
[ "$(json "$WORK/sched-auto.json" status)" = reached ] || fail "auto schedule: $(json "$WORK/sched-auto.json" message)"

# a near target (no map) in the reach race: the own guess is corrected by
# Levenberg-Marquardt steps within a trust region (src/plan_newton.c). From
# turn-left-45-paper's guess the plain Gauss-Newton correction stalls (534
# simulations through Ipopt; 40 along a path of targets before this); from
# the soft turn's it stalls too (209 through Ipopt); the undamped turn's
# full first step jumps the amplitude to 0, where nothing moves the robot
# (275 through Ipopt). Each lands by Levenberg-Marquardt alone (15, 15 and 39
# simulations here; at most 60 asked, to leave room for another platform's
# rounding).
for b in turn-left-45-paper turn-right-45-soft-k1e2 turn-right-90-paper-undamped; do
  run 0 -- plan "$SRC/problems/bench/$b.yaml" --set plan.objective=none --out "$WORK/lm-$b.json" --quiet
  [ "$(json "$WORK/lm-$b.json" status)" = reached ] || fail "$b: $(json "$WORK/lm-$b.json" status)"
  grep -Eq "corrected onto the constraints by [0-9]+ Levenberg-Marquardt step" "$WORK/lm-$b.json" ||
    fail "$b: $(json "$WORK/lm-$b.json" message)"
  LM=$(grep -m1 '"simulations":' "$WORK/lm-$b.json" | tr -dc '0-9.')
  awk -v n="$LM" 'BEGIN { exit !(n <= 60) }' || fail "$b: $LM simulations, wanted at most 60"
done

# multiple shooting's Gauss-Newton steps condensed onto the gait (the node
# states stepped by the linearized continuity rows): the shipped forward
# problem over 5 segments lands by Gauss-Newton in single shooting's handful
# of steps for about a quarter of the RHS evaluations of the sparse steps
# (101433 against 391788, results/BENCHMARKS.md "Condensed multiple shooting")
run 0 -- plan "$SRC/problems/forward.yaml" --set plan.segments=5 --set plan.objective=none \
  --out "$WORK/condensed.json"
[ "$(json "$WORK/condensed.json" status)" = reached ] || fail "condensed: $(json "$WORK/condensed.json" status)"
grep -q "Newton_Converged" "$WORK/condensed.json" || fail "condensed: $(json "$WORK/condensed.json" message)"
[ "$(json "$WORK/condensed.json" iterations)" -le 5 ] || fail "condensed: $(json "$WORK/condensed.json" iterations) steps"
CRHS=$(grep -m1 '"rhs_evaluations":' "$WORK/condensed.json" | tr -dc '0-9')
[ "$CRHS" -le 200000 ] || fail "condensed: $CRHS RHS evaluations, wanted at most 200000"

# the effort objective's solve from the problem's own gait that ends infeasible
# (soft joints: the effort drives the amplitude to 0, where the target rows
# lose rank) is followed by a solve for the target alone, then the polish;
# before, the plan ended infeasible (exit 3) although the reach reaches
run 0 -- plan "$SRC/problems/bench/turn-right-45-soft-k1e2.yaml" --set plan.objective=effort \
  --out "$WORK/fallback.json"
[ "$(json "$WORK/fallback.json" status)" = reached ] || fail "reach fallback: $(json "$WORK/fallback.json" status)"
grep -q "ended infeasible, so it reached the target first" "$WORK/fallback.json" \
  || fail "reach fallback: $(json "$WORK/fallback.json" message)"
# the effort of what it returns is verified (finite, positive), whether or not the polish improved it
EFF=$(grep -A2 '"objective":' "$WORK/fallback.json" | awk '/"value":/ { v = $2; gsub(/,/, "", v); print v; exit }')
awk -v e="$EFF" 'BEGIN { exit !(e + 0 > 0 && e + 0 < 1e6) }' || fail "reach fallback: effort '$EFF'"

# the polish after a reach first (the gait-cycle map's guess for a target 1.2 m
# behind) is the descent along the constraints: it ends no higher than the
# reach's gait it starts from, both in its message, and its verified objective is
# the one it ended at; with plan.polish ipopt the polish is Ipopt's
run 0 -- plan "$SRC/problems/far/heavy10-back-12s.yaml" --out "$WORK/descent.json" --quiet
[ "$(json "$WORK/descent.json" status)" = reached ] || fail "descent: $(json "$WORK/descent.json" status)"
MSG=$(grep -m1 '"message":' "$WORK/descent.json")
case "$MSG" in *"descent step"*) ;; *) fail "descent: $MSG" ;; esac
EFF=$(grep -A2 '"objective":' "$WORK/descent.json" | awk '/"value":/ { v = $2; gsub(/,/, "", v); print v; exit }')
echo "$MSG" | awk -v e="$EFF" '{ if (!match($0, /the objective [0-9.e+-]+ to [0-9.e+-]+/)) exit 1
  split(substr($0, RSTART, RLENGTH), w, " "); from = w[3] + 0; to = w[5] + 0
  exit !(to <= from && e + 0 > 0 && (e - to < 0 ? to - e : e - to) <= 1e-3 * to) }' \
  || fail "descent: effort $EFF, message: $MSG"
run 0 -- plan "$SRC/problems/far/heavy10-back-12s.yaml" --set plan.polish=ipopt --out "$WORK/polish-ipopt.json" --quiet
[ "$(json "$WORK/polish-ipopt.json" status)" = reached ] || fail "ipopt polish: $(json "$WORK/polish-ipopt.json" status)"
grep -q "descent step" "$WORK/polish-ipopt.json" && fail "ipopt polish: $(json "$WORK/polish-ipopt.json" message)"
run 2 -- plan "$P" --set plan.polish=newton --out "$WORK/polish-bad.json"; stderr_has "plan.polish"
no_file "$WORK/polish-bad.json"

# a warm start from that result reaches it again, in fewer iterations
run 0 -- plan "$P" --warm-start "$R" --out "$WORK/warm.json"
[ "$(json "$WORK/warm.json" status)" = reached ] || fail "warm start: $(json "$WORK/warm.json" status)"
[ "$(json "$WORK/warm.json" iterations)" -le "$(json "$R" iterations)" ] \
  || fail "warm start took more iterations than the cold start"

# --- the torque limit is kept at the nodes only (one segment: at T); the verification
# checks the whole trajectory, so a plan over the limit between nodes is not reached
F="$SRC/problems/forward.yaml"
run 3 -- plan "$F" --set plan.torque_limit=0.22 --out "$WORK/torque.json" --trajectory "$WORK/torque.csv"
[ "$(json "$WORK/torque.json" status)" = not_reached ] || fail "torque over the limit: status $(json "$WORK/torque.json" status)"
stderr_has "torque limit 0.22 N m holds only at the shooting nodes: between them \|tau_[0-9]+\| peaks at 0\.2[0-9]* N m at t = [0-9.]+ s; more plan.segments"
stderr_has "torque +peak \|tau_[0-9]+\| = 0\.2[0-9]* N m at t = [0-9.]+ s \(limit 0.22 N m\)"
pk=$(awk '/"peak_torque":/ { on = 1 } on && /"value":/ { gsub(/[^0-9.e+-]/, "", $2); print $2; exit }' "$WORK/torque.json")
# the peak agrees with the torques of the trajectory CSV (its output step is coarser)
csvpk=$(awk -F, '/^#/ { next } !h { h = 1; for (i = 1; i <= NF; i++) if ($i ~ /^tau/) t[i] = 1; next }
  { for (i in t) { v = $i < 0 ? -$i : $i; if (v > m) m = v } } END { print m }' "$WORK/torque.csv")
awk -v a="$pk" -v b="$csvpk" 'BEGIN { exit !(a > 0.22 * 1.001 && b <= a * (1 + 1e-6) && b >= a * 0.99) }' ||
  fail "peak_torque $pk against the trajectory's $csvpk"
run 0 -- plan "$F" --set plan.torque_limit=0.3 --out "$WORK/torque-ok.json" --quiet

# --- multiple shooting with a free horizon (node joints not lifted there: lifted, Ipopt
# lost this plan at 200 iterations) and with a fixed one (lifted) both reach
run 0 -- plan "$F" --set plan.segments=3 --set plan.objective=time --out "$WORK/ms-time.json" --quiet
run 0 -- plan "$F" --set plan.segments=3 --set plan.ipopt.max_iter=100 --out "$WORK/ms-effort.json" --quiet

# --- an unreachable target: exit 3, a reason, and the result still written ---
run 3 -- plan "$P" --target 5,5,0 --set plan.ipopt.max_iter=40 --out "$WORK/far.json"
stderr_has "misses the target"
st=$(json "$WORK/far.json" status)
case "$st" in not_reached|infeasible) ;; *) fail "unreachable target reported '$st'";; esac

finish
