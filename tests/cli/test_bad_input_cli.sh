#!/usr/bin/env bash
# The bad-input matrix of issue 7, through the real binary: every kind of
# input a user can get wrong, each answered with its documented exit code
# (2 bad input, 3 numerical failure, 130 interrupted), a message naming what
# was wrong, and no output file (or temporary) left behind. The cases that
# test_simulate_cli.sh already covers (links = 1, zero length, .nan duration,
# unknown keys in a file, the RPR singularity at the start and mid-run, a
# missing output directory, ...) are not repeated here.
. "$(dirname "$0")/lib.sh"

P="$SRC/problems/paper-8r.yaml"
F="$SRC/problems/forward.yaml"
OUT="$WORK/out.csv"
JSON="$WORK/result.json" # expect (lib.sh): nothing is left here or at OUT

sim() { expect "$1" "$2" -- simulate "$3" "${@:4}" --out "$OUT"; }

problem base.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 0.1}
Y
B="$WORK/base.yaml"
run 0 -- simulate "$B" --quiet --out "$OUT" || fail "the base problem should run"
rm -f "$OUT"

# --- malformed YAML: a syntax error with its line and column ---
printf 'name: "unclosed\n' >"$WORK/quote.yaml"
sim 2 'quote.yaml:1:[0-9]+: YAML syntax error' "$WORK/quote.yaml"
printf 'robot:\n\tlinks: 3\n' >"$WORK/tab.yaml"
sim 2 'tab.yaml:2:[0-9]+: YAML syntax error: tab' "$WORK/tab.yaml"
printf 'robot: {links: 3}\nrobot: {links: 4}\n' >"$WORK/dup.yaml"
sim 2 'dup.yaml:2:1: robot: duplicate key' "$WORK/dup.yaml"
printf 'robot: {links: 3}\n---\nrobot: {links: 4}\n' >"$WORK/two.yaml"
sim 2 'two.yaml:3:1: .*second' "$WORK/two.yaml"
printf -- '- a\n- b\n' >"$WORK/list.yaml"
sim 2 'list.yaml:1:1: .*must be a mapping.*a list' "$WORK/list.yaml"
printf 'a: &x [*x]\n' >"$WORK/cycle.yaml"
sim 2 'cycle.yaml:1:[0-9]+: .*cyclic' "$WORK/cycle.yaml"
printf 'a: *nowhere\n' >"$WORK/alias.yaml"
sim 2 'alias.yaml:1:[0-9]+: .*alias' "$WORK/alias.yaml"
# a billion laughs: ten lists of ten aliases of the one before
{
  echo 'a0: &a0 [x, x, x, x, x, x, x, x, x, x]'
  for i in 1 2 3 4 5 6 7 8; do
    printf 'a%d: &a%d [' "$i" "$i"
    for j in 1 2 3 4 5 6 7 8 9; do printf '*a%d, ' $((i - 1)); done
    printf '*a%d]\n' $((i - 1))
  done
} >"$WORK/laughs.yaml"
sim 2 'laughs.yaml:1:1: aliases expand .* more than 100000 nodes' "$WORK/laughs.yaml"
# ... and with an anchor shadowed by a later one of the same name, which the
# expansion bound (by name) would miscount (a fuzz_problem find)
printf 'a0: &a0 [x, x]\na1: &a1 [*a0, *a0]\na2: &a0 [*a1, *a1]\n' >"$WORK/shadow.yaml"
sim 2 'shadow.yaml:3:9: anchor &a0 is defined twice \(first at line 1\)' "$WORK/shadow.yaml"
# a null key, then any --set: libfyaml crashed placing the mapping (a fuzz find)
printf ':   we\n' >"$WORK/nullkey.yaml"
sim 2 'nullkey.yaml: keys must be names, got null' "$WORK/nullkey.yaml" --set robot.links=3

