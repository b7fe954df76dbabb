#!/bin/sh
# static-checks.sh BUILD_DIR: cppcheck and clang-tidy on the library, the
# program and the fuzz targets; any finding fails. BUILD_DIR must have been
# configured with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON (clang-tidy reads its
# compile_commands.json). The configurations are checked in: .clang-tidy
# (which checks, and why some are left out) and .cppcheck-suppressions.
set -eu
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/static-checks.sh BUILD_DIR}
[ -f "$build/compile_commands.json" ] ||
  { echo "static-checks.sh: no $build/compile_commands.json (configure with -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)" >&2; exit 1; }

echo "== static-checks.sh: cppcheck $(cppcheck --version | cut -d' ' -f2)"
cppcheck --enable=warning,portability,performance --std=c11 --inline-suppr --quiet \
  --suppressions-list=.cppcheck-suppressions --error-exitcode=1 -j 2 \
  -I include -I src src tests/fuzz

echo "== static-checks.sh: clang-tidy $(clang-tidy --version | sed -n 's/.*version \([0-9.]*\).*/\1/p' | head -1)"
tidy=$(command -v run-clang-tidy-14 || command -v run-clang-tidy)
log="$build/clang-tidy.log"
if ! "$tidy" -p "$build" -quiet -j 2 "$(pwd)/src/" "$(pwd)/tests/fuzz/" >"$log" 2>&1; then
  grep -E -A4 'warning:|error:' "$log" | grep -v '^--$' | head -80 >&2
  echo "static-checks.sh: clang-tidy findings (all of them in $log)" >&2
  exit 1
fi
echo "static-checks.sh: clean"
