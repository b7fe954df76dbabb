#!/usr/bin/env bash
# rootless plot through the real binary: every kind in SVG and PNG, labels and
# target in the figure, the body drawn where MODEL.md's geometry puts it, and
# every class of bad input (exit 2, a reason naming file and line, no output).
# Skipped (exit 77) where gnuplot is not installed.
. "$(dirname "$0")/lib.sh"

P="$SRC/problems/paper-8r.yaml"
A="$WORK/a.csv"
B="$WORK/b.csv"
L=0.1
PROBE=${ROOTLESS_PNG_PROBE:-}

# a missing gnuplot is a clear message, exit 1, and no file; checked first, as
# it needs no gnuplot
run 0 -- simulate "$P" --set simulation.duration=1 --quiet --out "$A"
ROOTLESS_GNUPLOT=/nonexistent/gnuplot run 1 -- plot "$A" --out "$WORK/x.svg"
stderr_has "cannot run '/nonexistent/gnuplot'.*gnuplot-nox"; no_file "$WORK/x.svg"
if ! command -v gnuplot >/dev/null; then
  [ "$FAILS" = 0 ] || { finish; exit; }
  echo "SKIP: no gnuplot on PATH (apt-get install gnuplot-nox, or scripts/install-deps.sh)"
  exit 77
fi

run 0 -- simulate "$P" --set simulation.duration=1 --set gait.amplitude=0.7 --quiet --out "$B"
run 0 -- plot --help; stdout_has "usage: rootless plot"; stdout_has "--kind"
# R keeps the robot comment simulate writes; A and B are made the CSVs of an
# older rootless (no robot), which the line-numbered checks below expect
R="$WORK/robot.csv"; cp "$A" "$R"
for f in "$A" "$B"; do grep -v '^#' "$f" >"$f.old" && mv "$f.old" "$f"; done

# --- every kind, overlaid inputs with their labels ---
run 0 -- plot "$A" "$B" --label "A = pi/6" --label "A = 0.7" --out "$WORK/nom.svg"
grep -q '<svg' "$WORK/nom.svg" || fail "nominal: not an SVG"
grep -q 'A = pi/6' "$WORK/nom.svg" && grep -q 'A = 0.7' "$WORK/nom.svg" || fail "nominal: labels missing"
grep -q 'displacements' "$WORK/nom.svg" || fail "nominal: no title"
for d in 1 2; do
  run 0 -- plot "$A" --derivative $d --out "$WORK/nom$d.svg"
done
grep -q 'velocities' "$WORK/nom1.svg" || fail "--derivative 1: not velocities"
grep -q 'accelerations' "$WORK/nom2.svg" || fail "--derivative 2: not accelerations"
run 0 -- plot "$A" --time 0.2:0.4 --script "$WORK/time.gp" --out "$WORK/time.svg"
grep -q '^set xrange \[0.2:0.4\]' "$WORK/time.gp" || fail "--time 0.2:0.4: no x range in the script"
run 0 -- plot "$A" --kind joints --out "$WORK/j.svg"; grep -q '>q8<' "$WORK/j.svg" || fail "joints: no q8"
run 0 -- plot "$A" --kind joints --derivative 1 --out "$WORK/dj.svg"; grep -q '>dq8<' "$WORK/dj.svg" || fail "joint rates: no dq8"
run 0 -- plot "$A" "$B" --kind torques --out "$WORK/tq.svg"; grep -q '>tau1<' "$WORK/tq.svg" || fail "torques: no tau1"
run 0 -- plot "$A" --kind path --problem "$P" --target 0.9,0.4,0.5 --tolerance 0.05,0.2 --out "$WORK/path.svg"
for s in 'head path' 'start' 'end' 'target ±0.05 m' 'heading ±0.2 rad' 'body every 0.2 s'; do
  grep -q "$s" "$WORK/path.svg" || fail "path: no '$s' in the figure"
