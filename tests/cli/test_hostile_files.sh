#!/usr/bin/env bash
# Hostile and careless files, through the real binary: an output that is an
# input or another output (by name, symbolic link, hard link), the mode of a
# replaced file, signals (SIGHUP, a second SIGINT, kill -9, a FIFO), stale
# temporaries, a closed standard output, write failures that name their
# cause, read-only and tampered library databases, and the build lock
# through links.
. "$(dirname "$0")/lib.sh"
SQL=${ROOTLESS_SQL_EXEC:?ROOTLESS_SQL_EXEC must name tests/tools/sql_exec}
MOTION="$SRC/problems/library/motion.yaml"
F="$SRC/problems/forward.yaml"
cd "$WORK" || exit 1

problem p.yaml <<'Y'
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 2.0}
initial: {head: [0, 0, 0]}
simulation: {duration: 0.1}
Y
cp p.yaml pristine.yaml
ln -s p.yaml sym.yaml
ln p.yaml hard.yaml
intact() { cmp -s p.yaml pristine.yaml || fail "$LAST: the input p.yaml was changed"; }
# a long run to interrupt (1000 s of simulated time, many seconds of work),
# run in the background as `long ... &` (exec: $! is rootless itself)
long() { exec "$ROOTLESS" simulate p.yaml --quiet --set simulation.duration=1000 "$@"; }
no_tmp() { if ls "$1".tmp.* >/dev/null 2>&1; then fail "$LAST: a temporary outlived it: $(ls "$1".tmp.*)"; fi; }

# --- an output that is an input, or another output: refused, nothing touched ---
for out in p.yaml sym.yaml hard.yaml ./p.yaml "$WORK/p.yaml"; do
  run 2 -- simulate p.yaml --quiet --out "$out"; stderr_has "--out .* is the same file as the input"; intact
done
run 2 -- simulate sym.yaml --quiet --out hard.yaml; stderr_has "is the same file as"; intact
# two outputs of plan, neither there yet (also through a dangling link); an input as an output
run 2 -- plan p.yaml --quiet --out X.json --trajectory X.json; stderr_has "--trajectory X.json is the same file as --out X.json"
no_file X.json
ln -s later.json dangling.json
run 2 -- plan p.yaml --quiet --out later.json --animate dangling.json; stderr_has "same file as --out later.json"
no_file later.json
run 2 -- plan p.yaml --quiet --trajectory hard.yaml; stderr_has "--trajectory hard.yaml is the same file as the input p.yaml"; intact
echo '{}' >w.json
cp w.json w0.json
run 2 -- plan p.yaml --quiet --warm-start w.json --out w.json; stderr_has "--out w.json is the same file as --warm-start w.json"
cmp -s w.json w0.json || fail "plan --warm-start X --out X changed X"
# a trajectory as plot's script or output, and as animate's output
run 0 -- simulate p.yaml --quiet --out a.csv
cp a.csv a0.csv
ln a.csv a-hard.csv
run 2 -- plot a.csv --script a.csv --out g.svg; stderr_has "--script a.csv is the same file as the input a.csv"
run 2 -- plot a.csv --out a-hard.csv; stderr_has "--out a-hard.csv is the same file as the input a.csv"
run 2 -- plot a.csv --out g.svg --script g.svg; stderr_has "--script g.svg is the same file as --out g.svg"
run 2 -- animate a.csv --out a.csv; stderr_has "--out a.csv is the same file as the input a.csv"
run 2 -- animate a.csv --out h.html --problem h.html; stderr_has "same file"
cmp -s a.csv a0.csv || fail "plot/animate overwrote their input"
# bench: a problem that is bench.csv of --out (a hard link)
mkdir -p bdir
ln p.yaml bdir/bench.csv
run 2 -- bench p.yaml --out bdir --quiet; stderr_has "--out bdir/bench.csv is the same file as the input p.yaml"; intact
# devices are not files: two outputs on /dev/null are fine
run 0 -- simulate p.yaml --quiet --out /dev/null

# --- a replaced output keeps its mode; a new one gets the umask's ---
run 0 -- simulate p.yaml --quiet --out m.csv
chmod 600 m.csv
run 0 -- simulate p.yaml --quiet --out m.csv
[ "$(stat -c %a m.csv)" = 600 ] || fail "a replaced 0600 output became $(stat -c %a m.csv)"
chmod 640 m.csv
ln -sf m.csv m-link.csv
run 0 -- simulate p.yaml --quiet --out m-link.csv
[ "$(stat -c %a m.csv)" = 640 ] || fail "a 0640 output replaced through a link became $(stat -c %a m.csv)"
[ -L m-link.csv ] || fail "the link to the output was replaced"
(umask 027 && "$ROOTLESS" simulate p.yaml --quiet --out new.csv)
[ "$(stat -c %a new.csv)" = 640 ] || fail "a new output under umask 027 is $(stat -c %a new.csv), not 640"

