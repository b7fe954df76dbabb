#!/usr/bin/env bash
# rootless library through the real binary: a small grid end to end, the
# same entries from 1 and 2 jobs (threads and processes) and from mpirun;
# kill -9 and SIGINT during a build, then a resume that loses and duplicates
# nothing; a database of another robot or spec refused; queries checked
# against a brute-force scan of the exported CSV; plan --library.
. "$(dirname "$0")/lib.sh"

MOTION="$SRC/problems/library/motion.yaml"
TARGETS="$SRC/problems/library/targets.yaml"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 # mpirun as root (CI)
# mpirun for the MPI checks. In a sanitizer build LeakSanitizer would report
# OpenMPI's own allocations (from components it unloads at MPI_Finalize, so
# no suppression can name them); leaks of ours are checked by the other runs.
MPIRUN=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" mpirun --oversubscribe -x ASAN_OPTIONS)

# stored N: the entries a library holds, from `library info`
stored() { "$ROOTLESS" library info --db "$1" 2>/dev/null | awk '/^stored/ { print $2 }'; }
# the CSV without the columns that vary from run to run (wall_time, message)
results() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_time" || $i == "message") skip[i] = 1 }
  { line = ""; for (i = 1; i <= NF; i++) if (!skip[i]) line = line $i ","; print line }' "$1"; }
# check_unique CSV N: exactly the grid indices 0..N-1, each once
check_unique() {
  local n dup
  n=$(tail -n +2 "$1" | cut -d, -f1 | sort -n | uniq | wc -l)
  dup=$(tail -n +2 "$1" | cut -d, -f1 | sort -n | uniq -d | head -3)
  [ -z "$dup" ] || fail "$1: duplicated entries: $dup"
  [ "$n" = "$2" ] || fail "$1: $n distinct entries, expected $2"
  [ "$(tail -n +2 "$1" | cut -d, -f1 | sort -n | head -1)" = 0 ] || fail "$1: entry 0 missing"
  [ "$(tail -n +2 "$1" | cut -d, -f1 | sort -n | tail -1)" = $(($2 - 1)) ] || fail "$1: last entry missing"
}

# --- usage and bad input ---
run 0 -- library --help; stdout_has "library build"
run 0 -- library build --help; stdout_has "usage: rootless library build"
# export needs --csv or --spec (or both), and its usage says so
run 0 -- library export --help; stdout_has "usage: rootless library export --db FILE.db \(--csv FILE.csv \| --spec FILE.yaml \| both\)"
stdout_has "At least one of --csv and --spec is required"
run 0 -- library --help; stdout_has "library export --db FILE.db \(--csv FILE.csv \| --spec FILE.yaml \| both\)"
run 2 -- library export --db "$WORK/none.db"; stderr_has "give --csv FILE.csv and/or --spec FILE.yaml"
run 2 -- library; stderr_has "usage"
run 2 -- library frobnicate; stderr_has "unknown subcommand"
run 2 -- library build "$MOTION"; stderr_has "--db FILE.db is required"
run 2 -- library build "$SRC/problems/forward.yaml" --db "$WORK/x.db"; stderr_has "not a library spec"
no_file "$WORK/x.db"
run 2 -- library build "$MOTION" --db "$WORK/x.db" --jobs -1; stderr_has "--jobs"
run 2 -- library build "$MOTION" --db "$WORK/x.db" --set library.grid.amplitude.step=0.1
stderr_has "library.grid.amplitude.count: give count or step, not both"
run 2 -- library build "$TARGETS" --db "$WORK/x.db" --workers threads; stderr_has "thread-safe"
run 2 -- library query --db "$WORK/none.db" --motion 0,0,0; stderr_has "cannot open"
run 2 -- library query --db "$WORK/none.db" --motion 0,0; stderr_has "three finite numbers"
run 2 -- library query --db "$WORK/none.db"; stderr_has "exactly one of"
echo "not a database at all, but long enough to look like a file with a header" >"$WORK/junk.db"
run 2 -- library info --db "$WORK/junk.db"; stderr_has "not a database"
run 2 -- library build "$MOTION" --db "$WORK/junk.db"; stderr_has "not a database"

# --- a small grid end to end: 12 gaits ---
SMALL=(--set library.grid.amplitude.count=2 --set library.grid.frequency.count=2 --set library.grid.offset.count=1
       --set library.grid.offset.from=0.1 --set library.grid.offset.to=0.1 --set library.grid.phase_lag.step=2)
