# turn-left-90-stiff-k1e6: a 90 degree turn to the left in 4 s with stiff
# joints.
#
# Tests: the stiff drive, K = 1e6 N m/rad (joint modes at sqrt(K/J) = 3.2e3
# rad/s, with D = 200 N m s/rad for a damping ratio of 0.32): a stiff ODE for
# BDF, close to the prescribed drive.
# The paper's robot otherwise (9 links, J = 0.1 kg m^2); viscous, c_n/c_t = 10.
# Reachable: the gait (0.6, 6, 2.5, -0.3) ends at (0.048, 0.393, 1.609).
# The initial guess is a rough one near it, as a user would give.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-left-90-stiff-k1e6
description: "the paper's robot with stiff joints (K = 1e6): a 90 degree left turn in 4 s"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e6, damping: 200.0}
gait: {amplitude: 0.5, frequency: 5.0, phase_lag: 2.2, offset: -0.2, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.05, 0.39, 1.5707963267948966]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