# --- empty files: whitespace, a comment, a bare document marker ---
printf '  \n\n   \n' >"$WORK/blank.yaml"
sim 2 'blank.yaml:1:1: empty problem file' "$WORK/blank.yaml"
printf '# nothing but a comment\n' >"$WORK/comment.yaml"
sim 2 'comment.yaml:1:1: empty problem file' "$WORK/comment.yaml"
printf -- '---\n' >"$WORK/dashes.yaml"
sim 2 'dashes.yaml.*must be a mapping.*null' "$WORK/dashes.yaml"

# --- binary garbage: an executable, a stray byte, a NUL in the text ---
sim 2 ':1:1: control character U\+007F .*not a text file' "$ROOTLESS"
{ head -c 40 "$B"; printf '\222'; tail -c +41 "$B"; } >"$WORK/latin1.yaml"
sim 2 'latin1.yaml:1:41: byte 0x92 is not UTF-8' "$WORK/latin1.yaml"
printf 'robot: {links: 3\000}\n' >"$WORK/nul.yaml"
sim 2 'nul.yaml:1:17: control character U\+0000' "$WORK/nul.yaml"
printf '%%YAML 1.2 \222\n' >"$WORK/directive.yaml" # once hung libfyaml for good
sim 2 'directive.yaml:1:[0-9]+: byte 0x92' "$WORK/directive.yaml"
sim 2 'name: value is not valid YAML: byte 0x92' "$B" --set "$(printf 'name=\222')"
run 2 -- plan "$F" --warm-start "$ROOTLESS" --out "$JSON"; stderr_has "warm-start: .*not valid JSON"
no_file "$JSON"

# --- wrong types ---
sim 2 'robot: expected a mapping, got 5' "$B" --set robot=5
sim 2 'robot.links: expected an integer, got the string "5"' "$B" --set 'robot.links="5"'
sim 2 'robot.links: expected an integer, got a list' "$B" --set 'robot.links=[5]'
sim 2 "gait.amplitude: expected a number, got 'true'" "$B" --set gait.amplitude=true
sim 2 'initial.head: expected a list of 3 values, got a mapping' "$B" --set 'initial.head={x: 1}'
sim 2 "simulation.method: unknown value '3' \(expected bdf or adams\)" "$B" --set simulation.method=3
sim 2 'drive.stiffness: expected 2 values, one per joint' "$B" --set 'drive.stiffness=[1,2,3]'

# --- unknown keys, with a suggestion ---
sim 2 "robots: unknown key 'robots' \(did you mean 'robot'\?\)" "$B" --set robots.links=3
sim 2 "gait.amplitud: unknown key 'amplitud' \(did you mean 'amplitude'\?\)" "$B" --set gait.amplitud=0.3
sim 2 "robot.links takes a value, not keys" "$B" --set robot.links.count=3

# --- huge numbers ---
sim 2 'robot.links: integer out of range' "$B" --set robot.links=99999999999999999999
sim 2 'robot.mass: not a finite number: 1e999 is out of range' "$B" --set robot.mass=1e999
# too many output steps: the key at fault, at its place (it blamed output_step
# with "inf output steps", at no line)
sim 2 'set simulation.duration=1e300: simulation.duration: 1e\+300 s at simulation.output_step 0.01 s is more than 1e\+07 output steps' "$B" --set simulation.duration=1e300
{ head -3 "$B"; printf 'simulation:\n  duration: 1e308\n'; } >"$WORK/long.yaml"
sim 2 'long.yaml:5:13: simulation.duration: 1e\+308 s at .* more than 1e\+07 output steps \(at this step, at most 1e\+05 s\)$' "$WORK/long.yaml"
problem fine.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation:
  duration: 10
  output_step: 1e-9
Y
sim 2 'fine.yaml:6:16: simulation.output_step: 1e-09 s over simulation.duration 10 s is 1e\+10 output steps, more than 1e\+07' "$WORK/fine.yaml"
sim 3 'not finite' "$B" --set gait.frequency=1e300
sim 3 'not positive definite' "$B" --set robot.length=1e200