done
run 0 -- plot "$A" --kind path --length $L --size 640x480 --out "$WORK/path.png"
[ "$(head -c 8 "$WORK/path.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "path.png: not a PNG"
if [ -n "$PROBE" ] && [ -x "$PROBE" ]; then
  [ "$("$PROBE" "$WORK/path.png" --size)" = "640 480" ] || fail "--size 640x480 gave $("$PROBE" "$WORK/path.png" --size)"
fi

# --- a free target heading (a plan of problems/forward.yaml: pose [0.25, 0,
# free]): the target point and its position tolerance, no heading marker, in
# a complete SVG and PNG ---
cat >"$WORK/free.json" <<'EOF'
{"status": "reached", "target": {"pose": [0.25, 0, null], "tolerance": {"position": 0.05, "heading": 0.01}}}
EOF
is_svg() { [ -s "$1" ] && grep -q '</svg>' "$1"; }
is_png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }
run 0 -- plot "$A" --kind path --problem "$P" --plan "$WORK/free.json" --script "$WORK/free.gp" --out "$WORK/free.svg"
is_svg "$WORK/free.svg" || fail "--plan with a free heading: not a complete SVG ($(wc -c <"$WORK/free.svg") bytes)"
grep -q 'target ±0.05 m (any heading)' "$WORK/free.svg" || fail "free heading: no target circle in the figure"
grep -q 'heading ±\|target heading' "$WORK/free.svg" && fail "free heading: a heading marker is drawn"
[ "$(grep -c '^EOD$' "$WORK/free.gp")" = "$(grep -c '<< EOD$' "$WORK/free.gp")" ] || fail "free heading: a datablock is not closed"
grep -q '^plot .*\$TH using 1:2 with points' "$WORK/free.gp" || fail "free heading: the target point is not drawn"
run 0 -- plot "$A" --kind path --problem "$P" --plan "$WORK/free.json" --out "$WORK/free.png"
is_png "$WORK/free.png" || fail "--plan with a free heading: not a PNG ($(wc -c <"$WORK/free.png") bytes)"
# --target X,Y,free, as rootless plan takes it
run 0 -- plot "$A" --kind path --problem "$P" --target 0.25,0,free --tolerance 0.05,0.01 --out "$WORK/freet.svg"
is_svg "$WORK/freet.svg" || fail "--target X,Y,free: not a complete SVG"
grep -q 'target ±0.05 m (any heading)' "$WORK/freet.svg" || fail "--target X,Y,free: no free-heading target"
# the SVG's <title> says what it shows (gnuplot's svg name: letters, digits, _)
grep -q '<title>Head_path_and_body_with_the_target</title>' "$WORK/freet.svg" || fail "path: the SVG's <title> is not the figure's"
grep -q '<title>Joint_angles</title>' "$WORK/j.svg" || fail "joints: the SVG's <title> is not the figure's"
run 0 -- plot "$A" --title "A = pi/6" --out "$WORK/titled.svg"
grep -q '<title>A_pi_6</title>' "$WORK/titled.svg" || fail "--title: not the SVG's <title>"

# --- gnuplot exiting 0 without a whole figure is a failure (exit 1) that
# leaves no file, not an empty or truncated one ---
printf '#!/bin/sh\ncat >/dev/null\n' >"$WORK/gp-nothing"
printf '#!/bin/sh\ncat >/dev/null; echo "<svg>half"\n' >"$WORK/gp-half"
chmod +x "$WORK/gp-nothing" "$WORK/gp-half"
for gp in nothing half; do
  for ext in svg png; do
    ROOTLESS_GNUPLOT="$WORK/gp-$gp" run 1 -- plot "$A" --out "$WORK/none.$ext"
    stderr_has "gnuplot exited 0 but"; no_file "$WORK/none.$ext"
  done
done
echo "keep me" >"$WORK/keep2.svg"
ROOTLESS_GNUPLOT="$WORK/gp-nothing" run 1 -- plot "$A" --out "$WORK/keep2.svg"
grep -q "keep me" "$WORK/keep2.svg" || fail "an empty gnuplot output replaced the --out file"

# --- the path figure draws the body where the geometry says: with one
# snapshot (the last row), the gnuplot data of that body is the head tip and
# the tail computed here from the CSV ---
run 0 -- plot "$A" --kind path --length $L --snapshots 1 --script "$WORK/path.gp" --out "$WORK/p1.svg"
awk -F, -v L=$L 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  { row = $0 } END {
    split(row, v, ","); nj = 0; while (("q" (nj + 1)) in c) nj++
    x = v[c["x"]]; y = v[c["y"]]; phi = v[c["phi"]]
    printf "%.6f %.6f\n", x, y
    for (i = 1; i <= nj + 1; i++) { x -= L * cos(phi); y -= L * sin(phi); if (i <= nj) phi += v[c["q" i]] }
    printf "%.6f %.6f\n", x, y }' "$A" >"$WORK/want"
