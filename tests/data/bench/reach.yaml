# reach: a target the bench test expects every solver to reach.
# 5 uniform-rod links with prescribed joints (6 states, not stiff: a 2 s
# simulation takes ~1 ms), viscous ground. The target is the end position of
# the gait (0.6, 3, -1.5, 0.1) after 2 s (heading free); the guess differs.
name: reach
description: "test: a fast reachable target"
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: prescribed}
gait: {amplitude: 0.5, frequency: 4.0, phase_lag: -1.0, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0]}
simulation: {duration: 2.0}
target:
  pose: [0.09585, 0.035277, free]
plan:
  horizon: 2.0
  segments: 1
  objective: none
  ipopt: {max_iter: 60}
  nlopt: {maxeval: 1500}
expect: reachable