# a head 1e300 m away was accepted, and d2 = |head - base| was inf in every row
sim 2 'initial.head\[0\]: must be in \[-1000000, 1000000\], got 1e300' "$P" --set nominal.type=PPR --set 'initial.head=[1e300,0,0]'
sim 2 'nominal.base\[1\]: must be in \[-1000000, 1000000\], got -1e7' "$B" --set 'nominal.base=[0,-1e7]'
# the writer's last guard: a value that overflows anyway (ke = qd'Mq/2 with
# masses of 1e300 kg) fails the run, exit 3, naming the column and time, and
# no file (nor anything on standard output) holds inf
sim 3 'not finite: column ke is inf at t = 0 s; no output written' "$B" --set robot.mass=1e300 --set robot.inertia=1e300 --set gait.frequency=1e5
run 3 -- simulate "$B" --set robot.mass=1e300 --set robot.inertia=1e300 --set gait.frequency=1e5
if [ -s "$WORK/out" ]; then fail "a non-finite trajectory reached standard output"; fi
# --- NaN and infinity ---
sim 2 'gait.amplitude: not a finite number: -.inf' "$B" --set gait.amplitude=-.inf
sim 2 'robot.length\[1\]: not a finite number: .NaN' "$B" --set 'robot.length=[0.1,.NaN,0.1]'
sim 2 "gait.amplitude: expected a number, got 'nan'" "$B" --set gait.amplitude=nan

# --- the number of links: at least 2, at most RR_MAX_LINKS = 1000 ---
sim 2 'robot.links: must be in \[2, 1000\], got 0' "$B" --set robot.links=0
sim 2 'robot.links: must be in \[2, 1000\], got -3' "$B" --set robot.links=-3
sim 2 'robot.links: must be in \[2, 1000\], got 1001' "$B" --set robot.links=1001
sim 2 'robot.links: must be in \[2, 1000\], got 10000' "$B" --set robot.links=10000

# --- zero or negative physical parameters ---
sim 2 'robot.mass\[1\]: must be > 0, got -1' "$B" --set 'robot.mass=[0.1,-1,0.1]'
sim 2 'robot.length: must be > 0, got -0.1' "$B" --set robot.length=-0.1
sim 2 'friction.eps: must be > 0, got 0' "$B" --set friction.eps=0
sim 2 'friction.g: must be >= 0, got -9.81' "$B" --set friction.g=-9.81
sim 2 'friction.cr: must be >= 0' "$B" --set friction.cr=-1
sim 2 'drive.damping: must be >= 0, got -1' "$B" --set drive.damping=-1
sim 2 'nominal.singular_distance: must be > 0, got 0' "$B" --set nominal.singular_distance=0

# --- tolerances and steps out of range ---
# tolerances in [1e-15, 1e-2] (rtol) and [1e-16, 1e-3] (atol): past the
# ceilings paper-8r's trajectory is not the model's (atol 1e300 put its head
# at 3.7e25 m and exited 0)
sim 2 'simulation.rtol: must be in \[1e-15, 0.01\], got 1$' "$B" --set simulation.rtol=1
sim 2 'simulation.rtol: must be in \[1e-15, 0.01\], got 0.02' "$B" --set simulation.rtol=0.02
sim 2 'simulation.rtol: must be in \[1e-15, 0.01\], got 1e-16' "$B" --set simulation.rtol=1e-16
sim 2 'simulation.atol: must be in \[1e-16, 0.001\], got 0$' "$B" --set simulation.atol=0
sim 2 'simulation.atol: must be in \[1e-16, 0.001\], got -1e-10' "$B" --set simulation.atol=-1e-10
sim 2 'simulation.atol: must be in \[1e-16, 0.001\], got 1e-17' "$B" --set simulation.atol=1e-17
sim 2 'simulation.atol: must be in \[1e-16, 0.001\], got 1$' "$B" --set simulation.atol=1
sim 2 'simulation.atol: must be in \[1e-16, 0.001\], got 1e300' "$P" --set simulation.atol=1e300
run 0 -- simulate "$B" --quiet --set simulation.rtol=1e-2 --set simulation.atol=1e-3 --out "$OUT" ||
  fail "the largest tolerances should be accepted"