# --- signals: SIGHUP as SIGINT; a second signal; kill -9; nothing left behind ---
for sig in HUP INT TERM; do
  long --out sig.csv & pid=$!
  sleep 1; kill -$sig $pid; wait $pid; code=$?
  CHECKS=$((CHECKS + 1)); LAST="simulate, SIG$sig"
  [ "$code" = 130 ] || fail "SIG$sig: exit $code, expected 130"
  no_file sig.csv
done
long --out twice.csv & pid=$!
sleep 1; kill -INT $pid; kill -INT $pid; wait $pid; code=$?
CHECKS=$((CHECKS + 1)); LAST="simulate, two SIGINTs"
[ "$code" = 130 ] || fail "two SIGINTs: exit $code, expected 130"
no_file twice.csv
long --out killed.csv & pid=$!
sleep 1; kill -9 $pid; wait $pid 2>/dev/null
LAST="simulate, kill -9"; no_tmp killed.csv
# Ctrl-C while opening a FIFO (no reader for an output, no writer for an input)
mkfifo fifo.csv fifo.yaml
"$ROOTLESS" simulate p.yaml --quiet --out fifo.csv 2>fifo.err & pid=$!
sleep 0.5; kill -INT $pid; wait $pid; code=$?
CHECKS=$((CHECKS + 1))
[ "$code" = 130 ] || fail "SIGINT while opening an output FIFO: exit $code, expected 130: $(cat fifo.err)"
"$ROOTLESS" simulate fifo.yaml --quiet 2>fifo.err & pid=$!
sleep 0.5; kill -INT $pid; wait $pid; code=$?
CHECKS=$((CHECKS + 1))
[ "$code" = 130 ] || fail "SIGINT while opening an input FIFO: exit $code, expected 130: $(cat fifo.err)"

# --- stale temporaries of our naming are swept; nothing else is ---
touch -d '-2 min' s.csv.tmp.abc123 s.csv.tmp.Zz9Zz9 s.csv.tmp.abcd s.csv.tmp.held12 s.csv.tmpXabc123 other.tmp.abc123
touch s.csv.tmp.fresh1
exec 9<s.csv.tmp.held12
flock -x 9 # a living writer's lock
run 0 -- simulate p.yaml --quiet --out s.csv
exec 9<&-
for f in s.csv.tmp.abc123 s.csv.tmp.Zz9Zz9; do [ -e $f ] && fail "the stale $f was not swept"; done
for f in s.csv.tmp.abcd s.csv.tmp.held12 s.csv.tmpXabc123 other.tmp.abc123 s.csv.tmp.fresh1; do
  [ -e $f ] || fail "$f was removed, but it is not a stale temporary of s.csv"
done

# --- a closed standard output is an unusable one (2), never a silent 0 ---
closed() {
  CHECKS=$((CHECKS + 1)); LAST="rootless $* >&-"
  "$ROOTLESS" "$@" >&- 2>"$WORK/err"
  local got=$?
  [ "$got" = 2 ] || fail "$LAST: exit $got, expected 2"
  stderr_has "writing standard output failed: it is closed"
  grep -q "rows)" "$WORK/err" && fail "$LAST: reported rows written"
}
closed simulate p.yaml
closed simulate p.yaml --quiet
closed --version

# --- libraries: write failures, read-only places, tampered files, links ---
DB=m.db
run 0 -- library build "$MOTION" --db $DB --quiet --set library.cycles=2 --set library.grid.amplitude.count=2 \
  --set library.grid.offset.count=1 --set library.grid.offset.to=-0.2 --set library.grid.phase_lag.step=4
closed library info --db $DB
closed library query --db $DB --motion 0.01,0,0
closed library export --db $DB --csv -
run 2 -- library export --db $DB --csv $DB; stderr_has "--csv m.db is the same file as --db m.db"
ln -s $DB m-sym.db
run 2 -- library export --db m-sym.db --spec $DB; stderr_has "same file"
run 0 -- library info --db $DB
if [ -c /dev/full ]; then
  run 2 -- library export --db $DB --csv /dev/full; stderr_has "/dev/full.*No space left on device"
  run 2 -- library export --db $DB --spec /dev/full; stderr_has "/dev/full.*No space left on device"
  run 2 -- plan "$F" --quiet --out r.json --animate /dev/full; stderr_has "--animate: writing '/dev/full' failed: No space left"
  rm -f r.json
