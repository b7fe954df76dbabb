# motion-heavy10: the forward map of problems/far's heavy 10-link robot (PD
# tracking joints), a motion library for
#   rootless plan problems/far/heavy10-*.yaml --library motion-heavy10.db
# (the planner's gait-cycle map from the library instead of short runs:
# docs/planning.md).
#
# The robot, ground and drive of problems/far/heavy10-*.yaml. The grid spans
# the default plan.bounds as the planner's own map does (amplitudes at 0.35 and
# 0.7, phase lags at the centres of six equal cells of [-pi, pi]): 2 amplitudes
# x 4 frequencies x 6 phase lags x 3 offsets = 144 gaits, each from rest until
# a cycle moves the body as the one before it did (to 1 mm, at least 2 and at
# most 12 cycles), then 2 cycles measured. Build it (a few minutes on one core) with
#   rootless library build problems/library/motion-heavy10.yaml --db motion-heavy10.db --jobs 1
name: motion-heavy10
description: forward map of problems/far's heavy 10-link robot (PD joints) over the default bounds
robot: {links: 10, length: 0.14, mass: 1.0, inertia: 1.6333333333333333e-3}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.5, cn: 3.0}
drive: {type: compliant, stiffness: 200.0, damping: 5.0}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 15, rtol: 1.0e-6, atol: 1.0e-9, method: bdf}
library:
  kind: motion
  transient: 2
  max_transient: 12
  settle: 1.0e-3
  cycles: 2
  grid:
    amplitude: {from: 0.35, to: 0.7, count: 2}
    frequency: {from: 3.0, to: 12.0, count: 4}
    phase_lag: {from: -2.6179938779914944, to: 2.6179938779914944, count: 6}
    offset: {from: -0.3, to: 0.3, count: 3}
