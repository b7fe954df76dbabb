#!/usr/bin/env bash
# rootless plot and animate under hostile input (issue 12): no string from the
# user or a file runs anything through gnuplot (a property test over random
# titles, labels and file names, run through the real gnuplot), signals end
# gnuplot and leave nothing behind, a full or too small disk is never a
# success, and inputs are read with a size cap. Skipped (exit 77) without
# gnuplot.
. "$(dirname "$0")/lib.sh"

if ! command -v gnuplot >/dev/null; then
  echo "SKIP: no gnuplot on PATH (apt-get install gnuplot-nox)"
  exit 77
fi
P="$SRC/problems/paper-8r.yaml"
A="$WORK/a.csv"
run 0 -- simulate "$P" --set simulation.duration=0.5 --set simulation.output_step=0.05 --quiet --out "$A"
MARK="$WORK/mark"
mkdir "$MARK"
is_svg() { [ -s "$1" ] && grep -q '</svg>' "$1"; }
# an address-space limit, so a reader that is not bounded fails instead of
# eating the machine; not under AddressSanitizer, whose shadow memory needs more
VLIMIT=4000000
grep -q AddressSanitizer "$ROOTLESS" && VLIMIT=unlimited
marked() { [ -n "$(ls -A "$MARK")" ]; }
# a process that runs (a zombie is dead: in a container nothing may reap it)
alive() { [ -e "/proc/$1" ] && ! grep -q '^State:.*Z' "/proc/$1/status" 2>/dev/null; }
# still alive 5 s on (a loaded machine may take a moment to deliver and reap)
lingers() { for _ in $(seq 100); do alive "$1" || return 1; sleep 0.05; done; }