awk '/^\$S0 << EOD/ { on = 1; next } on && /^EOD/ { exit } on && NF == 3 { p[n++] = $1 " " $2 }
  END { printf "%.6f %.6f\n%.6f %.6f\n", substr(p[0], 1, index(p[0], " ")), substr(p[0], index(p[0], " ") + 1),
        substr(p[n - 1], 1, index(p[n - 1], " ")), substr(p[n - 1], index(p[n - 1], " ") + 1) }' \
  "$WORK/path.gp" >"$WORK/got"
cmp -s "$WORK/want" "$WORK/got" || fail "path body: head and tail $(tr '\n' ' ' <"$WORK/got"), expected $(tr '\n' ' ' <"$WORK/want")"
[ "$(awk '/^\$S0 << EOD/ { on = 1; next } on && /^EOD/ { exit } on && NF == 3 { n++ } END { print n }' "$WORK/path.gp")" = 10 ] \
  || fail "path body: expected 10 joint positions (9 links)"

# --- an existing output is replaced only by a complete new one ---
echo "keep me" >"$WORK/keep.svg"
run 2 -- plot "$A" --kind path --out "$WORK/keep.svg"
grep -q "keep me" "$WORK/keep.svg" || fail "a failed plot overwrote its --out file"

# --- bad input: exit 2, a reason, no file ---
bad() { # bad PATTERN -- ARGS...
  local pat=$1; shift; shift
  run 2 -- plot "$@" --out "$WORK/bad.svg" && stderr_has "$pat"
  no_file "$WORK/bad.svg"
}
bad "no trajectory given" --
bad "--kind 'bogus'" -- "$A" --kind bogus
bad "--derivative '3'" -- "$A" --derivative 3
bad "does not apply to --kind torques" -- "$A" --kind torques --derivative 1
bad "link lengths" -- "$A" --kind path
bad "apply to --kind path only" -- "$A" --target 1,2,3
bad "--target '1,free,0'" -- "$A" --kind path --length $L --target 1,free,0
bad "--target '1,2'" -- "$A" --kind path --length $L --target 1,2
bad "--size" -- "$A" --size 10x10
bad "--time '2:1'" -- "$A" --time 2:1
bad "--time applies to" -- "$A" --kind path --length $L --time 0:1
bad "2 --label options for 1 inputs" -- "$A" --label a --label b
bad "cannot read" -- "$WORK/missing.csv"
run 2 -- plot "$A" --out "$WORK/bad.gif"; stderr_has "must end in .svg, .png or .pdf"; no_file "$WORK/bad.gif"
: >"$WORK/empty.csv"
bad "empty.csv: empty file" -- "$WORK/empty.csv"
head -1 "$A" >"$WORK/header.csv"
bad "header.csv: a header but no rows" -- "$WORK/header.csv"
sed '1s/,d2,/,dd,/' "$A" >"$WORK/nod2.csv"
bad "nod2.csv: no column 'd2'" -- "$WORK/nod2.csv"
sed '1s/^t,/time,/' "$A" >"$WORK/not.csv"
bad "no column 't'" -- "$WORK/not.csv"
sed '4s/$/,1.0/' "$A" >"$WORK/long.csv"
bad "long.csv:4: 49 values, but the header has 48 columns" -- "$WORK/long.csv"
awk -F, -v OFS=, 'NR == 6 { $3 = "inf" } 1' "$A" >"$WORK/inf.csv"
bad "inf.csv:6: column 'y': non-finite" -- "$WORK/inf.csv"
awk -F, -v OFS=, 'NR == 3 { $2 = "abc" } 1' "$A" >"$WORK/abc.csv"
bad "abc.csv:3: column 2 \('x'\): 'abc' is not a number" -- "$WORK/abc.csv"
awk -F, -v OFS=, 'NR == 9 { $1 = "0" } 1' "$A" >"$WORK/time.csv"
bad "time.csv:9: time 0 does not increase" -- "$WORK/time.csv"

