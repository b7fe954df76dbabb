# ahead-long-rod9: a long run straight ahead: 1 m in 6 s, ending with the
# heading unchanged.
#
# Tests: the "straight ahead, long" target, a full pose (x, y, phi).
# Uniform-rod links (J = m l^2/12 = 8.3e-5 kg m^2), K = 1e4 N m/rad, D = 10 N m s/rad
# (overdamped: critical for one joint is 2 sqrt(K J) = 1.8; the joints still
# follow the reference within K/D = 1e3 rad/s. Undamped, the ~1e4 rad/s joint
# modes ring and each simulation costs ~10x; at D = 2, ~2x).
# Ground: viscous, c_n/c_t = 10.
# Reachable: the gait (0.3, 3, -0.7, 0.05) ends at (0.784, -0.064, 0.115) and
# (0.3, 6, -0.7, 0.05) at (1.413, -0.115, 0.051), so amplitude and frequency
# between them cover 1 m. The initial guess is a generic forward gait.
# Budget (for the bench's time): plan.nlopt.maxeval 500, plan.ipopt.max_iter 150.
name: ahead-long-rod9
description: "9-link uniform rod, viscous c_n/c_t = 10, 1 m straight ahead in 6 s, heading kept"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 10.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: -1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 6.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [1.0, 0.0, 0.0]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 6.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 500}
expect: reachable
