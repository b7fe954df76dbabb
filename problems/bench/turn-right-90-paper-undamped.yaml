# turn-right-90-paper-undamped: a 90 degree turn to the right in 3 s by the
# paper's robot as printed.
#
# Tests: the undamped drive of the paper (K = 1e4 N m/rad, D = 0): the ~50 Hz
# joint modes ring, so every simulation takes ~10x the steps of the damped
# robot; the horizon is kept short (3 s) for the bench's time.
# 9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2; viscous, c_n/c_t = 10.
# Reachable: the gait (0.3, 3, 0.7, -0.3) ends at (-0.465, 0.307, -1.552).
# Budget (for the bench's time): plan.nlopt.maxeval 600, plan.ipopt.max_iter 150.
name: turn-right-90-paper-undamped
description: "the paper's 8R robot exactly (undamped joints): a 90 degree right turn in 3 s"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 0.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: 1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 3.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.46, 0.31, -1.5707963267948966]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 3.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 600}
expect: reachable
