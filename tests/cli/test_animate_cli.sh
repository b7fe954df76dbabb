#!/usr/bin/env bash
# rootless animate through the real binary, then the page in a real headless
# browser: it must draw the body where the trajectory and MODEL.md's link
# geometry put it at the time asked for (?t=T), the head, the trail, the
# target, and it must play. The screenshots are kept in $ROOTLESS_TEST_OUTPUT.
# Without chromium or the PNG checker the browser part is skipped (exit 77).
. "$(dirname "$0")/lib.sh"

P="$SRC/problems/paper-8r.yaml"
CSV="$WORK/traj.csv"
HTML="$WORK/anim.html"
OUTDIR=${ROOTLESS_TEST_OUTPUT:-$WORK/output}
mkdir -p "$OUTDIR"
L=0.1 # paper-8r's link length

run 0 -- simulate "$P" --set simulation.duration=3 --quiet --out "$CSV"
# the file alone suffices: its robot comment holds the link lengths; the
# rest of the test takes the CSV as an older rootless wrote it (no robot)
run 0 -- animate "$CSV" --title t --out "$WORK/self.html"
run 0 -- animate "$CSV" --title t --problem "$P" --out "$WORK/given.html"
cmp -s "$WORK/self.html" "$WORK/given.html" || fail "the CSV's own robot and --problem give different pages"
grep -v '^#' "$CSV" >"$WORK/old.csv" && mv "$WORK/old.csv" "$CSV"

# --- the page: self-contained, with its controls ---
run 0 -- animate --help; stdout_has "usage: rootless animate"
run 0 -- animate "$CSV" --problem "$P" --target 0.93,0.72,1.0 --tolerance 0.04,0.3 --out "$HTML"
[ -s "$HTML" ] || fail "no page written"
grep -qiE '<script[^>]*src=|<link[^>]*href=|<img[^>]*src=|https?://|@import' "$HTML" \
  && fail "the page loads something from outside: $(grep -oiE '<script[^>]*src=[^>]*|https?://[^" ]*' "$HTML" | head -3)"
for id in view play slider speed trail probe; do
  grep -q "id=\"$id\"" "$HTML" || fail "the page has no #$id"
done
grep -q '"target": {"x": 0.93, "y": 0.72, "phi": 1, "position": 0.04, "heading": 0.3}' "$HTML" \
  || fail "the target is not in the page's data"
nrows=$(($(wc -l <"$CSV") - 1))
nframes=$(awk '/^"frames": \[$/ { on = 1; next } on { n++ } on && /\]\};$/ { exit } END { print n + 0 }' "$HTML")
[ "$nframes" = "$nrows" ] || fail "page has $nframes frames, the CSV $nrows rows"
# --length gives the same page as --problem (same lengths)
run 0 -- animate "$CSV" --length $L --target 0.93,0.72,1.0 --tolerance 0.04,0.3 --out "$WORK/b.html"
cmp -s "$HTML" "$WORK/b.html" || fail "--length $L and --problem give different pages"
# a free heading, as rootless plan takes it: the position alone
run 0 -- animate "$CSV" --length $L --target 0.93,0.72,free --tolerance 0.04 --out "$WORK/free.html"
grep -q '"target": {"x": 0.93, "y": 0.72, "phi": null, "position": 0.04, "heading": 0}' "$WORK/free.html" \
  || fail "--target X,Y,free: not a free-heading target in the page's data"

# --- bad input: exit 2, a reason, no file ---
bad() { # bad PATTERN -- ARGS...
  local pat=$1; shift; shift
  run 2 -- animate "$@" --out "$WORK/bad.html" && stderr_has "$pat"
  no_file "$WORK/bad.html"
}
bad "link lengths" -- "$CSV"
bad "expected one length or 9" -- "$CSV" --length 0.1,0.2
bad "has 5 links, but the trajectory has 9" -- "$CSV" --problem "$P" --set robot.links=5
bad "once: --problem or --length" -- "$CSV" --problem "$P" --length 0.1
bad "--target.*X,Y,PHI" -- "$CSV" --length $L --target 1,2
bad "--target 'free,2,0'.*PHI may be .free." -- "$CSV" --length $L --target free,2,0
bad "--tolerance needs a target" -- "$CSV" --length $L --tolerance 0.1
bad "one trajectory per page" -- "$CSV" "$CSV" --length $L
bad "cannot read" -- "$WORK/missing.csv" --length $L
cut -d, -f1-5 "$CSV" | sed 's/^t,x,y,phi,q1$/t,x,y,psi,q1/' >"$WORK/nophi.csv"
bad "no column 'phi'" -- "$WORK/nophi.csv" --length $L
sed '5s/,[^,]*$//' "$CSV" >"$WORK/short.csv"
bad "short.csv:5: 47 values, but the header has 48 columns" -- "$WORK/short.csv" --length $L
awk -F, -v OFS=, 'NR == 7 { $2 = "nan" } 1' "$CSV" >"$WORK/nan.csv"
bad "nan.csv:7: column 'x': non-finite" -- "$WORK/nan.csv" --length $L
run 2 -- animate "$CSV" --length $L --out "$WORK/no/such/dir/a.html"; stderr_has "cannot write"

