# motion: the forward map of the paper's 8R robot with damped joints.
#
# The robot and ground of problems/forward.yaml. For every gait of the grid
# (3 amplitudes x 3 frequencies x 5 phase lags x 3 offsets = 135 gaits) the
# robot starts from rest with its joints on the reference and runs gait
# cycles until the start-up transient has died out: at least
# library.transient = 2, then until a cycle moves the body as the one before
# it did, to library.settle = 0.1 mm (in the motion metric), but at most 50.
# With links this heavy that takes 3 to 38 cycles (16 on average): the body
# keeps turning for a while after a start from rest. Then library.cycles = 3
# more are measured: the motion per cycle of the body frame (centre of mass,
# mean link heading), the speed and the cost of transport. Build it with
#   rootless library build problems/library/motion.yaml --db motion.db --jobs 2
name: motion
description: forward map of the paper's 8R robot (damped joints) over a gait grid
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.3, frequency: 1.5, phase_lag: 0.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 5.0, rtol: 1.0e-6, atol: 1.0e-9, method: bdf}
library:
  kind: motion
  transient: 2
  max_transient: 50
  settle: 1.0e-4
  cycles: 3
  grid:
    amplitude: {from: 0.2, to: 0.6, count: 3}
    frequency: {from: 1.5, to: 6.0, count: 3}
    phase_lag: {from: -2.0, to: 2.0, step: 1.0}
    offset: {from: -0.2, to: 0.2, count: 3}