rm -f "$OUT"
sim 2 'simulation.output_step: must be > 0, got 0' "$B" --set simulation.output_step=0
sim 2 'simulation.output_step: must be <= simulation.duration' "$B" --set simulation.output_step=5
sim 2 'simulation.max_steps: must be >= 1, got 0' "$B" --set simulation.max_steps=0
sim 2 'simulation.max_step: must be >= 0, got -1' "$B" --set simulation.max_step=-1
expect 2 'plan.rtol: must be in \[1e-15, 0.01\], got 2' -- plan "$F" --set plan.rtol=2 --out "$JSON"
expect 2 'plan.atol: must be in \[1e-16, 0.001\], got 0.1' -- plan "$F" --set plan.atol=0.1 --out "$JSON"
expect 2 'plan.verify_rtol: must be in \[1e-15, 0.01\], got 0.5' -- plan "$F" --set plan.verify_rtol=0.5 --out "$JSON"
expect 2 'plan.verify_atol: must be in \[1e-16, 0.001\], got 0$' -- plan "$F" --set plan.verify_atol=0 --out "$JSON"
expect 2 'plan.verify_atol: must be in \[1e-16, 0.001\], got 1e300' -- plan "$F" --set plan.verify_atol=1e300 --out "$JSON"
expect 2 'target.tolerance.position: must be > 0, got 0' -- plan "$F" --set target.tolerance.position=0 --out "$JSON"
expect 2 'target.tolerance.heading: must be > 0, got -1' -- plan "$F" --set target.tolerance.heading=-1 --out "$JSON"

# --- a target at NaN (or infinity, or not three numbers) ---
expect 2 "--target: expected X,Y,PHI .* got 'nan,0,0'" -- plan "$F" --target nan,0,0 --out "$JSON"
expect 2 "--target: expected X,Y,PHI .* got '0.25,.nan,0'" -- plan "$F" --target 0.25,.nan,0 --out "$JSON"
expect 2 "--target: expected X,Y,PHI .* got '1e999,0,0'" -- plan "$F" --target 1e999,0,0 --out "$JSON"
expect 2 "--target: expected X,Y,PHI .* got '1,2'" -- plan "$F" --target 1,2 --out "$JSON"
expect 2 'target.pose\[0\]: not a finite number: .nan' -- plan "$F" --set 'target.pose=[.nan,0,0]' --out "$JSON"
expect 2 'target.pose\[2\]: not a finite number: .inf' -- plan "$F" --set 'target.pose=[0,0,.inf]' --out "$JSON"

# --- the RPR singularity for the planner: a numerical failure, exit 3, and
# a result that says failed and why ---
run 3 -- plan "$F" --set nominal.type=RPR --set nominal.base=[0,0] --out "$JSON"
stderr_has '-> failed \(start 0: initial.head: .* on the RPR base point .* singular'
grep -q '"status":[[:space:]]*"failed"' "$JSON" || fail "RPR singular plan: status failed expected"
grep -q 'singular' "$JSON" || fail "RPR singular plan: the result does not say why"
rm -f "$JSON"

# --- a warm start that is not a usable result ---
printf '{"gait": {"mode": "constant", "phase0": 0, "amplitude": null, "frequency": 1,
  "phase_lag": 1, "offset": 0}, "horizon": 5}\n' >"$WORK/nan-gait.json"
expect 2 'nan-gait.json: gait.amplitude: expected a number' -- plan "$F" --warm-start "$WORK/nan-gait.json" --out "$JSON"
printf '{"horizon": 5}\n' >"$WORK/no-gait.json"
expect 2 'no-gait.json: gait: missing' -- plan "$F" --warm-start "$WORK/no-gait.json" --out "$JSON"

# --- output paths that cannot be written, even as root ---
mkdir -p "$WORK/adir"
expect 2 "--out: cannot write '$WORK/adir': it is a directory" -- simulate "$B" --out "$WORK/adir"
expect 2 "--out: cannot write '$WORK/nodir/r.json': No such file" -- plan "$F" --out "$WORK/nodir/r.json"
expect 2 "--trajectory: cannot write '$WORK/nodir/t.csv': No such file" -- plan "$F" --out "$JSON" \
  --trajectory "$WORK/nodir/t.csv"