# --- the page in a browser ---
CHROMIUM=${ROOTLESS_CHROMIUM:-$(command -v chromium || command -v chromium-browser || true)}
PROBE=${ROOTLESS_PNG_PROBE:-}
if [ "$FAILS" != 0 ]; then finish; exit; fi
if [ -z "$CHROMIUM" ] || [ ! -x "$CHROMIUM" ]; then
  echo "SKIP: no chromium ${CHROMIUM:+at $CHROMIUM }(apt-get install chromium, or scripts/install-deps.sh); $CHECKS checks passed without a browser"
  exit 77
fi
if [ -z "$PROBE" ] || [ ! -x "$PROBE" ]; then
  echo "SKIP: the PNG checker png_probe was not built (libpng-dev missing)"
  exit 77
fi

W=900; H=600 # canvas size, fixed by ?w=&h= so the DOM dump and the screenshot agree
browser() { # browser OUT_ARGS... URL: one headless run with a fresh profile
  local prof; prof=$(mktemp -d "$WORK/profile.XXXXXX")
  timeout 60 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$prof" --force-device-scale-factor=1 --hide-scrollbars \
    --window-size=$W,$((H + 100)) "$@" 2>>"$WORK/chromium.log"
}
# a field of the page's state, from <pre id="probe">{...}</pre> in a DOM dump
probe_field() { grep -o '<pre id="probe">[^<]*' "$WORK/dom" | grep -o "\"$1\":[^,}]*" | head -1 | cut -d: -f2; }

