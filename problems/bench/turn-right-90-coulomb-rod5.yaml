# turn-right-90-coulomb-rod5: a 90 degree turn to the right in 4 s on dry
# (Coulomb) ground.
#
# Tests: anisotropic Coulomb friction (mu_t = 0.1, mu_n = 1, smoothed by
# tanh(v/eps), eps = 1e-3 m/s: sharp, so the integrator takes short steps
# where a link's velocity crosses zero).
# Uniform-rod links (J = m l^2/12 = 8.3e-5 kg m^2), K = 1e4 N m/rad, D = 10 N m s/rad
# (overdamped: critical for one joint is 2 sqrt(K J) = 1.8; the joints still
# follow the reference within K/D = 1e3 rad/s. Undamped, the ~1e4 rad/s joint
# modes ring and each simulation costs ~10x; at D = 2, ~2x).
# Reachable: the gait (0.3, 3, -1.5, 0.3) ends at (0.297, -0.426, -1.582).
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: turn-right-90-coulomb-rod5
description: "5-link uniform rod on Coulomb ground: a 90 degree right turn in 4 s"
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: coulomb, mu_t: 0.1, mu_n: 1.0, eps: 1.0e-3}
drive: {type: compliant, stiffness: 1.0e4, damping: 10.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: -1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 4.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.3, -0.43, -1.5707963267948966]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 4.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