expect 2 "--out: cannot write '$WORK/adir': it is a directory" -- plan "$F" --out "$WORK/adir"
# sysfs refuses new files to root too
if [ -d /sys/kernel ] && ! touch /sys/rootless-probe 2>/dev/null; then
  run 2 -- simulate "$B" --out /sys/rootless.csv; stderr_has "cannot write '/sys/rootless.csv': Permission denied"
  run 2 -- plan "$F" --out /sys/rootless.json; stderr_has "cannot write '/sys/rootless.json': Permission denied"
else
  echo "note: /sys accepts new files here; the permission case is skipped"
fi
# a full device: the write fails and says so, and the device stays a device
if [ -c /dev/full ]; then
  run 2 -- simulate "$B" --quiet --out /dev/full; stderr_has "writing '/dev/full' failed: No space left"
  [ -c /dev/full ] || fail "--out /dev/full replaced the device node"
  # plan's --trajectory on a full device is a write failure (2), not a
  # numerical one (it exited 3)
  run 2 -- plan "$F" --quiet --out "$JSON" --trajectory /dev/full
  stderr_has "--trajectory: writing '/dev/full' failed: No space left"
  rm -f "$JSON"
  # standard output on a full device: every command says so and exits 2
  # (analyze exited 0 in silence)
  full() {
    local pat=$1; shift
    CHECKS=$((CHECKS + 1)); LAST="rootless $* >/dev/full"
    "$ROOTLESS" "$@" >/dev/full 2>"$WORK/err"
    local got=$?
    [ "$got" = 2 ] || fail "$LAST: exit $got, expected 2"
    stderr_has "$pat: writing standard output failed: No space left"
  }
  full 'rootless analyze' analyze "$B" --quiet
  full 'rootless simulate' simulate "$B" --quiet
  full 'rootless plan' plan "$F" --quiet
  full 'rootless library' library --help
  full 'rootless' --help
  full 'rootless' --version
fi
# devices and links are written in place, never renamed over
run 0 -- simulate "$B" --quiet --out /dev/null
[ -c /dev/null ] || fail "--out /dev/null replaced the device node"
echo old >"$WORK/target.csv"; ln -s "$WORK/target.csv" "$WORK/link.csv"
run 0 -- simulate "$B" --quiet --out "$WORK/link.csv"
[ -L "$WORK/link.csv" ] || fail "--out through a symbolic link replaced the link"
grep -v '^#' "$WORK/target.csv" | head -1 | grep -q '^t,x,y,phi' || fail "--out through a link did not write its file"
# a failed run keeps the old file
echo "keep me" >"$WORK/keep.json"
run 2 -- plan "$F" --set plan.rtol=2 --out "$WORK/keep.json"
grep -q "keep me" "$WORK/keep.json" || fail "a failed plan overwrote its --out file"

# --- numerical faults: exit 3 and a clear reason ---
# the integrator cannot meet its tolerance within its steps
sim 3 'stopped at t = .*CV_TOO_MUCH_WORK' "$B" --set simulation.max_steps=3 --set simulation.rtol=1e-12
# Ipopt stops without converging: the result is written, whole, as not reached
run 3 -- plan "$F" --quiet --set plan.ipopt.max_iter=1 --out "$JSON"
grep -q '"status":[[:space:]]*"not_reached"' "$JSON" || fail "max_iter 1: status not_reached expected"
grep -q '"partial":[[:space:]]*false' "$JSON" || fail "max_iter 1: a finished plan is not partial"
grep -q 'Maximum_Iterations_Exceeded' "$JSON" || fail "max_iter 1: the Ipopt status is not named"
# (a non-finite value as a word: the keys "infeasibility" of the history are not one)
grep -qiE '\b(nan|inf|infinity)\b' "$JSON" && fail "non-finite number in a result"
rm -f "$JSON"

