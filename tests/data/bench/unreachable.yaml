# unreachable: 4 m in 2 s for a 0.5 m robot, far beyond any gait in the
# bounds (a few tenths of a metre at most): no solver may report it reached.
name: unreachable
description: "test: a target out of range"
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: prescribed}
gait: {amplitude: 0.5, frequency: 4.0, phase_lag: -1.0, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0]}
simulation: {duration: 2.0}
target:
  pose: [4.0, 0.0, free]
plan:
  horizon: 2.0
  segments: 1
  objective: none
  ipopt: {max_iter: 40}
  nlopt: {maxeval: 150}
expect: unreachable
