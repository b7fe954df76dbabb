# heavy10-ahead-30s: a far target, 13.96 m (10.0 body lengths of 1.4 m) away in 30 s,
# heading free.
#
# Robot: a heavy 10-link robot with PD-tracked joints (links of 0.14 m, 1 kg, uniform rods; compliant K = 200 N m/rad, D = 5 N m s/rad) on viscous ground c_n/c_t = 6, in the style of Liljebaeck's model.
# Reachable: it is the end head pose of the constant gait
# (A, omega, beta, gamma) = (0.9, 7, -0.7, 0), inside the default bounds,
# simulated for 30 s from this initial state (rootless simulate at rtol 1e-10;
# see problems/far/README.md for the command). The initial gait is the paper's,
# the same generic gait in every file of this set, not derived from the target.
# Settings are the defaults but for the horizon.
name: heavy10-ahead-30s
description: "heavy10, 13.96 m (10.0 body lengths) in 30 s, heading free"
robot: {links: 10, length: 0.14, mass: 1.0, inertia: 1.6333333333333333e-3}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.5, cn: 3.0}
drive: {type: compliant, stiffness: 200.0, damping: 5.0}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 30, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [13.352969, 4.057829, free]
plan:
  horizon: 30
expect: reachable