DB1="$WORK/small1.db"
run 0 -- library build "$MOTION" --db "$DB1" "${SMALL[@]}"
stderr_has "12 of 12 entries stored"; stderr_has "entries/s"
[ "$(stored "$DB1")" = 12 ] || fail "small grid: $(stored "$DB1") stored, expected 12"
[ -e "$DB1.lock" ] && fail "the lock file outlived the build"
run 0 -- library build "$MOTION" --db "$DB1" "${SMALL[@]}"; stderr_has "12 stored, 0 to compute"
run 0 -- library export --db "$DB1" --csv "$WORK/small1.csv" --spec "$WORK/small1.yaml"
[ "$(wc -l <"$WORK/small1.csv")" = 13 ] || fail "export: $(wc -l <"$WORK/small1.csv") lines, expected 13"
head -1 "$WORK/small1.csv" | grep -q '^idx,i_amplitude,.*,forward,lateral,turn,speed,.*,cot,spread,transient,settled,wall_time,message$' \
  || fail "export header: $(head -1 "$WORK/small1.csv")"
grep -q ',ok,' "$WORK/small1.csv" || fail "no ok entry in the export"
check_unique "$WORK/small1.csv" 12
# the exported spec builds the same library (it is the spec the database holds)
run 0 -- library build "$WORK/small1.yaml" --db "$DB1"; stderr_has "12 stored, 0 to compute"
run 0 -- library info --db "$DB1"; stdout_has "kind +motion"; stdout_has "grid +12 entries"
stdout_has "spec_hash +[0-9a-f]{16}"

# --sync normal: the same entries
run 2 -- library build "$MOTION" --db "$WORK/x.db" --sync sometimes; stderr_has "--sync: expected full or normal"
run 0 -- library build "$MOTION" --db "$WORK/normal.db" "${SMALL[@]}" --sync normal; stderr_has "sync normal"
run 0 -- library export --db "$WORK/normal.db" --csv "$WORK/normal.csv"
cmp -s <(results "$WORK/small1.csv") <(results "$WORK/normal.csv") || fail "--sync normal: other results"

# --limit: a build in parts
run 0 -- library build "$MOTION" --db "$WORK/part.db" "${SMALL[@]}" --limit 5; stderr_has "5 of 12 entries stored"
run 0 -- library build "$MOTION" --db "$WORK/part.db" "${SMALL[@]}" --limit 5 --jobs 2; stderr_has "10 of 12"
run 0 -- library build "$MOTION" --db "$WORK/part.db" "${SMALL[@]}"; stderr_has "10 stored, 2 to compute"
run 0 -- library export --db "$WORK/part.db" --csv "$WORK/part.csv"
cmp -s <(results "$WORK/small1.csv") <(results "$WORK/part.csv") || fail "a build in parts: other results"

# the same entries from 2 threads, 2 processes, and 2 MPI ranks
for w in threads processes; do
  run 0 -- library build "$MOTION" --db "$WORK/small-$w.db" "${SMALL[@]}" --jobs 2 --workers "$w"
  stderr_has "with 2 $w"
  run 0 -- library export --db "$WORK/small-$w.db" --csv "$WORK/small-$w.csv"
  cmp -s <(results "$WORK/small1.csv") <(results "$WORK/small-$w.csv") || fail "--jobs 2 --workers $w: other results than --jobs 1"
done
if "$ROOTLESS" library build --help | grep -q "(available in this build)" && command -v mpirun >/dev/null; then
  CHECKS=$((CHECKS + 1))
  if ! "${MPIRUN[@]}" -np 2 "$ROOTLESS" library build "$MOTION" --db "$WORK/small-mpi.db" "${SMALL[@]}" \
      >"$WORK/out" 2>"$WORK/err"; then
    fail "mpirun -np 2: $(head -c 600 "$WORK/err")"
  fi
  grep -q "and 1 MPI rank" "$WORK/err" || fail "mpirun -np 2: no second rank: $(head -c 400 "$WORK/err")"
  run 0 -- library export --db "$WORK/small-mpi.db" --csv "$WORK/small-mpi.csv"
  cmp -s <(results "$WORK/small1.csv") <(results "$WORK/small-mpi.csv") || fail "mpirun -np 2: other results than --jobs 1"
