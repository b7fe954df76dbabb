# turn-left-180-n3: a half turn (180 degrees, counter-clockwise) in 4 s for a
# 3-link robot.
#
# Tests: N = 3, the shortest chain (two joints: barely a snake), and a 180
# degree turn. Links as the paper's (0.1 m, 0.1 kg, J = 0.1 kg m^2), K = 1e4,
# D = 20 N m s/rad; viscous, c_n/c_t = 10.
# Reachable: the gait (0.9, 1.5, -1.5, -0.3) turns counter-clockwise to
# (-0.377, -0.020, 3.282).
# The initial guess is a rough one near it, as a user would give.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-left-180-n3
description: "a 3-link robot with heavy links: a 180 degree turn to the left in 4 s"
robot: {links: 3, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.7, frequency: 2.0, phase_lag: -1.0, offset: -0.1, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.37, -0.05, 3.141592653589793]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
