#!/usr/bin/env bash
# rootless simulate and analyze through the real binary: the happy path, the
# documented exit codes, and every class of bad input (each rejected with a
# message naming file, line and key, exit code 2, and no output file).
. "$(dirname "$0")/lib.sh"

P="$SRC/problems/paper-8r.yaml"
OUT="$WORK/traj.csv"

# --- help, version, usage ---
run 0 -- --help; stdout_has "simulate"; stdout_has "exit codes"
run 0 -- --version; stdout_has "^rootless [0-9]+\.[0-9]+"
run 0 -- simulate --help; stdout_has "usage: rootless simulate"
run 0 -- analyze --help; stdout_has "usage: rootless analyze"
# the exit codes agree: --help, every command's --help and README's table
run 0 -- --help; stdout_has "1 +internal error.*helper program missing"; stdout_has "gnuplot"
stdout_has "target not reached"
for c in simulate analyze plan bench library plot animate "library build" "library query" \
  "library export" "library info"; do
  run 0 -- $c --help; stdout_has "exit codes: "
done
run 0 -- library --help; stdout_has 'README.md\s*$|\(`rootless library`\)'
if grep -q "Gait libraries)" "$WORK/out"; then fail "library --help names a README section that is not there"; fi
grep -q '^### `rootless library`' "$SRC/README.md" || fail "README has no rootless library section"
grep -Eq '^\| 1 \|.*gnuplot' "$SRC/README.md" || fail "README exit code 1 lacks gnuplot"
grep -Eq '^\| 3 \|.*target not reached' "$SRC/README.md" || fail "README exit code 3 lacks target not reached"
run 2 -- frobnicate; stderr_has "unknown command"
run 2 -- simulate; stderr_has "no problem file"
run 2 -- simulate "$P" --bogus; stderr_has "unknown option"
run 2 -- simulate "$P" --out; stderr_has "needs a value"
# "--" ends the options: the problem after it, once; an option after it is a file
run 0 -- simulate --set simulation.duration=0.1 --out "$WORK/dd.csv" --quiet -- "$P"
[ -s "$WORK/dd.csv" ] || fail "simulate -- PROBLEM: no trajectory"
run 2 -- simulate -- "$P" --out "$WORK/dd2.csv"; stderr_has "more than one problem file \('.*' and '--out'\)"
no_file "$WORK/dd2.csv"