# --- 12.1: every piece of gnuplot syntax that could reach a shell or a new
# command, alone and at random in titles, labels and input file names ---
pieces=(
  "\`touch $MARK/bq\`" "\"\`touch $MARK/dq\`\"" "'\`touch $MARK/sq\`'" "@m" "m = \"\`touch $MARK/mac\`\""
  "system(\"touch $MARK/sys\")" "'.system('touch $MARK/sys2').'" "\"; system(\"touch $MARK/semi\")"
  $'\n'"!touch $MARK/bang"$'\n' $'\n'"system('touch $MARK/nl')"$'\n' "'"$'\n'"print system('touch $MARK/q')"
  "| touch $MARK/pipe" "set output '|touch $MARK/out'" "load '$MARK/x.gp'" "\\" "\\'" "''" '"' ';'
  $'\r' $'\t' "\$(touch $MARK/dollar)" "EOD" "\\n" "\\\`" "é θ_1" $'\xff\xfe' "{/Symbol a}" "^_&<>"
)
RANDOM=12
word() { # a random string of 1..5 pieces and letters
  local s="" k n=$((1 + RANDOM % 5))
  for ((k = 0; k < n; k++)); do s+="${pieces[RANDOM % ${#pieces[@]}]}x"; done
  printf '%s' "$s"
}
kinds=(nominal joints path torques)
# a file name cannot hold '/': its commands touch names in the working
# directory, so the loop runs in $MARK, where they would be seen
cd "$MARK" || exit 1
for i in $(seq 0 39); do
  title=$(word); label=$(word); name=$(word | tr -d '/\0')
  [ $i -lt ${#pieces[@]} ] && title=${pieces[$i]} && label=${pieces[$i]}
  cp "$A" "$WORK/$name.csv" || { fail "cannot make an input named '$name.csv'"; continue; }
  kind=${kinds[i % 4]}
  extra=(); [ "$kind" = path ] && extra=(--length 0.1)
  # the file name's stem as the default label, and the title and --label given
  run 0 -- plot "$WORK/$name.csv" --kind "$kind" "${extra[@]}" --out "$WORK/h$i.svg"
  run 0 -- plot "$WORK/$name.csv" "$A" --kind "$kind" "${extra[@]}" --title "$title" --label "$label" \
    --script "$WORK/h$i.gp" --out "$WORK/h$i.png"
  is_svg "$WORK/h$i.svg" || fail "case $i: not a whole SVG"
  if marked; then fail "case $i: gnuplot ran a command: $(ls "$MARK") (title '$title', label '$label', file '$name')"; rm -f "$MARK"/*; fi
  # the script kept by --script is as inert when run by hand
  gnuplot "$WORK/h$i.gp" >/dev/null 2>&1
  if marked; then fail "case $i: the --script file ran a command: $(ls "$MARK")"; rm -f "$MARK"/*; fi
  rm -f "$WORK/$name.csv"
done
cd "$WORK" || exit 1
# a title is drawn as typed (quotes, backquotes and all)
run 0 -- plot "$A" --title "it's a \`b\` \"c\" @d" --out "$WORK/t.svg"
grep -q "it&#39;s a \`b\` &quot;c&quot; @d\|it's a \`b\` \"c\" @d" "$WORK/t.svg" || fail "the title is not drawn as typed"

# --- 12.8: a signal while gnuplot runs ends it, removes the temporary, exits 130 ---
cat >"$WORK/gp-slow" <<EOF
#!/bin/sh
echo \$\$ >"$WORK/gp.pid"
exec sleep 30
EOF
chmod +x "$WORK/gp-slow"
for sig in TERM INT HUP; do
  rm -f "$WORK/gp.pid"
  ROOTLESS_GNUPLOT="$WORK/gp-slow" "$ROOTLESS" plot "$A" --out "$WORK/sig.svg" 2>"$WORK/err" &
  pid=$!
  for _ in $(seq 100); do [ -s "$WORK/gp.pid" ] && break; sleep 0.05; done
  kill -$sig $pid
  wait $pid; code=$?
  CHECKS=$((CHECKS + 1))
  [ $code = 130 ] || fail "SIG$sig during gnuplot: exit $code, expected 130 ($(cat "$WORK/err"))"
  gp=$(cat "$WORK/gp.pid")
  lingers "$gp" && { fail "SIG$sig: gnuplot ($gp) still runs"; kill "$gp"; }
  LAST="SIG$sig"; no_file "$WORK/sig.svg"
done
# a rootless killed outright takes its gnuplot with it
rm -f "$WORK/gp.pid"
ROOTLESS_GNUPLOT="$WORK/gp-slow" "$ROOTLESS" plot "$A" --out "$WORK/sig.svg" 2>/dev/null &
pid=$!
for _ in $(seq 100); do [ -s "$WORK/gp.pid" ] && break; sleep 0.05; done
kill -KILL $pid; wait $pid 2>/dev/null
gp=$(cat "$WORK/gp.pid")
CHECKS=$((CHECKS + 1))
lingers "$gp" && { fail "SIGKILL of rootless: gnuplot ($gp) orphaned"; kill "$gp"; }
rm -f "$WORK"/sig.svg.tmp.*

# --- 12.11: a full device or a file size limit is never a success, and names why ---
ln -s /dev/full "$WORK/full.svg"; ln -s /dev/full "$WORK/full.png"
for ext in svg png; do
  run 2 -- plot "$A" --out "$WORK/full.$ext"; stderr_has "No space left on device"
done
ln -s /dev/full "$WORK/full.html"
run 2 -- animate "$A" --length 0.1 --out "$WORK/full.html"; stderr_has "No space left on device"
for ext in svg png pdf; do
  (trap '' XFSZ; ulimit -f 4; "$ROOTLESS" plot "$A" --kind path --length 0.1 --out "$WORK/lim.$ext" \
    >"$WORK/out" 2>"$WORK/err"); code=$?
  CHECKS=$((CHECKS + 1)); LAST="plot --out lim.$ext under ulimit -f 4"
  [ $code = 2 ] || fail "$LAST: exit $code, expected 2 ($(cat "$WORK/err"))"
  stderr_has "too large|No space"; no_file "$WORK/lim.$ext"
done

# --- 12.6: inputs are read with a size cap, a clear message, no memory eaten,
# and a signal heard while waiting on a FIFO ---
head -c 3000000 /dev/zero | tr '\0' 7 >"$WORK/long.csv"
for cmd in plot animate; do
  for input in /dev/zero "$WORK/long.csv"; do
    (ulimit -v $VLIMIT; "$ROOTLESS" $cmd "$input" --length 0.1 --out "$WORK/z.svg" >"$WORK/out" 2>"$WORK/err"); code=$?
    CHECKS=$((CHECKS + 1)); LAST="$cmd $input"
    [ $code = 2 ] || fail "$LAST: exit $code, expected 2 ($(head -c 300 "$WORK/err"))"
    stderr_has "$input:1: (a NUL byte: a binary file|a line longer than 1 MiB)"; no_file "$WORK/z.svg"
  done
  # plan results (--plan, --kind schedule, convergence) share the 64 MiB cap
  kind=(); [ $cmd = plot ] && kind=(--kind path)
  (ulimit -v $VLIMIT; "$ROOTLESS" $cmd "$A" "${kind[@]}" --length 0.1 --plan /dev/zero --out "$WORK/z.svg" >"$WORK/out" 2>"$WORK/err"); code=$?
  CHECKS=$((CHECKS + 1)); LAST="$cmd --plan /dev/zero"
  [ $code = 2 ] || fail "$LAST: exit $code, expected 2 ($(head -c 300 "$WORK/err"))"
  stderr_has "/dev/zero: .*64 MiB"; no_file "$WORK/z.svg"
  mkfifo "$WORK/fifo"
  "$ROOTLESS" $cmd "$WORK/fifo" --length 0.1 --out "$WORK/z.svg" 2>"$WORK/err" &
  pid=$!
  # once it waits in the FIFO's open (a loaded machine may take a while to get there)
  for _ in $(seq 100); do grep -q wait_for_partner "/proc/$pid/wchan" 2>/dev/null && break; sleep 0.05; done
  kill -INT $pid; wait $pid; code=$?
  CHECKS=$((CHECKS + 1))
  [ $code = 130 ] || fail "$cmd FIFO, SIGINT: exit $code, expected 130 ($(cat "$WORK/err"))"
  rm -f "$WORK/fifo"
done
for kind in schedule convergence; do
  (ulimit -v $VLIMIT; "$ROOTLESS" plot /dev/zero --kind $kind --out "$WORK/z.svg" >"$WORK/out" 2>"$WORK/err"); code=$?
  CHECKS=$((CHECKS + 1)); LAST="plot /dev/zero --kind $kind"
  [ $code = 2 ] || fail "$LAST: exit $code, expected 2 ($(head -c 300 "$WORK/err"))"
  stderr_has "/dev/zero: .*64 MiB"; no_file "$WORK/z.svg"
done
finish