else
  echo "note: no MPI in this build (or no mpirun): the MPI checks are skipped"
fi

# --- a database of another robot or spec is refused; a renamed spec is the same ---
run 2 -- library build "$MOTION" --db "$DB1" "${SMALL[@]}" --set robot.links=5
stderr_has "another robot"; stderr_has "robot.links: 9 in .*small1.db, 5 in"
run 2 -- library build "$MOTION" --db "$DB1" "${SMALL[@]}" --set friction.cn=2
stderr_has "another robot"; stderr_has "friction.cn"
run 2 -- library build "$MOTION" --db "$DB1" "${SMALL[@]}" --set library.cycles=4
stderr_has "another spec"; stderr_has "library.cycles: 3 in .*small1.db, 4 in"
run 2 -- library build "$TARGETS" --db "$DB1"; stderr_has "another"
run 0 -- library build "$MOTION" --db "$DB1" "${SMALL[@]}" --set name=renamed --set description=other
[ "$(stored "$DB1")" = 12 ] || fail "a refused build changed the database"

# --- kill -9 in the middle of a build, then resume: nothing lost, nothing twice ---
FULL=135
run 0 -- library build "$MOTION" --db "$WORK/clean.db" --jobs 2 --quiet
run 0 -- library export --db "$WORK/clean.db" --csv "$WORK/clean.csv"
check_unique "$WORK/clean.csv" $FULL
for w in threads processes; do
  DBK="$WORK/kill-$w.db"
  "$ROOTLESS" library build "$MOTION" --db "$DBK" --jobs 2 --workers $w --quiet --set library.cycles=3 &
  pid=$!
  for _ in $(seq 200); do n=$(stored "$DBK"); [ "${n:-0}" -ge 20 ] && break; sleep 0.05; done
  kill -9 $pid; wait $pid 2>/dev/null
  n=$(stored "$DBK")
  CHECKS=$((CHECKS + 1))
  if [ "${n:-0}" -lt 20 ] || [ "$n" -ge $FULL ]; then fail "kill -9 ($w): $n entries stored at the kill, wanted some but not all"; fi
  sleep 0.3
  pgrep -f "library build $MOTION --db $DBK" >/dev/null && fail "kill -9 ($w): a worker outlived its build"
  run 0 -- library build "$MOTION" --db "$DBK" --jobs 2 --workers $w; stderr_has "$n stored, $((FULL - n)) to compute"
  run 0 -- library export --db "$DBK" --csv "$WORK/kill-$w.csv"
  check_unique "$WORK/kill-$w.csv" $FULL
  cmp -s <(results "$WORK/clean.csv") <(results "$WORK/kill-$w.csv") || fail "kill -9 ($w) and resume: other results than a clean build"
done

# --- SIGINT: exit 130, the entries so far kept; a concurrent build is refused ---
DBI="$WORK/int.db"
"$ROOTLESS" library build "$MOTION" --db "$DBI" --set library.cycles=6 >"$WORK/int.out" 2>"$WORK/int.err" &
pid=$!
for _ in $(seq 200); do n=$(stored "$DBI"); [ "${n:-0}" -ge 5 ] && break; sleep 0.05; done
run 2 -- library build "$MOTION" --db "$DBI" --set library.cycles=6; stderr_has "another build \(pid $pid\)"
kill -INT $pid; wait $pid; code=$?
CHECKS=$((CHECKS + 1))
[ "$code" = 130 ] || fail "SIGINT: exit $code, expected 130: $(cat "$WORK/int.err")"
grep -q "resume" "$WORK/int.err" || fail "SIGINT: no word on resuming: $(cat "$WORK/int.err")"
n=$(stored "$DBI")
run 0 -- library build "$MOTION" --db "$DBI" --set library.cycles=6 --jobs 2; stderr_has "$n stored"
run 0 -- library export --db "$DBI" --csv "$WORK/int.csv"; check_unique "$WORK/int.csv" $FULL