# --- the happy path: a short run with every documented column ---
run 0 -- simulate "$P" --set simulation.duration=0.5 --out "$OUT"
stderr_has "final pose"; stderr_has "RHS evaluations"; stderr_has "wall time"
# the robot in `#` comments first (plot and animate need no --problem), then the header
[ "$(head -3 "$OUT")" = "# robot.links: 9
# robot.length: 0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1
# nominal.type: RPR" ] || fail "CSV robot comment: $(head -3 "$OUT")"
grep -v '^#' "$OUT" | head -1 | grep -q '^t,x,y,phi,q1,q2,q3,q4,q5,q6,q7,q8,dx,dy,dphi,dq1,.*,th1,d2,th3,.*,comx,comy,.*,tau1,.*,tau8,' \
  || fail "CSV header: $(sed -n 4p "$OUT")"
rows=$(($(grep -vc '^#' "$OUT") - 1))
[ "$rows" = 51 ] || fail "expected 51 rows for 0.5 s at 0.01 s, got $rows"
grep -qiE 'nan|inf' "$OUT" && fail "non-finite value in the trajectory"
# standard output when no --out is given; --quiet hides the summary
run 0 -- simulate "$P" --set simulation.duration=0.05 --quiet
stdout_has "^t,x,y,phi"; [ -s "$WORK/err" ] && fail "--quiet still printed: $(cat "$WORK/err")"
# overrides change the robot
run 0 -- simulate "$P" --set robot.links=5 --set nominal.type=PPR --set simulation.duration=0.1 --out "$OUT"
grep -v '^#' "$OUT" | head -1 | grep -q ',q4,dx,' || fail "robot.links=5 should give 4 joints: $(sed -n 4p "$OUT")"
grep -qx '# nominal.type: PPR' "$OUT" || fail "nominal.type=PPR is not in the CSV's robot comment"
# an existing output is replaced only by a complete new one
echo "keep me" >"$WORK/keep.csv"
run 2 -- simulate "$P" --set robot.links=1 --out "$WORK/keep.csv"
grep -q "keep me" "$WORK/keep.csv" || fail "a failed run overwrote its --out file"

# --- analyze ---
run 0 -- analyze "$P" --at 0.2 --set simulation.duration=0.3 --set friction.model=none
stdout_has "M_cr"; stdout_has "Schur|S = M_vv"; stdout_has "Eq. 7 residual"; stdout_has "along the run"
# a prescribed drive: Eq. 11's spring form does not apply (it was printed,
# 2.2 off, and blamed on tau_f and D with both zero); Eq. 7 with the joints on
# the reference is compared instead, to round-off
run 0 -- analyze "$P" --set drive.type=prescribed --set friction.model=none --set simulation.duration=0.3
stdout_has "Eq. 11 as printed: does not apply to a prescribed drive"
stdout_has "M_cr \(Eq. 10\): not defined for a prescribed drive"
stdout_has "max \|Eq. 7 \(theta_a = theta_s\) - forward\| / \|theta_v_ddot\| [0-9.]+e-1[0-9]"
if grep -q "a model difference" "$WORK/out"; then fail "analyze, prescribed: blames tau_f and D"; fi
run 2 -- analyze "$P" --at 99; stderr_has "outside the run"
run 2 -- analyze "$P" --at abc; stderr_has "not a finite number"

# --- numerical failures: exit 3 with a clear reason, no output ---
run 3 -- simulate "$P" --set initial.head=[0,0,0] --out "$OUT.sing"
stderr_has "singular"; no_file "$OUT.sing"
run 3 -- simulate "$P" --set nominal.singular_distance=0.01 --set initial.head=[0.03,0,0] --out "$OUT.sing"
stderr_has "singular"; stderr_has "stopped at t = "; stderr_has "CV_RHSFUNC_FAIL"; no_file "$OUT.sing"
run 3 -- simulate "$P" --set simulation.max_steps=20 --out "$OUT.work"
stderr_has "CV_TOO_MUCH_WORK"; no_file "$OUT.work"

# --- bad input: each names the key (and line for file errors), exit 2, no file ---
bad() { # bad PATTERN -- ARGS...: exit 2, stderr matches, no output written
  local pat=$1; shift; shift
  run 2 -- "$@" --out "$WORK/bad.csv" && stderr_has "$pat"
  no_file "$WORK/bad.csv"
}
bad "robot.links.*at least 2|robot.links" -- simulate "$P" --set robot.links=1
bad "robot.links" -- simulate "$P" --set robot.links=2.5
bad "robot.links" -- simulate "$P" --set robot.links=abc
bad "robot.length" -- simulate "$P" --set robot.length=0
bad "robot.mass" -- simulate "$P" --set robot.mass=-0.1
bad "robot.inertia" -- simulate "$P" --set robot.inertia=0
bad "robot.length.*expected 9" -- simulate "$P" --set robot.length=[0.1,0.1]
bad "friction.ct" -- simulate "$P" --set friction.ct=-1
bad "friction.model.*viscous" -- simulate "$P" --set friction.model=sand
bad "drive.stiffness" -- simulate "$P" --set drive.stiffness=-5
bad "simulation.rtol" -- simulate "$P" --set simulation.rtol=0
bad "simulation.rtol" -- simulate "$P" --set simulation.rtol=-1e-6
bad "simulation.duration" -- simulate "$P" --set simulation.duration=.nan
bad "gait.amplitude" -- simulate "$P" --set gait.amplitude=.inf
bad "gait.frequency" -- simulate "$P" --set gait.frequency=1e999
bad "initial.head.*3" -- simulate "$P" --set initial.head=[1,2]
bad "nominal.type.*RPR" -- simulate "$P" --set nominal.type=XYZ
bad "unknown key 'lenght'.*length" -- simulate "$P" --set robot.lenght=0.1
bad "--set" -- simulate "$P" --set robot.links
bad "No such file|cannot" -- simulate "$WORK/missing.yaml"

problem unknown.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 1.0, color: blue}
Y
bad "unknown.yaml:4:[0-9]+: .*simulation.color" -- simulate "$WORK/unknown.yaml"

