# backwards-paper: 0.3 m straight backwards in 4 s, heading free.
#
# Tests: a target behind the robot, along its axis: the way this heavy-linked
# robot prefers to go (a tail-to-head wave, phase_lag > 0, carries it back).
# The paper's robot (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2, K = 1e4 N m/rad)
# with joint damping D = 20 N m s/rad (as problems/forward.yaml: undamped, its
# ~50 Hz joint modes make each simulation ~10x dearer).
# Ground: viscous, c_n/c_t = 10.
# Reachable: the gait (0.3, 1.5, -1.5, 0.3) ends at (-0.284, -0.046) and
# (0.3, 3, 0.7, 0) at (-0.749, -0.193).
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: backwards-paper
description: "the paper's robot, damped: 0.3 m straight backwards in 4 s"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.3, 0.0, free]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
