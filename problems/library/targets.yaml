# targets: the inverse map, plans of the paper's 8R robot (damped joints) to
# a grid of points ahead of it.
#
# The problem of problems/forward.yaml (its robot, ground, initial guess and
# plan settings: single shooting over one constant gait, effort objective, 5 s
# horizon) planned to 4 x 3 target points: x from 0.15 to 0.30 m, y from
# -0.05 to 0.05 m, the heading free. Each entry records the verified gait,
# whether it reached the target (within 1 mm), its errors, its objective and
# the positive work of the planned motion. Ipopt stops at 60 iterations, so
# a target out of reach costs a few seconds, not half a minute. Build it with
#   rootless library build problems/library/targets.yaml --db targets.db --jobs 2
# and warm-start a plan from it with
#   rootless plan problems/forward.yaml --library targets.db
name: targets
description: plans of the paper's 8R robot (damped joints) to points ahead of it
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.3, frequency: 1.5, phase_lag: 0.5, offset: 0.3, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 5.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.25, 0.0, free]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 5.0
  segments: 1
  mode: constant
  objective: effort
  ipopt: {max_iter: 60}   # a target out of reach gives up after 60 iterations, not 200
library:
  kind: targets
  grid:
    x: {from: 0.15, to: 0.30, step: 0.05}
    y: {from: -0.05, to: 0.05, count: 3}
    phi: {from: free}
