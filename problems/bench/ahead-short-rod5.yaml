# ahead-short-rod5: a short run straight ahead (0.25 m, heading free) in 4 s.
#
# Tests: the "straight ahead, short" target on the smallest snake of the set.
# Uniform-rod links (J = m l^2/12 = 8.3e-5 kg m^2), K = 1e4 N m/rad, D = 10 N m s/rad
# (overdamped: critical for one joint is 2 sqrt(K J) = 1.8; the joints still
# follow the reference within K/D = 1e3 rad/s. Undamped, the ~1e4 rad/s joint
# modes ring and each simulation costs ~10x; at D = 2, ~2x).
# Ground: viscous, c_t = 0.1, c_n = 1 N s/m (c_n/c_t = 10).
# Reachable: in a coarse scan of end poses (A 0.3/0.6/0.9, omega 1.5/3/6,
# beta +-0.7/1.5/2.5, gamma -0.3/0/0.3) the gait (0.9, 1.5, -0.7, 0.3) ends at
# (0.274, 0.005) m. The initial guess is a generic forward gait.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: ahead-short-rod5
description: "5-link uniform rod, viscous c_n/c_t = 10, 0.25 m straight ahead in 4 s"
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 10.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: -1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.25, 0.0, free]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