fi
run 2 -- library info --db "$WORK"; stderr_has "is a directory"
run 2 -- library query --db "$WORK" --motion 0,0,0; stderr_has "is a directory"
# a library in a read-only directory reads (its WAL files cannot be made there)
mkdir ro && cp $DB ro/ && chmod 555 ro && chmod 644 ro/$DB
chmod 755 "$WORK"
as_reader=()
if [ "$(id -u)" = 0 ]; then as_reader=(setpriv --reuid=65534 --regid=65534 --clear-groups); fi
if [ ${#as_reader[@]} != 0 ] && ! { command -v setpriv >/dev/null && "${as_reader[@]}" test -x "$ROOTLESS" -a -r ro/$DB; }; then
  echo "note: no unprivileged user can run $ROOTLESS here; the read-only directory case is skipped"
else
  for sub in "info --db ro/$DB" "query --db ro/$DB --motion 0.01,0,0" "export --db ro/$DB --csv -"; do
    CHECKS=$((CHECKS + 1)); LAST="library $sub (read-only directory)"
    # shellcheck disable=SC2086
    "${as_reader[@]}" "$ROOTLESS" library $sub >"$WORK/out" 2>"$WORK/err"
    got=$?
    [ "$got" = 0 ] || fail "$LAST: exit $got: $(cat "$WORK/err")"
  done
  ls ro | grep -q -- '-wal\|-shm' && fail "reading a read-only library left WAL files"
fi
# non-finite queries and distances that overflow
run 2 -- library query --db $DB --motion inf,0,0
run 2 -- library query --db $DB --motion 1e308,1e308,1e308 --heading-scale 1e300; stderr_has "overflows"
run 0 -- library query --db $DB --motion 1e308,1e308,1e308
grep -q "inf" "$WORK/out" && fail "a query answered an infinite distance"
# tampered copies: each refused by info, query and export with a message
tamper() {
  local what=$1 sql=$2 pat=$3
  cp $DB t.db && rm -f t.db-wal t.db-shm
  "$SQL" t.db "$sql" || { fail "cannot tamper ($what)"; return; }
  run 2 -- library info --db t.db; stderr_has "$pat"
  run 2 -- library query --db t.db --motion 0.01,0,0 --k 100; stderr_has "$pat"
  run 2 -- library export --db t.db --csv t.csv; stderr_has "$pat"; no_file t.csv
}
tamper user_version "PRAGMA user_version = 7" "schema version 7"
tamper application_id "PRAGMA application_id = 0" "application_id"
tamper "an index off the grid" "UPDATE motion SET idx = 99999 WHERE idx = 0" "outside the grid"
tamper "text in a number" "UPDATE motion SET forward = 'abc' WHERE idx = 1" "entry 1 is malformed: column forward"
tamper "text in another" "UPDATE motion SET turn = 'abc' WHERE idx = 1" "entry 1 is malformed: column turn holds text"
tamper "a real index" "UPDATE motion SET i_amplitude = 0.5 WHERE idx = 1" "column i_amplitude holds a real"
tamper "a gait off the grid" "UPDATE motion SET amplitude = 9 WHERE idx = 1" "not the grid's"
# the build lock holds through a symbolic and a hard link
LK=lock.db
"$ROOTLESS" library build "$MOTION" --db $LK --quiet --set library.cycles=6 2>lock.err & pid=$!
for _ in $(seq 100); do [ -s $LK ] && break; sleep 0.05; done
sleep 0.5
ln -s $LK lock-sym.db
ln $LK lock-hard.db
run 2 -- library build "$MOTION" --db lock-sym.db --quiet --set library.cycles=6; stderr_has "another build \(pid $pid\)"
run 2 -- library build "$MOTION" --db lock-hard.db --quiet --set library.cycles=6; stderr_has "another build \(pid $pid\)"
run 2 -- library build "$MOTION" --db "$WORK/./$LK" --quiet --set library.cycles=6; stderr_has "another build"
kill -INT $pid; wait $pid
# a spec that is the database
run 2 -- library build hard.yaml --db p.yaml; stderr_has "--db p.yaml is the same file as the input hard.yaml"; intact

finish