# --- signals mid-run: exit 130, nothing left behind ---
# wait_for FILE PATTERN: until the pattern shows in the file (120 s at most)
wait_for() {
  local i
  for i in $(seq 1200); do
    grep -Eq -- "$2" "$1" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}
# interrupt SIGNAL PATTERN -- ARGS...: start rootless, send SIGNAL once stderr
# matches PATTERN (a progress line), and expect exit 130
interrupt() {
  local sig=$1 pat=$2; shift 3
  CHECKS=$((CHECKS + 1))
  LAST="rootless $* (SIG$sig)"
  : >"$WORK/err"
  "$ROOTLESS" "$@" >"$WORK/out" 2>"$WORK/err" &
  local pid=$!
  wait_for "$WORK/err" "$pat" || fail "$LAST: never showed /$pat/"
  kill -"$sig" "$pid"
  wait "$pid"
  local got=$?
  [ "$got" = 130 ] || fail "$LAST: exit $got, expected 130; stderr: $(tail -c 300 "$WORK/err")"
}
long_sim() { echo simulate "$P" --set simulation.duration=100000 --quiet --out "$OUT"; }
# simulate's summary is not shown on a pipe, so wait for the temporary file
sig_sim() {
  local sig=$1
  CHECKS=$((CHECKS + 1))
  LAST="rootless simulate (SIG$sig)"
  "$ROOTLESS" $(long_sim) >"$WORK/out" 2>"$WORK/err" &
  local pid=$! i
  for i in $(seq 600); do ls "$OUT".tmp.* >/dev/null 2>&1 && break; sleep 0.1; done
  sleep 0.5
  kill -"$sig" "$pid"
  wait "$pid"
  local got=$?
  [ "$got" = 130 ] || fail "$LAST: exit $got, expected 130"
  # one clean line, not CVODES' "CV_RHSFUNC_FAIL: interrupted [... unrecoverable ...]"
  stderr_has "^rootless simulate: interrupted at t = [0-9.e+]+ s; no output written$"
  [ "$(wc -l <"$WORK/err")" = 1 ] || fail "$LAST: more than one line on stderr: $(head -c 400 "$WORK/err")"
  if grep -q "CV_\|unrecoverable" "$WORK/err"; then fail "$LAST: CVODES' failure text shown"; fi
  no_file "$OUT"
}
sig_sim INT
sig_sim TERM
# mid-plan, one start: no start finished, so nothing is written
interrupt TERM 'iter +2 ' -- plan "$F" --set plan.ipopt.max_iter=3000 --out "$JSON"
stderr_has "interrupted; no start had finished, no result written"; no_file "$JSON"
interrupt INT 'iter +2 ' -- plan "$F" --set plan.ipopt.max_iter=3000 --out "$JSON"
stderr_has "interrupted"; no_file "$JSON"
# several starts in parallel workers, the signal to the parent alone: the
# workers stop too
interrupt TERM 'iter +2 ' -- plan "$F" --set plan.starts=2 --set plan.threads=2 \
  --set plan.ipopt.max_iter=3000 --out "$JSON"
no_file "$JSON"
sleep 0.5
pgrep -f -- "--out $JSON" >/dev/null && fail "plan workers still running after SIGTERM"
# several starts, one after another, interrupted in the second: the first,
# which finished and was verified, is written, marked partial
interrupt INT 'start 2/2 +iter +2 ' -- plan "$F" --set plan.starts=2 --set plan.threads=1 \
  --set plan.ipopt.max_iter=3000 --out "$JSON"
stderr_has "interrupted; the best finished start written, marked partial"
if [ -f "$JSON" ]; then
  grep -q '"partial":[[:space:]]*true' "$JSON" || fail "an interrupted result must say partial: true"
  grep -q '"status":[[:space:]]*"interrupted"' "$JSON" || fail "an interrupted result must say so"
  grep -q '"gait"' "$JSON" || fail "a partial result holds the finished start's gait"
  ls "$JSON".tmp.* >/dev/null 2>&1 && fail "a temporary is left beside the partial result"
else
  fail "no partial result after an interrupt in the second start"
fi

finish
