# motion-rod12: the forward map of problems/far's light 12-link rod, a motion
# library for `rootless plan problems/far/rod12-*.yaml --library motion-rod12.db`
# (the planner's gait-cycle map from the library instead of short runs:
# docs/planning.md).
#
# The robot, ground and drive of problems/far/rod12-*.yaml. The grid spans the
# default plan.bounds as the planner's own map does (phase lags at the centres
# of six equal cells of [-pi, pi]): 3 amplitudes x 3 frequencies x 6 phase lags
# x 3 offsets = 162 gaits, each from rest until a cycle moves the body as the
# one before it did (to 0.1 mm, at least 2 and at most 20 cycles), then 3
# cycles measured. Build it (a few minutes on one core) with
#   rootless library build problems/library/motion-rod12.yaml --db motion-rod12.db --jobs 1
name: motion-rod12
description: forward map of problems/far's 12-link rod (prescribed joints) over the default bounds
robot: {links: 12, length: 0.05, mass: 0.02, inertia: 4.1666666666666666e-6}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.02, cn: 1.0}
drive: {type: prescribed}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 15, rtol: 1.0e-6, atol: 1.0e-9, method: bdf}
library:
  kind: motion
  transient: 2
  max_transient: 20
  settle: 1.0e-4
  cycles: 3
  grid:
    amplitude: {from: 0.3, to: 0.9, count: 3}
    frequency: {from: 2.0, to: 10.0, count: 3}
    phase_lag: {from: -2.6179938779914944, to: 2.6179938779914944, count: 6}
    offset: {from: -0.3, to: 0.3, count: 3}