# --- issue 16: the file alone suffices (its robot comment), the new kinds,
# PDF, and a --time window outside the file ---
# the curves of an SVG: gnuplot names each group NAME_plot_N (a letter per panel)
svg_curves() { grep -o '<g id="[A-Za-z0-9_]*_plot_[0-9]*[a-z]*"' "$1" | sort -u | wc -l; }
run 0 -- plot "$R" --kind path --out "$WORK/self.svg"; is_svg "$WORK/self.svg" || fail "path from the CSV's own robot: no SVG"
run 0 -- animate "$R" --out "$WORK/self.html"
sed 's/^# robot.length: .*/# robot.length: 0.1,-1/' "$R" >"$WORK/badrobot.csv"
bad "badrobot.csv:2: robot.length: link 2 is not a positive length" -- "$WORK/badrobot.csv"
sed 's/^# robot.length: .*/# robot.length: 0.1,0.1/' "$R" >"$WORK/fewrobot.csv"
bad "robot.length comment has 2 links, its columns 8 joints" -- "$WORK/fewrobot.csv"
bad "holds no robot, so no link lengths" -- "$A" --kind path
T="$SRC/problems/turn.yaml"
run 0 -- simulate "$T" --set simulation.duration=2 --set simulation.output_step=0.02 --quiet --out "$WORK/turn.csv"
# a PPR robot's default figure is its pose: x, y (head and centre of mass), phi
run 0 -- plot "$WORK/turn.csv" --out "$WORK/pose.svg"
grep -q '<title>Head_pose_and_centre_of_mass</title>' "$WORK/pose.svg" || fail "PPR default: not the pose figure"
[ "$(svg_curves "$WORK/pose.svg")" = 5 ] || fail "pose: $(svg_curves "$WORK/pose.svg") curves, expected 5"
for s in 'centre of mass' 'head heading' 'φ (rad)'; do grep -q "$s" "$WORK/pose.svg" || fail "pose: no '$s'"; done
run 0 -- plot "$WORK/turn.csv" "$R" --kind pose --out "$WORK/pose2.svg"
[ "$(svg_curves "$WORK/pose2.svg")" = 10 ] || fail "pose of 2 inputs: $(svg_curves "$WORK/pose2.svg") curves, expected 10"
grep -q '<title>Nominal_joint_displacements</title>' "$WORK/nom.svg" || fail "RPR default: not the nominal figure"
# the joints as a heat map: a cell per joint and sample
run 0 -- plot "$WORK/turn.csv" --kind joints-map --size 640x480 --script "$WORK/map.gp" --out "$WORK/map.png"
is_png "$WORK/map.png" || fail "joints-map: not a PNG"
cells=$(awk '/^\$M0 << EOD/ { on = 1; next } on && /^EOD/ { exit } on && NF == 3 { n++ } END { print n }' "$WORK/map.gp")
[ "$cells" = $((101 * 8)) ] || fail "joints-map: $cells cells, expected 101 samples x 8 joints"
if [ -n "$PROBE" ] && [ -x "$PROBE" ]; then
  [ "$("$PROBE" "$WORK/map.png" --size)" = "640 480" ] || fail "joints-map --size 640x480 gave $("$PROBE" "$WORK/map.png" --size)"
fi
# many links: every joint drawn, only the first, middle and last named
run 0 -- simulate "$T" --set robot.links=25 --set simulation.duration=0.2 --quiet --out "$WORK/many.csv"
run 0 -- plot "$WORK/many.csv" --kind joints --out "$WORK/many.svg"
[ "$(svg_curves "$WORK/many.svg")" = 24 ] || fail "joints of 25 links: $(svg_curves "$WORK/many.svg") curves, expected 24"
named=$(grep -o '<title>q[0-9]*</title>' "$WORK/many.svg" | sort -u | tr -d '\n')
[ "$named" = "<title>q13</title><title>q1</title><title>q24</title>" ] || fail "joints of 25 links: the key names $named, expected q1, q13, q24"
# a --time window the file does not reach: exit 2, the times it has
bad "turn.csv: the --time window 6:9 s holds no samples; the file has t = 0 to 2 s" -- "$WORK/turn.csv" --kind joints --time 6:9
# PDF by the extension
run 0 -- plot "$WORK/turn.csv" --out "$WORK/pose.pdf"
[ "$(head -c 5 "$WORK/pose.pdf")" = "%PDF-" ] && tail -c 8 "$WORK/pose.pdf" | grep -q '%%EOF' || fail "pose.pdf: not a whole PDF"
# a plan result's gait over its horizon: 4 panels, the nodes marked
cat >"$WORK/sched.json" <<'EOF'
{"horizon": 4, "gait": {"mode": "schedule", "phase0": 1.0, "nodes": [
 {"t": 0, "amplitude": 0.5, "frequency": 3.0, "phase_lag": 2.0, "offset": 0.0, "phase": 1.0},
 {"t": 2, "amplitude": 0.3, "frequency": 2.0, "phase_lag": 1.5, "offset": 0.2, "phase": 6.0},
 {"t": 4, "amplitude": 0.6, "frequency": 4.0, "phase_lag": 1.0, "offset": -0.1, "phase": 12.0}]}}
