# turn-left-90-rod16: a 90 degree turn to the left in 5 s for a 16-link robot.
#
# Tests: N = 16 (a simulation costs ~2x the 9-link one) and a 90 degree left
# turn as a full pose.
# Uniform-rod links (J = m l^2/12 = 8.3e-5 kg m^2), K = 1e4 N m/rad, D = 10 N m s/rad
# (overdamped: critical for one joint is 2 sqrt(K J) = 1.8; the joints still
# follow the reference within K/D = 1e3 rad/s. Undamped, the ~1e4 rad/s joint
# modes ring and each simulation costs ~10x; at D = 2, ~2x).
# Ground: viscous, c_n/c_t = 10.
# Reachable: the gait (0.6, 3, -1.5, -0.3) ends at (0.146, 0.422, 1.594).
# The initial guess is a rough one near it, as a user would give.
# Budget (for the bench's time): plan.nlopt.maxeval 400, plan.ipopt.max_iter 150.
name: turn-left-90-rod16
description: "16-link uniform rod, viscous c_n/c_t = 10: a 90 degree left turn in 5 s"
robot: {links: 16, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 10.0}
gait: {amplitude: 0.5, frequency: 2.5, phase_lag: -1.2, offset: -0.15, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 5.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.15, 0.42, 1.5707963267948966]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 5.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 400}
expect: reachable
