#!/usr/bin/env bash
# The committed gallery (results/README.md, results/gallery/, by
# scripts/gallery.sh): every file it links exists, and every file in it is a
# whole figure or page, not empty (a plot that drew nothing once left a 0-byte
# forward-path.png there).
. "$(dirname "$0")/lib.sh"

G="$SRC/results/gallery"
[ -d "$G" ] || { fail "no $G"; finish; exit; }
for f in "$G"/*; do
  CHECKS=$((CHECKS + 1))
  case $f in
    *.png) [ -s "$f" ] && [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] \
             || fail "$f: not a PNG ($(wc -c <"$f") bytes)" ;;
    *.html) [ -s "$f" ] && grep -q '</html>' "$f" || fail "$f: not a whole page ($(wc -c <"$f") bytes)" ;;
    *) [ -s "$f" ] || fail "$f: empty" ;;
  esac
done
for link in $(grep -o '(gallery/[^)]*)' "$SRC/results/README.md" | tr -d '()' | sort -u); do
  CHECKS=$((CHECKS + 1))
  [ -s "$SRC/results/$link" ] || fail "results/README.md links $link, which is missing or empty"
done
finish