EOF
run 0 -- plot "$WORK/sched.json" --kind schedule --script "$WORK/sched.gp" --out "$WORK/sched.svg"
[ "$(svg_curves "$WORK/sched.svg")" = 8 ] || fail "schedule: $(svg_curves "$WORK/sched.svg") curves, expected 4 panels x (line + nodes)"
[ "$(awk '/^\$N0 << EOD/ { on = 1; next } on && /^EOD/ { exit } on { n++ } END { print n }' "$WORK/sched.gp")" = 3 ] || fail "schedule: not 3 nodes"
# the blend at mid-segment is the smoothstep's: A(1) = (0.5 + 0.3) / 2
grep -q '^1 0.4 2.5 1.75 0.1$' "$WORK/sched.gp" || fail "schedule: A, omega, beta, gamma at t = 1 are not the blend's"
bad "a.csv: .*JSON" -- "$A" --kind schedule
# the performance profile of the shipped benchmark: a curve per solver
BENCH="$SRC/results/bench/bench.csv"
nsolvers=$(tail -n +2 "$BENCH" | cut -d, -f2 | sort -u | wc -l)
run 0 -- plot "$BENCH" --kind profile --out "$WORK/profile.svg"
[ "$(svg_curves "$WORK/profile.svg")" = "$nsolvers" ] || fail "profile: $(svg_curves "$WORK/profile.svg") curves, expected $nsolvers solvers"
grep -q '>nlopt:cobyla<' "$WORK/profile.svg" || fail "profile: no nlopt:cobyla curve"
printf 'problem,solver,status,wall_time_s\np1,"a`id`,b",reached,1\np1,c,reached,2\np2,c,reached,1\n' >"$WORK/b.csv"
run 0 -- plot "$WORK/b.csv" --kind profile --script "$WORK/prof.gp" --out "$WORK/prof.svg"
grep -q "title 'a\`id\`,b' noenhanced" "$WORK/prof.gp" || fail "profile: a quoted solver name is not kept whole and inert"
grep -q '^2 1$' "$WORK/prof.gp" || fail "profile: c is twice as slow as the best on p1"
bad "not a bench.csv" -- "$A" --kind profile
# convergence: a result with an iteration history, two starts, log scale
cat >"$WORK/conv.json" <<'EOF'
{"history": [{"start": 0, "iteration": 0, "objective": 1.0, "infeasibility": 0.5},
 {"start": 0, "iteration": 1, "objective": 0.5, "infeasibility": 1e-3},
 {"start": 1, "iteration": 0, "objective": 2.0, "infeasibility": 0.9},
 {"start": 1, "iteration": 1, "objective": 0.7, "infeasibility": 0}]}
