#!/usr/bin/env bash
# Hostile input to the problem-file loader (issue 12, items 2, 5, 6, 7, 14;
# issue 16's angles in degrees), through the real binary: each class with a
# variant or two, answered with its exit code, a message naming what is
# wrong and where (FILE:LINE:COL or --set KEY=VALUE), and no output left.
. "$(dirname "$0")/lib.sh"

M="$SRC/problems/library/motion.yaml"
T="$SRC/problems/library/targets.yaml"
F="$SRC/problems/forward.yaml"
OUT="$WORK/out.csv"
JSON="$WORK/result.json" # expect (lib.sh): nothing is left here or at OUT

sim() { expect "$1" "$2" -- simulate "$3" "${@:4}" --quiet --out "$OUT"; }

problem base.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 0.1}
Y
B="$WORK/base.yaml"

# --- a check on a mapping an override reached deep inside (was SIGSEGV) ---
sim 2 'motion.yaml:[0-9]+:[0-9]+: library.grid: [0-9]+ entries, more than' "$M" \
  --set library.grid.offset.count=1000000 --set library.grid.amplitude.count=100
sim 2 'targets.yaml:[0-9]+:[0-9]+: library.grid: [0-9]+ entries, more than' "$T" \
  --set library.grid.x.step=0 --set library.grid.x.count=100000 --set library.grid.y.count=100000
problem nogait.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
initial: {head: [0, 0, 0]}
simulation: {duration: 0.1}
Y
sim 2 'nogait.yaml:1:1: gait.amplitude: required key is missing' "$WORK/nogait.yaml" \
  --set robot.length=0.2
sim 2 '^rootless simulate: --set robot.mass=\[1, -1, 1\]: robot.mass\[1\]: must be > 0' "$B" \
  --set 'robot.mass=[1, -1, 1]'

# --- bounded reads: a cap with its reason, for every reader of problems ---
sim 2 '/dev/zero: larger than 64 MiB, the cap on an input file' /dev/zero
expect 2 '/dev/zero: larger than 64 MiB' -- plan /dev/zero --quiet --out "$JSON"
expect 2 '/dev/zero: larger than 64 MiB' -- library build /dev/zero --db "$WORK/lib.db" --quiet
no_file "$WORK/lib.db"
run 0 -- simulate "$B" --quiet --out "$WORK/tr.csv"
run 2 -- animate "$WORK/tr.csv" --problem /dev/zero --out "$WORK/a.html"
stderr_has '--problem: /dev/zero: larger than 64 MiB'
no_file "$WORK/a.html"
# a plan result read back (--warm-start) has the same cap
TURN="$SRC/problems/turn.yaml"
expect 2 '^rootless plan: --warm-start: /dev/zero: larger than 64 MiB, the cap on an input file' \
  -- plan "$TURN" --warm-start /dev/zero --quiet --out "$JSON"
# ... and interruptible: a pipe that never ends, SIGTERM and SIGINT heard.
# interrupted SIG PATTERN -- ARGS...: rootless ARGS, reading $WORK/fifo (a
# writer stays: the read blocks, never at EOF), hears SIG: exit 130, stderr
# matches PATTERN, nothing left at OUT or JSON
interrupted() {
  local sig=$1 pat=$2 pid got; shift 3
  CHECKS=$((CHECKS + 1))
  LAST="rootless $* (SIG$sig)"
  rm -f "$WORK/fifo"
  mkfifo "$WORK/fifo"
  exec 7<>"$WORK/fifo"
  "$ROOTLESS" "$@" >"$WORK/out" 2>"$WORK/err" &
  pid=$!
  sleep 0.5
  kill -"$sig" "$pid"
  wait "$pid"
  got=$?
  exec 7>&-
  [ "$got" = 130 ] || fail "$LAST: exit $got, expected 130; stderr: $(head -c 300 "$WORK/err")"
  grep -Eq -- "$pat" "$WORK/err" || fail "$LAST: stderr lacks /$pat/: $(cat "$WORK/err")"
  no_file "$OUT"
  no_file "$JSON"
}
for sig in TERM INT; do
  interrupted "$sig" 'fifo: interrupted' -- simulate "$WORK/fifo" --quiet --out "$OUT"
  interrupted "$sig" '--warm-start: .*fifo: interrupted' -- plan "$TURN" --warm-start "$WORK/fifo" \
    --quiet --out "$JSON"
done

# --- the node limit first: large flow lists and mappings fail fast and say why ---
python3 -c "print('x: [' + ','.join(['0'] * 3000000) + ']')" >"$WORK/list.yaml"
sim 2 'list.yaml:1:[0-9]+: more than 100000 keys and values' "$WORK/list.yaml"
python3 -c "print('\n'.join('k%d: 1' % i for i in range(160000)))" >"$WORK/keys.yaml"
sim 2 'keys.yaml:[0-9]+:[0-9]+: more than 100000 keys and values' "$WORK/keys.yaml"
python3 -c "print('\n'.join('k%d: 1' % i for i in range(10000)) + '\nk5: 2')" >"$WORK/dup.yaml"
sim 2 'dup.yaml:10001:1: k5: duplicate key \(first given at line 6\)' "$WORK/dup.yaml"
# the limit counts the overrides' values too (one argument is at most 128 KiB)
L50K="[$(python3 -c "print(','.join(['0'] * 50000))")]"
sim 2 '^rootless simulate: --set name=\[0,.*: name: more than 100000 keys and values in the file and its overrides' \
  "$B" --set "description=$L50K" --set "name=$L50K"

