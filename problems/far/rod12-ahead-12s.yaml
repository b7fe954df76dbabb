# rod12-ahead-12s: a far target, 5.50 m (9.2 body lengths of 0.6 m) away in 12 s,
# heading free.
#
# Robot: a light 12-link rod (links of 0.05 m, 0.02 kg, uniform rods; prescribed joints) on viscous ground c_n/c_t = 50.
# Reachable: it is the end head pose of the constant gait
# (A, omega, beta, gamma) = (0.4, 10, -0.8, 0), inside the default bounds,
# simulated for 12 s from this initial state (rootless simulate at rtol 1e-10;
# see problems/far/README.md for the command). The initial gait is the paper's,
# the same generic gait in every file of this set, not derived from the target.
# Settings are the defaults but for the horizon.
name: rod12-ahead-12s
description: "rod12, 5.50 m (9.2 body lengths) in 12 s, heading free"
robot: {links: 12, length: 0.05, mass: 0.02, inertia: 4.1666666666666666e-6}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.02, cn: 1.0}
drive: {type: prescribed}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 12, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [5.487911, 0.401488, free]
plan:
  horizon: 12
expect: reachable
