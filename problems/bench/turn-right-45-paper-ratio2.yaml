# turn-right-45-paper-ratio2: a 45 degree turn to the right in 4 s on weakly
# anisotropic ground.
#
# Tests: the viscous ground with c_n/c_t = 2 (c_t = 0.5, c_n = 1 N s/m), where
# undulation propels poorly, and a right turn.
# The paper's robot (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2, K = 1e4 N m/rad)
# with joint damping D = 20 N m s/rad (as problems/forward.yaml: undamped, its
# ~50 Hz joint modes make each simulation ~10x dearer).
# Reachable: the gait (0.6, 3, 1.5, 0.3) ends at (0.149, -0.170, -0.726).
# The initial guess is a rough one near it, as a user would give.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-right-45-paper-ratio2
description: "the paper's robot on weakly anisotropic ground (c_n/c_t = 2): a 45 degree right turn in 4 s"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.5, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5, frequency: 2.5, phase_lag: 1.2, offset: 0.15, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.15, -0.17, -0.7853981633974483]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
