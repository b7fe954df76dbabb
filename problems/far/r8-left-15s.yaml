# r8-left-15s: a far target, 2.85 m (3.2 body lengths of 0.9 m) away in 15 s,
# heading free.
#
# Robot: the paper's 8R with damped joints (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2; compliant K = 1e4, D = 20; viscous c_n/c_t = 10).
# Reachable: it is the end head pose of the constant gait
# (A, omega, beta, gamma) = (0.4, 4, 0.8, 0), inside the default bounds,
# simulated for 15 s from this initial state (rootless simulate at rtol 1e-10;
# see problems/far/README.md for the command). The initial gait is the paper's,
# the same generic gait in every file of this set, not derived from the target.
# Settings are the defaults but for the horizon.
name: r8-left-15s
description: "r8, 2.85 m (3.2 body lengths) in 15 s, heading free"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 15, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.715634, 2.760329, free]
plan:
  horizon: 15
expect: reachable