# --- YAML tags honoured ---
problem tag.yaml <<'Y'
robot: {links: 3, length: !!str 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 0.1}
Y
sim 2 'tag.yaml:1:[0-9]+: robot.length: expected a number, got the string "0.1" \(tagged !!str\)' "$WORK/tag.yaml"
sim 2 '^rootless simulate: --set gait.amplitude=!!str 0.3: gait.amplitude: expected a number' "$B" \
  --set 'gait.amplitude=!!str 0.3'
sim 2 'gait.amplitude: expected a number.*tagged !deg' "$B" --set 'gait.amplitude=!deg 30'
run 0 -- simulate "$B" --set 'gait.amplitude=!!float 0.3' --set 'name=!!str 42' --quiet --out "$OUT"
rm -f "$OUT"

# --- plan.ipopt: nothing that reaches files, the standard output or shared libraries ---
problem ipopt.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 0.1}
target: {pose: [0.01, 0, 0]}
plan:
  ipopt: {max_iter: 5, output_file: IPOPT_OUT}
Y
ipopt_case() { # PATTERN ARGS...: refused in plan, nothing written, nothing on stdout
  local pat=$1; shift
  cd "$WORK" || return # a relative file name would land here
  expect 2 "$pat" -- "$@"
  cd - >/dev/null || return
  [ -s "$WORK/out" ] && fail "$LAST: wrote to stdout: $(head -c 200 "$WORK/out")"
  no_file "$WORK/IPOPT_OUT"
  no_file "$WORK/ipopt.out"
}
ipopt_case 'ipopt.yaml:7:[0-9]+: plan.ipopt.output_file: refused' plan "$WORK/ipopt.yaml" --quiet --out "$JSON"
ipopt_case 'ipopt.yaml:7:[0-9]+: plan.ipopt.output_file: refused' simulate "$WORK/ipopt.yaml" --quiet --out "$OUT"
for o in output_file=ipopt.out option_file_name=ipopt.opt print_options_documentation=yes \
  print_user_options=yes print_level=12 file_print_level=5 sb=no linear_solver=ma27 \
  linear_system_scaling=mc19 hessian_approximation=exact; do
  ipopt_case "^rootless plan: --set plan.ipopt.$o: plan.ipopt.${o%%=*}: refused" \
    plan "$F" --set "plan.ipopt.$o" --quiet --out "$JSON"
done
ipopt_case 'plan.ipopt.output_file: refused' bench "$F" --solvers ipopt --set plan.ipopt.output_file=ipopt.out \
  --out "$WORK/bench" --quiet
no_file "$WORK/bench"
ipopt_case 'plan.ipopt.output_file: refused' library build "$T" --db "$WORK/t.db" \
  --set plan.ipopt.output_file=ipopt.out --quiet
no_file "$WORK/t.db"
# checked by Ipopt itself, silently: a message naming the option, no documentation
for o in no_such_option=3 max_iter=-5 mu_strategy=bogus tol=abc; do
  ipopt_case "--set plan.ipopt.$o: plan.ipopt.${o%%=*}: not accepted by Ipopt" \
    plan "$F" --set "plan.ipopt.$o" --quiet --out "$JSON"
  grep -q '###\|Valid Settings' "$WORK/err" && fail "$LAST: Ipopt's documentation on stderr"
done
# an integer-looking value of a real option is taken as a number: the result
# on the standard output is JSON alone (Ipopt printed its refusal of the
# integer, documentation and all, at the head of it)
run 3 -- plan "$F" --set plan.ipopt.obj_scaling_factor=2 --set plan.ipopt.max_iter=3 --quiet
[ "$(head -c 1 "$WORK/out")" = "{" ] || fail "$LAST: stdout is not the result alone: $(head -c 200 "$WORK/out")"
grep -q '###\|Tried to set' "$WORK/out" "$WORK/err" && fail "$LAST: Ipopt's complaint printed"

# --- angles in degrees by mistake: a warning naming the key, and the run goes on ---
run 0 -- simulate "$B" --set gait.amplitude=30 --quiet --out "$OUT"
stderr_has '^rootless simulate: warning: gait.amplitude: 30 rad is beyond 2 pi'
run 0 -- simulate "$B" --set 'initial.head=[0, 0, 90]' --quiet --out "$OUT"
stderr_has 'warning: initial.head\[2\]: 90 rad is beyond 2 pi'
run 0 -- simulate "$B" --set gait.amplitude=1.1 --set gait.offset=0.3 --quiet --out "$OUT"
stderr_has 'warning: gait.amplitude: 1.1 rad \(\+ \|gait.offset\| 0.3\) swings the joints beyond plan.joint_limit'
run 0 -- simulate "$B" --quiet --out "$OUT"
[ -s "$WORK/err" ] && fail "$LAST: a warning without cause: $(cat "$WORK/err")"
rm -f "$OUT"
# (a missing warm start ends plan right after loading: the warnings come first)
run 2 -- plan "$F" --target -0.35,0.4,90 --warm-start "$WORK/none.json" --quiet --out "$JSON"
stderr_has '^rootless plan: warning: --target PHI: 90 rad is beyond 2 pi'
[ "$(grep -c 'warning' "$WORK/err")" = 1 ] || fail "$LAST: warned more than once: $(cat "$WORK/err")"
run 2 -- plan "$F" --set 'target.pose=[-0.35, 0.4, 90]' --warm-start "$WORK/none.json" --quiet --out "$JSON"
stderr_has 'warning: target.pose\[2\]: 90 rad is beyond 2 pi'
no_file "$JSON"

finish
