# lib.sh: helpers for CLI tests that run the real `rootless` binary.
# Each test script sources this, calls the checks, and ends with `finish`.
set -u
ROOTLESS=${ROOTLESS_BIN:?ROOTLESS_BIN must name the rootless binary}
SRC=${ROOTLESS_SOURCE_DIR:?ROOTLESS_SOURCE_DIR must name the source tree}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/rootless-cli.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
FAILS=0
CHECKS=0

fail() { echo "FAIL: $*" >&2; FAILS=$((FAILS + 1)); }

# run CODE -- ARGS...: run rootless, keep stdout/stderr in $WORK/out, $WORK/err
# and fail unless the exit code is CODE.
run() {
  local want=$1; shift; [ "$1" = "--" ] && shift
  CHECKS=$((CHECKS + 1))
  "$ROOTLESS" "$@" >"$WORK/out" 2>"$WORK/err"
  local got=$?
  LAST="rootless $*"
  if [ "$got" != "$want" ]; then
    fail "$LAST: exit $got, expected $want; stderr: $(head -c 400 "$WORK/err")"
    return 1
  fi
  return 0
}

# stderr_has PATTERN: the last run's stderr matches the extended regex
stderr_has() {
  grep -Eq -- "$1" "$WORK/err" || fail "$LAST: stderr lacks /$1/: $(head -c 400 "$WORK/err")"
}
stdout_has() {
  grep -Eq -- "$1" "$WORK/out" || fail "$LAST: stdout lacks /$1/: $(head -c 400 "$WORK/out")"
}

# no_file PATH: nothing at PATH and no temporary beside it
no_file() {
  if [ -e "$1" ] || ls "$1".tmp.* >/dev/null 2>&1; then fail "$LAST: left a file at $1"; fi
}

# expect CODE PATTERN -- ARGS...: exit CODE, stderr matches PATTERN, and no
# output (or temporary) left at $OUT or $JSON, the script's output paths
expect() {
  local code=$1 pat=$2; shift 3
  run "$code" -- "$@" && stderr_has "$pat"
  no_file "${OUT:?expect: the script sets OUT}"
  no_file "${JSON:?expect: the script sets JSON}"
}

# problem NAME <<EOF ... EOF: write a problem file into $WORK
problem() { cat >"$WORK/$1"; }

finish() {
  echo "$CHECKS checks, $FAILS failures"
  [ "$FAILS" = 0 ]
}
