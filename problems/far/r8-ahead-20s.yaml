# r8-ahead-20s: a far target, 1.44 m (1.6 body lengths of 0.9 m) away in 20 s,
# heading imposed.
#
# Robot: the paper's 8R with damped joints (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2; compliant K = 1e4, D = 20; viscous c_n/c_t = 10).
# Reachable: it is the end head pose of the constant gait
# (A, omega, beta, gamma) = (0.5, 6, -0.8, 0.1), inside the default bounds,
# simulated for 20 s from this initial state (rootless simulate at rtol 1e-10;
# see problems/far/README.md for the command). The initial gait is the paper's,
# the same generic gait in every file of this set, not derived from the target.
# Settings are the defaults but for the horizon.
name: r8-ahead-20s
description: "r8, 1.44 m (1.6 body lengths) in 20 s, heading imposed"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 20, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [1.400246, -0.318182, -0.147174]
plan:
  horizon: 20
expect: reachable
