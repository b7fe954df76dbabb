# turn-right-180-paper-ratio50: a half turn (180 degrees, clockwise) in 4 s on
# strongly anisotropic ground, with the least joint effort.
#
# Tests: the viscous ground with c_n/c_t = 50 (c_t = 0.02, c_n = 1 N s/m: a
# snake on wheels), a clockwise half turn, and the effort objective.
# The paper's robot (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2, K = 1e4 N m/rad)
# with joint damping D = 20 N m s/rad (as problems/forward.yaml: undamped, its
# ~50 Hz joint modes make each simulation ~10x dearer).
# Reachable: the gait (0.6, 1.5, 0.7, -0.3) turns clockwise to
# (-0.494, 0.159, -3.199).
# The initial guess is a rough one near it, as a user would give.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-right-180-paper-ratio50
description: "the paper's robot on strongly anisotropic ground (c_n/c_t = 50): a 180 degree right turn, least effort"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.02, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5, frequency: 2.0, phase_lag: 1.0, offset: -0.1, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.49, 0.16, -3.141592653589793]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: effort
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