problem missing.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 1.0}
Y
bad "missing.yaml:1:[0-9]+: .*robot.inertia.*(missing|required)" -- simulate "$WORK/missing.yaml"

problem type.yaml <<'Y'
robot:
  links: 3
  length: 0.1
  mass: [0.1, heavy, 0.1]
  inertia: 0.1
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 1.0}
Y
bad "type.yaml:4:[0-9]+: .*robot.mass" -- simulate "$WORK/type.yaml"

problem range.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
friction: {model: viscous, ct: 0.1, cn: -2.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 1.0}
Y
bad "range.yaml:2:[0-9]+: .*friction.cn" -- simulate "$WORK/range.yaml"

problem nan.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, .nan, 0]}
simulation: {duration: 1.0}
Y
bad "nan.yaml:3:[0-9]+: .*initial.head" -- simulate "$WORK/nan.yaml"

problem syntax.yaml <<'Y'
robot: {links: 3, length: 0.1
gait: [
Y
bad "syntax.yaml:[0-9]+:[0-9]+" -- simulate "$WORK/syntax.yaml"

: >"$WORK/empty.yaml"
bad "empty.yaml" -- simulate "$WORK/empty.yaml"

# an output path in a missing directory is refused before any work
run 2 -- simulate "$P" --out "$WORK/no/such/dir/x.csv"; stderr_has "no/such/dir"


# issue 16: the summary's quadratures (work, effort) print only the digits
# that hold: the same line whatever the output step (before, paper-8r's
# effort read 3.8522, 3.85206 and 3.85154 at output steps 0.1, 0.01, 0.001)
for dt in 0.1 0.01 0.001; do
  run 0 -- simulate "$P" --set simulation.output_step=$dt --out "$WORK/q.csv"
  stderr_has "significant digits: quadratures are not in the error test"
  grep "^  work " "$WORK/err" >"$WORK/work-$dt"
done
CHECKS=$((CHECKS + 1))
cmp -s "$WORK/work-0.1" "$WORK/work-0.01" && cmp -s "$WORK/work-0.01" "$WORK/work-0.001" ||
  fail "the work line changes with the output step: $(cat "$WORK"/work-*)"

# issue 12.8 (tests/test_run.c holds the case that failed before): SIGTERM is heard between output times so close that CVODES
# interpolates them without calling the right-hand side (10^7 rows here):
# exit 130 within a second or two, no output and no temporary left
DENSE="$WORK/dense/d.csv"; mkdir -p "$WORK/dense"
"$ROOTLESS" simulate "$P" --set simulation.duration=1e-9 --set simulation.output_step=1e-16 \
  --out "$DENSE" --quiet 2>"$WORK/dense.err" &
pid=$!
sleep 1
kill -TERM $pid
for _ in $(seq 40); do kill -0 $pid 2>/dev/null || break; sleep 0.05; done
CHECKS=$((CHECKS + 1))
if kill -0 $pid 2>/dev/null; then
  fail "dense output: still running 2 s after SIGTERM"; kill -9 $pid
fi
wait $pid; code=$?
CHECKS=$((CHECKS + 1))
[ "$code" = 130 ] || fail "dense output: SIGTERM gave exit $code, expected 130: $(cat "$WORK/dense.err")"
CHECKS=$((CHECKS + 1))
[ -z "$(ls -A "$WORK/dense")" ] || fail "dense output: left $(ls "$WORK/dense")"

finish
