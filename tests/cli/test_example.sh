#!/bin/sh
# test_example.sh EXAMPLE ROOTLESS SRC: the front page's C example
# (examples/simulate.c) prints the final head pose that `rootless simulate`
# prints for the same problem, and README.md shows the example as it is.
set -eu
example=$1 rootless=$2 src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "test_example: $*" >&2; exit 1; }
got=$("$example" "$src/problems/forward.yaml") || fail "the example failed"
"$rootless" simulate "$src/problems/forward.yaml" --out "$work/f.csv" 2>"$work/summary" || fail "simulate failed"
want=$(sed -n 's/^  final pose    \(x = [^,]*, y = [^,]*, phi = [^ ]* rad\).*/\1/p' "$work/summary")
[ -n "$want" ] || fail "no final pose in simulate's summary"
case "$got" in *"head at $want") ;; *) fail "example says '$got', simulate '$want'" ;; esac
# the README's block after <!-- example:simulate --> is the file
awk '$0 == "<!-- example:simulate -->" { f = 1; next } f && /^```c/ { b = 1; next } b && /^```/ { exit } b' \
  "$src/README.md" >"$work/readme.c"
cmp -s "$work/readme.c" "$src/examples/simulate.c" || fail "README.md's example differs from examples/simulate.c"
echo "1 passed, 0 failed"