# --- MPI: a rank killed with -9 ends the job; the next run (no MPI) completes it ---
if "$ROOTLESS" library build --help | grep -q "(available in this build)" && command -v mpirun >/dev/null; then
  DBM="$WORK/mpikill.db"
  "${MPIRUN[@]}" -np 2 "$ROOTLESS" library build "$MOTION" --db "$DBM" --set library.cycles=6 --quiet \
    >"$WORK/mpi.out" 2>&1 &
  mpid=$!
  for _ in $(seq 200); do n=$(stored "$DBM"); [ "${n:-0}" -ge 10 ] && break; sleep 0.05; done
  victim=""
  for p in $(pgrep -f "library build $MOTION --db $DBM"); do
    tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1" && victim=$p
  done
  CHECKS=$((CHECKS + 1))
  if [ -z "$victim" ]; then
    fail "mpirun: no rank 1 to kill: $(head -c 400 "$WORK/mpi.out")"
  else
    kill -9 "$victim"
  fi
  wait $mpid 2>/dev/null
  n=$(stored "$DBM")
  [ "${n:-0}" -lt $FULL ] || fail "mpirun: the build finished before the kill"
  run 0 -- library build "$MOTION" --db "$DBM" --set library.cycles=6 --jobs 2; stderr_has "$n stored"
  run 0 -- library export --db "$DBM" --csv "$WORK/mpikill.csv"; check_unique "$WORK/mpikill.csv" $FULL
fi

# --- queries against a brute-force scan of the export (motion) ---
# brute N F L T RHO: the N nearest indices of clean.csv (status ok) by the motion metric
brute_motion() {
  awk -F, -v f="$2" -v l="$3" -v t="$4" -v rho="$5" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["status"] == "ok" { d = sqrt(($c["forward"] - f)^2 + ($c["lateral"] - l)^2 + (rho * ($c["turn"] - t))^2)
      printf "%.17e %d\n", d, $1 }' "$WORK/clean.csv" | sort -g -k1,1 -k2,2n | head -"$1" | awk '{ print $2 }'
}
for q in "0.01,0,0.05" "-0.02,0.003,-0.1" "0,0,0" "0.05,0.01,0.3"; do
  IFS=, read -r f l t <<<"$q"
  run 0 -- library query --db "$WORK/clean.db" --motion "$q" --k 7 --heading-scale 0.25
  got=$(tail -n +2 "$WORK/out" | awk '{ print $3 }')
  want=$(brute_motion 7 "$f" "$l" "$t" 0.25)
  [ "$got" = "$want" ] || fail "query --motion $q: $(echo $got) but a scan gives $(echo $want)"
done
run 2 -- library query --db "$WORK/clean.db" --target 0,0,0; stderr_has "motion library"

# --- a targets library: plans, a query checked by a scan, and plan --library ---
DBT="$WORK/targets.db"
TSET=(--set library.grid.x.from=0.2 --set library.grid.x.to=0.25 --set library.grid.y.step=0.05
      --set library.grid.y.count=0 --set plan.ipopt.max_iter=40)
run 0 -- library build "$TARGETS" --db "$DBT" --jobs 2 "${TSET[@]}"; stderr_has "6 of 6 entries stored"
run 0 -- library export --db "$DBT" --csv "$WORK/targets.csv"
check_unique "$WORK/targets.csv" 6
grep -q ',reached,' "$WORK/targets.csv" || fail "targets: no plan reached its target"
brute_target() { # N X Y [reached]: by the pose metric, phi free in the library
  awk -F, -v x="$2" -v y="$3" -v only="${4:-}" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    only == "" || $c["status"] == "reached" { d = sqrt(($c["x"] - x)^2 + ($c["y"] - y)^2); printf "%.17e %d\n", d, $1 }' \
    "$WORK/targets.csv" | sort -g -k1,1 -k2,2n | head -"$1" | awk '{ print $2 }'
}
for q in "0.22,0.01" "0.3,-0.2" "0.2,0.05"; do
  IFS=, read -r x y <<<"$q"
  run 0 -- library query --db "$DBT" --target "$x,$y,0.5" --k 4
  got=$(tail -n +2 "$WORK/out" | awk '{ print $3 }')
  [ "$got" = "$(brute_target 4 "$x" "$y")" ] || fail "query --target $q: $(echo $got), a scan: $(echo $(brute_target 4 "$x" "$y"))"
  run 0 -- library query --db "$DBT" --target "$x,$y,free" --k 3 --reached
  got=$(tail -n +2 "$WORK/out" | awk '{ print $3 }')
  [ "$got" = "$(brute_target 3 "$x" "$y" r)" ] || fail "query --target $q --reached: $(echo $got)"
  tail -n +2 "$WORK/out" | awk '$4 != "reached" { exit 1 }' || fail "--reached listed an unreached entry"
