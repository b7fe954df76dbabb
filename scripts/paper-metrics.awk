# paper-metrics.awk: the numbers that test the paper's claims, from the
# trajectory CSVs of paper-8r run at several amplitudes.
#
#   awk -v amps="A1 A2 ..." -v labels="L1 L2 ..." -f scripts/paper-metrics.awk RUN1.csv RUN2.csv ...
#   awk -v amps=... -v mode=exponents -v variant=NAME -f scripts/paper-metrics.awk RUN1.csv ...
#
# One CSV per amplitude, in the order of amps (rad). For every quantity it
# prints, as Markdown, a row per amplitude and the exponent p of a
# least-squares fit  metric = c A^p  (a straight line through
# log(metric) against log(A)), with the fit's R^2, and the exponents between
# neighbouring amplitudes. mode=exponents prints only the fitted exponents of
# the main metrics, as one table row named `variant`. Metrics:
#   range  max - min over the whole run
#   rms    root mean square deviation from the run's mean (the oscillation)
#   net    value at the end minus value at the start (|.|)
BEGIN {
  FS = ","
  nq = split("th1 th3 dth1 dth3 ddth1 ddth3 d2 dd2 ddd2 comx comy", Q, " ")
  na = split(amps, A, " ")
  split(labels, LBL, " ")
  run = 0
}
FNR == 1 {
  run++
  delete col
  for (i = 1; i <= NF; i++) col[$i] = i
  for (k = 1; k <= nq; k++) if (!(Q[k] in col)) { printf "paper-metrics: %s: no column %s\n", FILENAME, Q[k] > "/dev/stderr"; bad = 1; exit 2 }
  n[run] = 0
  next
}
{
  n[run]++
  for (k = 1; k <= nq; k++) {
    v = $(col[Q[k]]) + 0
    if (n[run] == 1) { mn[run, k] = v; mx[run, k] = v; first[run, k] = v }
    if (v < mn[run, k]) mn[run, k] = v
    if (v > mx[run, k]) mx[run, k] = v
    s[run, k] += v; ss[run, k] += v * v
    last[run, k] = v
  }
  t[run] = $(col["t"])
}
function rms(r, k,   m, var) { m = s[r, k] / n[r]; var = ss[r, k] / n[r] - m * m; return var > 0 ? sqrt(var) : 0 }
function metric(r, k, what) {
  if (what == "range") return mx[r, k] - mn[r, k]
  if (what == "rms") return rms(r, k)
  return last[r, k] - first[r, k] < 0 ? first[r, k] - last[r, k] : last[r, k] - first[r, k]
}
# the net displacement of the centre of mass (m)
function comnet(r,   dx, dy) {
  dx = last[r, idx["comx"]] - first[r, idx["comx"]]; dy = last[r, idx["comy"]] - first[r, idx["comy"]]
  return sqrt(dx * dx + dy * dy)
}
# least-squares slope of log y on log x over the runs (FIT_P), and R^2 (FIT_R2);
# 0 when some value is not positive
function fit(vals,   r, lx, ly, mxl, myl, sxx, sxy, syy) {
  mxl = 0; myl = 0
  for (r = 1; r <= run; r++) { if (vals[r] <= 0) return 0; lx[r] = log(A[r]); ly[r] = log(vals[r]); mxl += lx[r] / run; myl += ly[r] / run }
  sxx = 0; sxy = 0; syy = 0
  for (r = 1; r <= run; r++) { sxx += (lx[r] - mxl) ^ 2; sxy += (lx[r] - mxl) * (ly[r] - myl); syy += (ly[r] - myl) ^ 2 }
  FIT_P = sxy / sxx; FIT_R2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1
  return 1
}
# the exponents between neighbouring amplitudes, "p12, p23, ..."
function local(vals,   r, out) {
  out = ""
  for (r = 2; r <= run; r++)
    out = out (r > 2 ? ", " : "") (vals[r] > 0 && vals[r - 1] > 0 ? sprintf("%.2f", log(vals[r] / vals[r - 1]) / log(A[r] / A[r - 1])) : "n/a")
  return out
}
function values(k, what, vals,   r) {
  for (r = 1; r <= run; r++) vals[r] = k > 0 ? metric(r, k, what) : comnet(r)
}
function row(name, unit, k, what,   r, vals, line) {
  line = sprintf("| %s | %s | %s |", name, what, unit)
  values(k, what, vals)
  for (r = 1; r <= run; r++) line = line sprintf(" %.4g |", vals[r])
  if (fit(vals)) line = line sprintf(" **%.2f** (R² %.3f) | %s |", FIT_P, FIT_R2, local(vals))
  else line = line " n/a | n/a |"
  print line
}
# one cell of the exponents-only table
function pcell(k, what,   vals) {
  values(k, what, vals)
  return fit(vals) ? sprintf(" %.2f |", FIT_P) : " n/a |"
}
function section(name,   line, r) {
  line = "| **" name "** | | |"
  for (r = 1; r <= run + 2; r++) line = line " |"
  print line
}
END {
  if (bad) exit 2
  if (run != na) { printf "paper-metrics: %d CSVs for %d amplitudes\n", run, na > "/dev/stderr"; exit 2 }
  for (k = 1; k <= nq; k++) idx[Q[k]] = k
  if (mode == "exponents") { # one row: the fitted exponents of a variant of the run
    printf "| %s |%s%s%s%s%s%s%s%s\n", variant, pcell(idx["th1"], "rms"), pcell(idx["th3"], "rms"),
      pcell(idx["d2"], "range"), pcell(idx["dd2"], "range"), pcell(idx["dd2"], "rms"),
      pcell(idx["ddd2"], "rms"), pcell(idx["ddth3"], "rms"), pcell(0, "net")
    exit 0
  }
  head = "| quantity | metric | unit |"; rule = "|---|---|---|"
  for (r = 1; r <= run; r++) { head = head sprintf(" A = %s (%.4f rad) |", LBL[r], A[r]); rule = rule "---:|" }
  print head " exponent p (metric ∝ A^p), fitted | p between neighbours |"
  print rule "---|---|"
  section("attitude")
  row("θ_1 displacement", "rad", idx["th1"], "range")
  row("θ_1 displacement", "rad", idx["th1"], "rms")
  row("θ_3 displacement", "rad", idx["th3"], "range")
  row("θ_3 displacement", "rad", idx["th3"], "rms")
  row("θ_1 velocity", "rad/s", idx["dth1"], "rms")
  row("θ_3 velocity", "rad/s", idx["dth3"], "rms")
  row("θ_1 acceleration", "rad/s²", idx["ddth1"], "rms")
  row("θ_3 acceleration", "rad/s²", idx["ddth3"], "rms")
  section("position")
  row("d_2 displacement", "m", idx["d2"], "range")
  row("d_2 displacement", "m", idx["d2"], "rms")
  row("d_2 displacement", "m", idx["d2"], "net")
  row("d_2 velocity", "m/s", idx["dd2"], "range")
  row("d_2 velocity", "m/s", idx["dd2"], "rms")
  row("d_2 acceleration", "m/s²", idx["ddd2"], "range")
  row("d_2 acceleration", "m/s²", idx["ddd2"], "rms")
  row("centre of mass", "m", 0, "net")
  printf "\nEach run: %d rows, t = 0 .. %g s.\n", n[1], t[1]
}
