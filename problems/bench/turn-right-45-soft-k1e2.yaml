# turn-right-45-soft-k1e2: a 45 degree turn to the right in 4 s with soft
# joints.
#
# Tests: the soft drive, K = 1e2 N m/rad (joint modes at sqrt(K/J) = 32 rad/s,
# D = 2 N m s/rad for a damping ratio of 0.32): the joints lag the reference
# visibly, so the gait parameters act less directly on the motion.
# The paper's robot otherwise (9 links, J = 0.1 kg m^2); viscous, c_n/c_t = 10.
# Reachable: the gait (0.3, 1.5, 0.7, 0.3) ends at (0.164, -0.119, -0.829).
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-right-45-soft-k1e2
description: "the paper's robot with soft joints (K = 1e2): a 45 degree right turn in 4 s"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e2, damping: 2.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.16, -0.12, -0.7853981633974483]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