# check_at T ROW: the page at ?t=T shows the trajectory's row ROW
check_at() {
  local T=$1 ROW=$2 url="file://$HTML?t=$1&w=$W&h=$H"
  CHECKS=$((CHECKS + 1))
  browser --dump-dom "$url" >"$WORK/dom"
  grep -q '<pre id="probe">{' "$WORK/dom" || { fail "t=$T: the page's script did not run: $(tail -3 "$WORK/chromium.log")"; return; }
  local t frame scale ox oy left top cw
  t=$(probe_field t); frame=$(probe_field frame); scale=$(probe_field scale)
  ox=$(probe_field ox); oy=$(probe_field oy); left=$(probe_field canvas_left); top=$(probe_field canvas_top)
  cw=$(probe_field canvas_width)
  [ "$t" = "$T" ] || fail "t=$T: the page shows t=$t"
  [ "$frame" = "$ROW" ] || fail "t=$T: the page shows frame $frame, expected $ROW"
  [ "$cw" = "$W" ] || fail "t=$T: canvas width $cw, expected $W"
  local shot="$OUTDIR/animate-t$T.png"
  rm -f "$shot"
  (cd "$WORK" && browser --screenshot="$shot" "$url" >/dev/null)
  [ -s "$shot" ] || { fail "t=$T: no screenshot: $(tail -3 "$WORK/chromium.log")"; return; }
  # the body of row ROW, from the CSV and MODEL.md section 1, in page pixels:
  # B lines are link midpoints (body colour), N lines points 22 px to the side
  # of a link and at least 14 px from every link (no body colour), H the head
  # tip, R a point of the head's earlier path at least 14 px from the body and
  # the start marker (trail colour), G the target circle's rightmost point
  awk -F, -v row="$ROW" -v L=$L -v s="$scale" -v ox="$ox" -v oy="$oy" -v left="$left" -v top="$top" \
      -v tx=0.93 -v ty=0.72 -v tr=0.04 '
    function X(x) { return left + ox + s * x }
    function Y(y) { return top + oy - s * y }
    function dseg(px, py, ax, ay, bx, by,   dx, dy, u) {
      dx = bx - ax; dy = by - ay; u = ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)
      if (u < 0) u = 0; if (u > 1) u = 1
      return sqrt((px - ax - u * dx) ^ 2 + (py - ay - u * dy) ^ 2)
    }
    function dbody(px, py,   i, m) {
      m = 1e9
      for (i = 1; i <= n; i++) if (dseg(px, py, bx[i - 1], by[i - 1], bx[i], by[i]) < m) m = dseg(px, py, bx[i - 1], by[i - 1], bx[i], by[i])
      return m
    }
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    NR == 2 { sx = X($c["x"]); sy = Y($c["y"]) }
    NR - 2 < row { hx[NR - 2] = X($c["x"]); hy[NR - 2] = Y($c["y"]) }
    NR - 2 == row {
      nj = 0; while (("q" (nj + 1)) in c) nj++
      n = nj + 1; phi = $c["phi"]; x = $c["x"]; y = $c["y"]
      bx[0] = X(x); by[0] = Y(y)
      for (i = 1; i <= n; i++) {
        x -= L * cos(phi); y -= L * sin(phi); bx[i] = X(x); by[i] = Y(y)
        if (i <= nj) phi += $c["q" i]
      }
    }
    END {
      printf "H %.2f %.2f\n", bx[0], by[0]
      for (i = 1; i <= n; i++) {
        mx = (bx[i - 1] + bx[i]) / 2; my = (by[i - 1] + by[i]) / 2
        printf "B %.2f %.2f\n", mx, my
        dx = bx[i] - bx[i - 1]; dy = by[i] - by[i - 1]; len = sqrt(dx * dx + dy * dy)
        for (k = -1; k <= 1; k += 2) {
          qx = mx + k * 22 * dy / len; qy = my - k * 22 * dx / len
          if (dbody(qx, qy) >= 14) printf "N %.2f %.2f\n", qx, qy
        }
      }
      for (r = row - 1; r >= 0; r--)
        if (dbody(hx[r], hy[r]) >= 14 && sqrt((hx[r] - sx) ^ 2 + (hy[r] - sy) ^ 2) >= 14) {
          printf "R %.2f %.2f\n", hx[r], hy[r]; break
        }
      printf "G %.2f %.2f\n", X(tx + tr), Y(ty)
    }' "$CSV" >"$WORK/points"
  colour() { grep -o '<pre id="probe">[^<]*' "$WORK/dom" | grep -o "\"$1\":\"#[0-9a-f]*\"" | cut -d'#' -f2 | tr -d '"'; }
  hits() { # hits KIND COLOUR TOL RADIUS: how many KIND points have the colour near them
    awk -v k="$1" '$1 == k { print $2, $3 }' "$WORK/points" | "$PROBE" "$shot" "$2" "$3" "$4" \
      | awk '{ n += $3 } END { print n + 0 }'
  }
  local nb nn nh
  nb=$(grep -c '^B' "$WORK/points"); nn=$(grep -c '^N' "$WORK/points")
  [ "$nb" = 9 ] || fail "t=$T: expected 9 links, computed $nb"
  [ "$nn" -ge 6 ] || fail "t=$T: only $nn points clear of the body to check"
  local body head trail target
  body=$(colour body); head=$(colour head); trail=$(colour trail); target=$(colour target)
  [ "$(hits B "$body" 24 1)" = "$nb" ] \
    || fail "t=$T: body colour #$body at $(hits B "$body" 24 1) of $nb link midpoints: $(awk '$1 == "B" { print $2, $3 }' "$WORK/points" | "$PROBE" "$shot" "$body" 24 1 | tr '\n' ';')"
  [ "$(hits N "$body" 60 2)" = 0 ] \
    || fail "t=$T: body colour at $(hits N "$body" 60 2) of $nn points clear of the body"
  [ "$(hits H "$head" 30 2)" = 1 ] || fail "t=$T: no head colour #$head at the head tip"
  if grep -q '^R' "$WORK/points"; then
    [ "$(hits R "$trail" 40 2)" = 1 ] || fail "t=$T: no trail colour #$trail on the earlier head path"
  else
    fail "t=$T: no point of the earlier head path clear of the body to check"
  fi
  [ "$(hits G "$target" 40 2)" = 1 ] || fail "t=$T: no target colour #$target on the target circle"
}

check_at 1.5 150
check_at 2.8 280

# it plays: with play=1 the shown time moves on
CHECKS=$((CHECKS + 1))
# (how far it gets in the virtual time budget depends on how often the browser
# runs animation frames, which it does on real time: 10 to 26 frames on a quiet
# machine, and on a loaded one as few as one, which leaves t at 0. So a run
# that shows no advance is tried again, three runs at most: a page that does
# not play shows none in any of them)
for try in 1 2 3; do
  browser --virtual-time-budget=5000 --dump-dom "file://$HTML?play=1&speed=2&w=$W&h=$H" >"$WORK/dom"
  t=$(probe_field t); playing=$(probe_field playing)
  awk -v t="$t" 'BEGIN { exit !(t > 0.001) }' && break
  echo "note: ?play=1 run $try: time did not advance (t = $t, frame $(probe_field frame))"
done
[ "$playing" = true ] || fail "?play=1: the page is not playing ($playing)"
awk -v t="$t" 'BEGIN { exit !(t > 0.001) }' || fail "?play=1: time did not advance (t = $t)"
echo "screenshots in $OUTDIR"
finish
