# turn-left-45-paper: a 45 degree turn to the left in 4 s, with the least
# joint effort.
#
# Tests: a 45 degree left turn as a full pose, and the effort objective (Ipopt
# minimizes it while reaching; the NLopt baselines, with weight_objective 0,
# stop at the first gait that reaches, so compare the objective column too).
# The paper's robot (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2, K = 1e4 N m/rad)
# with joint damping D = 20 N m s/rad (as problems/forward.yaml: undamped, its
# ~50 Hz joint modes make each simulation ~10x dearer).
# Ground: viscous, c_n/c_t = 10.
# Reachable: the gait (0.6, 3, 2.5, -0.3) ends at (0.103, 0.194, 0.781).
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-left-45-paper
description: "the paper's 8R robot, damped: a 45 degree left turn in 4 s, least effort"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.1, 0.19, 0.7853981633974483]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: effort
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
