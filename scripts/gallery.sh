#!/usr/bin/env bash
# gallery.sh: regenerate results/README.md and results/gallery/: for every
# shipped problem (problems/*.yaml) its path figure (head path, bodies at
# regular times, start, end, target) and a link to its animation.
#
#   scripts/gallery.sh [ROOTLESS_BINARY]      (default: build/rootless)
#
# A problem without a `target:` key is simulated (`rootless simulate`). A
# problem with one is planned (`rootless plan`), and its figure and page show
# the target and its tolerance from the plan result. Needs gnuplot.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-${ROOTLESS:-build/rootless}}
[ -x "$BIN" ] || { echo "gallery.sh: no rootless binary at $BIN (build it, or pass its path)" >&2; exit 2; }
OUT=results/gallery
DATA=$(mktemp -d)
trap 'rm -rf "$DATA"' EXIT
mkdir -p "$OUT"
rm -f "$OUT"/*.png "$OUT"/*.html

# a top-level key's value in a problem file (one line, quotes stripped)
key() { sed -n "s/^$2:[[:space:]]*//p" "$1" | head -1 | sed 's/^["'\'']\(.*\)["'\'']$/\1/'; }

# plan_problem PROBLEM CSV JSON HTML: plan toward the problem's target, writing
# the verified trajectory CSV, the result JSON (target: {pose, tolerance}) and
# the animation (`rootless plan --animate`, which draws the target).
# Exit 0: reached; 3: not reached (the verified trajectory is still drawn, to
# show how far it got) or a numerical failure.
plan_problem() {
  "$BIN" plan "$1" --quiet --trajectory "$2" --out "$3" --animate "$4"
}
have_plan() { "$BIN" plan --help >/dev/null 2>&1; }

rows=()
failed=0
for p in problems/*.yaml; do
  name=$(basename "$p" .yaml)
  csv="$DATA/$name.csv"
  title=$(key "$p" name); title=${title:-$name}
  extra=()
  if grep -q '^target:' "$p" && have_plan; then
    echo "gallery.sh: $name: planning"
    code=0
    rm -f "$OUT/$name.html"
    plan_problem "$p" "$csv" "$DATA/$name.json" "$OUT/$name.html" 2>"$DATA/$name.err" || code=$?
    if [ "$code" != 0 ] && { [ ! -s "$csv" ] || [ ! -s "$DATA/$name.json" ]; }; then
      msg=$(head -c 300 "$DATA/$name.err" | tr '\n' ' ')
      echo "gallery.sh: $name: rootless plan failed (exit $code): $msg" >&2
      rows+=("## $title

[\`$p\`](../$p): **planning failed** (exit $code): $msg
")
      failed=1
      continue
    fi
    extra=(--plan "$DATA/$name.json")
    how="planned (\`rootless plan\`)"
    [ "$code" = 0 ] || how="planned, **target not reached** (\`rootless plan\` exit $code)"
  else
    how="simulated (\`rootless simulate\`)"
    if grep -q '^target:' "$p"; then
      echo "gallery.sh: $name has a target but this rootless has no plan command: simulating its initial gait" >&2
      how="simulated, not planned: this build has no \`rootless plan\`"
    fi
    echo "gallery.sh: $name: simulating"
    "$BIN" simulate "$p" --quiet --out "$csv"
  fi
  "$BIN" plot "$csv" --kind path --problem "$p" "${extra[@]}" --snapshots 6 \
    --title "$title: head path and body" --out "$OUT/$name-path.png"
  [ -s "$OUT/$name.html" ] && [ ${#extra[@]} -gt 0 ] ||
    "$BIN" animate "$csv" --problem "$p" "${extra[@]}" --title "$title" --out "$OUT/$name.html"
  desc=$(key "$p" description)
  rows+=("## $title

${desc:+$desc. }[\`$p\`](../$p), $how. [Animation](gallery/$name.html) (download and open it in a browser: one self-contained page).

![$title: head path and body](gallery/$name-path.png)
")
done

{
  echo "# Results"
  echo
  echo "- [paper/](paper/README.md): the paper's Figs. 2-5 reproduced, and its claims tested with numbers."
  echo "- The gallery below: every shipped problem's path figure (the head's path, the whole body at"
  echo "  regular times fading from early to late, the start, the end, and the target with its"
  echo "  tolerance for planning problems) and its animation."
  echo
  echo "Regenerate this file and \`results/gallery/\` with \`scripts/gallery.sh\` (after building"
  echo "\`build/rootless\`); last run with \`$("$BIN" --version)\`."
  echo
  for r in "${rows[@]}"; do printf '%s\n' "$r"; done
} >results/README.md
# every figure and page whole (rootless plot checks its own output; this also
# covers animate and any future step); tests/cli/test_gallery_files.sh checks
# the committed copy
empty=$(find "$OUT" -type f -empty)
[ -z "$empty" ] || { echo "gallery.sh: empty files in $OUT: $empty" >&2; exit 1; }
echo "gallery.sh: wrote results/README.md and $OUT/ (${#rows[@]} problems)"
[ "$failed" = 0 ] || { echo "gallery.sh: some problems failed (see results/README.md)" >&2; exit 1; }