done
run 0 -- plan "$SRC/problems/forward.yaml" --library "$DBT" --out "$WORK/warm.json"
stderr_has "warm start from .*targets.db: nearest entry [0-9]+, target \(0.25, 0, free\)"
stderr_has "-> reached"
# a target inside the grid, between entries that reached: the gait interpolated
# over them and corrected by Gauss-Newton steps, in at most 6 simulations with
# the verification (issue 14.3); the full solve from it takes more
run 0 -- plan "$SRC/problems/forward.yaml" --library "$DBT" --target 0.23,-0.02,free --out "$WORK/inside.json"
stderr_has "interpolated over [0-9]+ reached entr"
stderr_has "-> reached"
grep -q '"status":	"Newton_Converged"' "$WORK/inside.json" || fail "inside the grid: not landed by Newton"
SIMS=$(grep -m1 '"simulations":' "$WORK/inside.json" | tr -dc '0-9.')
awk -v n="$SIMS" 'BEGIN { exit !(n >= 2 && n <= 6) }' || fail "inside the grid: $SIMS simulations, wanted at most 6"
run 0 -- plan "$SRC/problems/forward.yaml" --library "$DBT" --target 0.23,-0.02,free --set plan.newton=false \
  --out "$WORK/inside-full.json"
FULL=$(grep -m1 '"simulations":' "$WORK/inside-full.json" | tr -dc '0-9.')
awk -v n="$SIMS" -v f="$FULL" 'BEGIN { exit !(f > n) }' || fail "the full solve took $FULL simulations, Newton $SIMS"
# --warm-start RESULT.json on a nearby target lands the same way
run 0 -- plan "$SRC/problems/forward.yaml" --warm-start "$WORK/inside.json" --target 0.235,-0.015,free \
  --out "$WORK/near.json"
grep -q '"status":	"Newton_Converged"' "$WORK/near.json" || fail "--warm-start: not landed by Newton"
NEAR=$(grep -m1 '"simulations":' "$WORK/near.json" | tr -dc '0-9.')
awk -v n="$NEAR" 'BEGIN { exit !(n <= 6) }' || fail "--warm-start nearby: $NEAR simulations"
# ... and from a gait on a bound: the shipped library's entry (0.3, -0.05) has
# omega 0.506 near its lower bound 0.5, and (0.29, -0.03) needs omega on it; a
# correction step that leaves the bound must hold omega there, not clip (the
# clipped steps did not land: 52 simulations through the full solve)
run 0 -- plan "$SRC/problems/forward.yaml" --set gait.amplitude=0.8928649521090471 \
  --set gait.frequency=0.506221389613827 --set gait.phase_lag=0.6981952307720966 \
  --set gait.offset=0.30710721649307304 --target 0.3,-0.05,free --out "$WORK/on-bound.json"
run 0 -- plan "$SRC/problems/forward.yaml" --warm-start "$WORK/on-bound.json" --target 0.29,-0.03,free \
  --out "$WORK/held.json"
grep -q '"status":	"Newton_Converged"' "$WORK/held.json" || fail "warm start at omega's bound: not landed by Newton"
HELD=$(grep -m1 '"simulations":' "$WORK/held.json" | tr -dc '0-9.')
awk -v n="$HELD" 'BEGIN { exit !(n <= 6) }' || fail "warm start at omega's bound: $HELD simulations"
# the library frame: the same target seen from another start is the same entry
run 0 -- plan "$SRC/problems/forward.yaml" --library "$DBT" --set initial.head=[1,2,1.5707963267948966] \
  --set target.pose=[1,2.25,free] --out "$WORK/warm2.json"
stderr_has "warm start from .*nearest entry [0-9]+, target \(0.25, 0, free\)"
run 2 -- plan "$SRC/problems/forward.yaml" --library "$DBT" --set robot.links=8; stderr_has "another robot"
# a motion library is the gait-cycle map (test_plan_library_map.sh); this
# target is near, so the plan needs no map and says so
run 0 -- plan "$SRC/problems/forward.yaml" --library "$WORK/clean.db" --out "$WORK/motion.json"
stderr_has "the gait-cycle map from .*clean.db: 135 gaits"; stderr_has "map note +the plan needed no gait-cycle map"
run 2 -- plan "$SRC/problems/forward.yaml" --library "$DBT" --warm-start "$WORK/warm.json"; stderr_has "give one"

finish
