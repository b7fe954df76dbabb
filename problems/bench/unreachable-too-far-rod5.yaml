# unreachable-too-far-rod5: 5 m straight ahead in 4 s: too far.
#
# Tests: a target out of range: the fastest gaits of a coarse scan within the
# default bounds (A <= 1 rad, omega <= 12 rad/s) carry this 0.5 m robot at
# most ~1.5 m in 4 s (A 1, omega 12, beta -1: 1.45 m backwards; forward less).
# Every solver must report it not reached.
# Uniform-rod links (J = m l^2/12 = 8.3e-5 kg m^2), K = 1e4 N m/rad, D = 10 N m s/rad
# (overdamped: critical for one joint is 2 sqrt(K J) = 1.8; the joints still
# follow the reference within K/D = 1e3 rad/s. Undamped, the ~1e4 rad/s joint
# modes ring and each simulation costs ~10x; at D = 2, ~2x).
# Ground: viscous, c_n/c_t = 10.
# Budget (for the bench's time): plan.nlopt.maxeval 500, plan.ipopt.max_iter 150.
name: unreachable-too-far-rod5
description: "5-link uniform rod asked to go 5 m in 4 s: too far for any gait in the bounds"
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 10.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: -1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [5.0, 0.0, free]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 500}
expect: unreachable
