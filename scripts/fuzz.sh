#!/bin/sh
# fuzz.sh BUILD_DIR [SECONDS]: run each libFuzzer target of BUILD_DIR
# (fuzz_problem, fuzz_result, fuzz_library)
# (configured with CC=clang -DROOTLESS_FUZZ=ON) for SECONDS (default 60) on
# a corpus seeded from the shipped problems (problems/far too), the test problems, the result
# seeds and every regression input. Exits nonzero on the first crash, leak,
# timeout (a hang) or memory blow-up, naming the input it wrote: fix the bug,
# then keep that input as tests/fuzz/regressions/<target>/<what-it-does>,
# which ctest replays in every build (fuzz_regressions_*).
set -eu
cd "$(dirname "$0")/.."
src=$(pwd)
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [SECONDS]}
secs=${2:-60}
work="$build/fuzz-work"
mkdir -p "$work"

# LeakSanitizer needs real stacks into libfyaml (built without frame
# pointers) to match tests/fuzz/lsan.supp (third-party leaks only; see the
# file); 8 frames reach the function it names and keep the unwinding cheap
export ASAN_OPTIONS="${ASAN_OPTIONS:-fast_unwind_on_malloc=0:malloc_context_size=8:detect_leaks=1}"
export LSAN_OPTIONS="suppressions=$src/tests/fuzz/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

status=0
for target in problem result library; do
  bin="$build/tests/fuzz/fuzz_$target"
  [ -x "$bin" ] || { echo "fuzz.sh: $bin not built (cmake --build $build --target fuzz_$target)" >&2; exit 1; }
  corpus="$work/corpus-$target"
  mkdir -p "$corpus"
  case $target in
    problem)
      for f in problems/*.yaml problems/bench/*.yaml problems/library/*.yaml problems/far/*.yaml tests/data/problems/*.yaml; do
        cp "$f" "$corpus/$(echo "$f" | tr / -)"
      done ;;
    result) cp tests/fuzz/seeds/result/*.json "$corpus/" ;;
    library)
      cp tests/fuzz/seeds/library/*.db "$corpus/"
      # the checked-in seeds may be of an older schema: libraries of this
      # build's are made now, with its own rootless (the rootless_cli target)
      if [ -x "$build/rootless" ]; then
        rm -f "$corpus"/now-*
        "$build/rootless" library build problems/library/motion.yaml --db "$corpus/now-motion.db" \
          --set library.grid.amplitude.count=2 --set library.grid.frequency.count=2 \
          --set library.grid.offset.count=1 --set library.grid.offset.from=0 \
          --set library.grid.offset.to=0 --quiet ||
          echo "fuzz.sh: note: no motion library seed made now" >&2
        "$build/rootless" library build problems/library/targets.yaml --db "$corpus/now-targets.db" \
          --set 'library.grid.x={from: 0.2, to: 0.2, count: 1}' \
          --set 'library.grid.y={from: 0, to: 0.05, count: 2}' --set plan.ipopt.max_iter=3 --quiet ||
          echo "fuzz.sh: note: no targets library seed made now" >&2
        rm -f "$corpus"/now-*-wal "$corpus"/now-*-shm
      else
        echo "fuzz.sh: note: no $build/rootless, the library seeds are the checked-in ones" >&2
      fi ;;
  esac
  find "tests/fuzz/regressions/$target" -type f ! -name '.*' -exec cp {} "$corpus/" \;
  maxlen=16384
  [ "$target" = library ] && maxlen=65536 # SQLite files of a few pages
  dict=""
  [ -f "tests/fuzz/$target.dict" ] && dict="-dict=tests/fuzz/$target.dict"
  echo "== fuzz.sh: fuzz_$target for $secs s ($(ls "$corpus" | wc -l) corpus inputs)"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: a blow-up
  # shellcheck disable=SC2086
  if ! "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len="$maxlen" \
      -print_final_stats=1 -artifact_prefix="$work/$target-" $dict "$corpus" \
      >"$work/$target.log" 2>&1; then
    echo "fuzz.sh: fuzz_$target found a failure:" >&2
    grep -E -A30 '^==[0-9]+==ERROR|^SUMMARY|fuzz_.*: |deadly signal|timeout after' "$work/$target.log" | head -60 >&2
    ls "$work/$target-"* >&2 2>/dev/null || true
    status=1
  fi
  grep -E '^#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb' "$work/$target.log" || true
done
exit $status
