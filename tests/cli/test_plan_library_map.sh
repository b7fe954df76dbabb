#!/usr/bin/env bash
# plan --library with a motion library: the gait-cycle map from the library's
# stored motions instead of short runs (docs/planning.md). A small library of
# problems/far's 12-link rod (162 gaits, under a second to build), then
# rod12-ahead-10s planned with and without it: with it the map spends no short
# runs (map.simulations and the total below the run without), the winning guess
# is a library gait, and both reach. A library of another robot is refused
# (exit 2, nothing written); libraries that cannot serve fall back to the map
# built on the fly and say why; a library map none of whose starts reaches is
# followed by the map built on the fly.
. "$(dirname "$0")/lib.sh"

DB="$WORK/rod12.db"
P="$SRC/problems/far/rod12-ahead-10s.yaml"
run 0 -- library build "$SRC/problems/library/motion-rod12.yaml" --db "$DB" --jobs 1 --quiet

# field FILE KEY...: a value of the result, by its path of keys
field() { python3 -c 'import json, os, sys
v = json.load(open(sys.argv[1])) if os.path.exists(sys.argv[1]) else {}
for k in sys.argv[2:]: v = v.get(k, "") if isinstance(v, dict) else ""
print(v)' "$@"; }
# less A B: A < B as numbers
less() { python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)' "$1" "$2"; }

# --- with and without the library ---
run 0 -- plan "$P" --out "$WORK/grid.json"
stderr_has "map +simulated on a grid"
run 0 -- plan "$P" --library "$DB" --out "$WORK/lib.json"
stderr_has "the gait-cycle map from .*rod12.db: 162 gaits"
stderr_has "map +from the motion library"
stderr_has "guess +library: "
[ "$(field "$WORK/grid.json" map source)" = grid ] || fail "without --library: map.source $(field "$WORK/grid.json" map source)"
[ "$(field "$WORK/lib.json" map source)" = library ] || fail "with --library: map.source $(field "$WORK/lib.json" map source)"
[ "$(field "$WORK/lib.json" starts guess source)" = library ] ||
  fail "with --library: the winning guess is $(field "$WORK/lib.json" starts guess source), not a library gait"
for f in grid lib; do [ "$(field "$WORK/$f.json" status)" = reached ] || fail "$f: $(field "$WORK/$f.json" status)"; done
GM=$(field "$WORK/grid.json" map simulations) LM=$(field "$WORK/lib.json" map simulations)
GT=$(field "$WORK/grid.json" simulations) LT=$(field "$WORK/lib.json" simulations)
echo "map simulations: grid $GM, library $LM; total: grid $GT, library $LT"
# the library map's only runs are its best gaits over the horizon (4)
less "$LM" 4.5 || fail "the library map spent $LM simulations"
less "$LM" "$GM" || fail "map simulations: library $LM, not below the grid's $GM"
less "$LT" "$GT" || fail "total simulations: library $LT, not below the grid's $GT"

# --- another robot: refused, nothing written ---
run 2 -- plan "$P" --library "$DB" --set robot.links=8 --out "$WORK/other.json"
stderr_has "--library: .*rod12.db is a library of another robot \(robot.links"
no_file "$WORK/other.json"
run 2 -- plan "$P" --library "$DB" --set friction.cn=2 --out "$WORK/other.json"
stderr_has "a library of another robot"
no_file "$WORK/other.json"

# --- no start from the library's map reaches (Ipopt given no iterations):
# the map built on the fly is tried after it, and the note says so; each
# map's five guesses are tried, the first three and then, none reaching,
# the other two (the second round) ---
run 3 -- plan "$P" --library "$DB" --set plan.ipopt.max_iter=0 --set plan.newton=false --out "$WORK/both.json"
field "$WORK/both.json" map note | grep -q "no start from the motion library's map (starts 1 to 5) reached the target: the gait-cycle map was simulated and its guesses tried after them (starts 6 to 10)" ||
  fail "library, then grid: note '$(field "$WORK/both.json" map note)'"
[ "$(field "$WORK/both.json" starts run)" = 10 ] || fail "library, then grid: $(field "$WORK/both.json" starts run) starts"
less "$GM" "$(field "$WORK/both.json" map simulations)" || fail "library, then grid: the grid's map work is not counted"

# --- libraries that cannot serve: the map built on the fly, and why ---
# no library gait inside the bounds (its offsets are -0.3 .. 0.3)
FAR="$SRC/problems/far/rod12-too-far-10s.yaml"
run 3 -- plan "$FAR" --library "$DB" --set plan.bounds.offset=[0.35,0.5] --out "$WORK/none.json"
[ "$(field "$WORK/none.json" map source)" = grid ] || fail "no gait inside: map.source $(field "$WORK/none.json" map source)"
field "$WORK/none.json" map note | grep -q "none of the library's 162 gaits is inside plan.bounds" ||
  fail "no gait inside: note '$(field "$WORK/none.json" map note)'"
stderr_has "map note +none of the library's 162 gaits"
# a target the library's grid does not cover: the simulated map judges (beyond reach)
run 3 -- plan "$FAR" --library "$DB" --out "$WORK/far.json"
[ "$(field "$WORK/far.json" map source)" = grid ] || fail "too far: map.source $(field "$WORK/far.json" map source)"
field "$WORK/far.json" message | grep -q "beyond reach" || fail "too far: $(field "$WORK/far.json" message)"
field "$WORK/far.json" map note | grep -q "too little to judge" || fail "too far: note '$(field "$WORK/far.json" map note)'"
# an NLopt baseline builds no map: the library is said to be unused
run 3 -- plan "$FAR" --library "$DB" --solver nlopt:cobyla --set plan.nlopt.maxeval=5 --out "$WORK/nl.json"
stderr_has "nlopt:cobyla starts from the problem's gait and builds no gait-cycle map, so the motion library is not used"
finish
