#!/bin/sh
# problems/far/check.sh [ROOTLESS]: check every reachable file's claim: the
# constant gait its comment names, simulated over its horizon at rtol 1e-10,
# ends on its target (within the default tolerance 1e-3 m, 1e-2 rad).
set -eu
rootless=${1:-rootless}
dir=$(dirname "$0")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
for f in "$dir"/*.yaml; do
  grep -q '^expect: reachable' "$f" || continue
  gait=$(sed -n 's/^# (A, omega, beta, gamma) = (\(.*\)), inside.*/\1/p' "$f" | tr -d ' ')
  T=$(sed -n 's/^  horizon: //p' "$f")
  pose=$(sed -n 's/^  pose: \[\(.*\)\]/\1/p' "$f" | tr -d ' ')
  IFS=, read -r A w b g <<E
$gait
E
  "$rootless" simulate "$f" --quiet --out "$tmp/t.csv" --set gait.amplitude="$A" \
    --set gait.frequency="$w" --set gait.phase_lag="$b" --set gait.offset="$g" \
    --set simulation.duration="$T" --set simulation.output_step="$T" \
    --set simulation.rtol=1e-10 --set simulation.atol=1e-12
  tail -n 1 "$tmp/t.csv" | awk -F, -v p="$pose" -v f="$(basename "$f")" '{
    split(p, t, ","); dx = $2 - t[1]; dy = $3 - t[2]; e = sqrt(dx*dx + dy*dy); h = 0
    if (t[3] != "free") { h = $4 - t[3]; h = h - 6.283185307179586 * int(h / 6.283185307179586 + (h > 0 ? 0.5 : -0.5)); if (h < 0) h = -h }
    ok = e <= 1e-3 && h <= 1e-2
    printf "%-28s %s  position error %.2e m, heading error %.2e rad\n", f, ok ? "ok " : "BAD", e, h
    exit ok ? 0 : 1 }' || fail=1
done
exit $fail