EOF
run 0 -- plot "$WORK/conv.json" --kind convergence --out "$WORK/conv.svg"
[ "$(svg_curves "$WORK/conv.svg")" = 4 ] || fail "convergence: $(svg_curves "$WORK/conv.svg") curves, expected 2 starts x 2 panels"
grep -q '>start 2<' "$WORK/conv.svg" || fail "convergence: no start 2"
bad "sched.json: no iteration history" -- "$WORK/sched.json" --kind convergence
# ... and of a real plan: two starts (in worker processes where there are two
# cores), each start's every iteration in the result, a curve per start
run 0 -- plan "$T" --set plan.starts=2 --set plan.ipopt.max_iter=15 --quiet --out "$WORK/plan2.json"
run 0 -- plot "$WORK/plan2.json" --kind convergence --script "$WORK/plan2.gp" --out "$WORK/plan2.svg"
is_svg "$WORK/plan2.svg" || fail "convergence of a plan: not a complete SVG"
[ "$(svg_curves "$WORK/plan2.svg")" = 4 ] || fail "convergence of a plan: $(svg_curves "$WORK/plan2.svg") curves, expected 2 starts x 2 panels"
for s in 1 2; do grep -q ">start $s<" "$WORK/plan2.svg" || fail "convergence of a plan: no start $s"; done
# every entry of the history is a point, and the winning start's last is its iterations
entries=$(grep -c '"iteration":' "$WORK/plan2.json")
points=$(awk '/^\$H[0-9]+ << EOD/ { on = 1; next } /^EOD/ { on = 0 } on { n++ } END { print n + 0 }' "$WORK/plan2.gp")
[ "$entries" -gt 4 ] && [ "$points" = "$entries" ] || fail "convergence of a plan: $points points for $entries history entries"
best=$(grep -o '"best":[[:space:]]*[0-9]*' "$WORK/plan2.json" | grep -o '[0-9]*$')
iters=$(grep -o '"iterations":[[:space:]]*[0-9]*' "$WORK/plan2.json" | grep -o '[0-9]*$')
last=$(grep -o "{\"start\":$best,[^}]*}" "$WORK/plan2.json" | tail -1 | grep -o '"iteration":[0-9]*' | grep -o '[0-9]*$')
[ "$last" = "$iters" ] || fail "convergence of a plan: start $best's last iteration $last, the result's iterations $iters"
# a result with its history is still a warm start
run 0 -- plan "$T" --warm-start "$WORK/plan2.json" --quiet --out "$WORK/warm2.json"
# a motion library over two gait axes: a cell per stored gait of the slice
DB="$WORK/motion.db"
run 0 -- library build "$SRC/problems/library/motion.yaml" --db "$DB" --quiet --set library.grid.amplitude.count=3 \
  --set library.grid.frequency.count=2 --set library.grid.offset.count=1 --set library.grid.offset.from=0.1 \
  --set library.grid.offset.to=0.1 --set library.grid.phase_lag.step=2
mm_cells() { awk '/^\$L << EOD/ { on = 1; next } on && /^EOD/ { exit } on && NF == 5 { n++ } END { print n + 0 }' "$1"; }
run 0 -- plot --library "$DB" --kind motion-map --script "$WORK/mm.gp" --size 700x500 --out "$WORK/mm.png"
is_png "$WORK/mm.png" || fail "motion-map: not a PNG"
[ "$(mm_cells "$WORK/mm.gp")" = 6 ] || fail "motion-map: $(mm_cells "$WORK/mm.gp") cells, expected 3 amplitudes x 2 frequencies"
if [ -n "$PROBE" ] && [ -x "$PROBE" ]; then
  [ "$("$PROBE" "$WORK/mm.png" --size)" = "700 500" ] || fail "motion-map --size 700x500 gave $("$PROBE" "$WORK/mm.png" --size)"
fi
run 0 -- plot --library "$DB" --kind motion-map --x phase_lag --y amplitude --value turn --fix frequency=5 \
  --script "$WORK/mm2.gp" --out "$WORK/mm2.svg"
[ "$(mm_cells "$WORK/mm2.gp")" = 9 ] || fail "motion-map --x phase_lag --y amplitude: $(mm_cells "$WORK/mm2.gp") cells, expected 9"
grep -q 'ω = 6' "$WORK/mm2.svg" || fail "motion-map --fix frequency=5: not the nearest grid value (6) in the title"
bad "--value 'bogus'" -- --library "$DB" --kind motion-map --value bogus
bad "--x 'bogus'" -- --library "$DB" --kind motion-map --x bogus
bad "--fix 'amplitude=1'" -- --library "$DB" --kind motion-map --fix amplitude=1
bad "motion-map draws --library" -- "$A" --kind motion-map
bad "apply to --kind motion-map only" -- "$A" --library "$DB"
bad "cannot open|no such" -- --library "$WORK/none.db" --kind motion-map
finish
