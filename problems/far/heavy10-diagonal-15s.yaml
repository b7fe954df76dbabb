# heavy10-diagonal-15s: a far target, 2.66 m (1.9 body lengths of 1.4 m) away in 15 s,
# heading imposed.
#
# Robot: a heavy 10-link robot with PD-tracked joints (links of 0.14 m, 1 kg, uniform rods; compliant K = 200 N m/rad, D = 5 N m s/rad) on viscous ground c_n/c_t = 6, in the style of Liljebaeck's model.
# Reachable: it is the end head pose of the constant gait
# (A, omega, beta, gamma) = (0.4, 4, -0.8, 0), inside the default bounds,
# simulated for 15 s from this initial state (rootless simulate at rtol 1e-10;
# see problems/far/README.md for the command). The initial gait is the paper's,
# the same generic gait in every file of this set, not derived from the target.
# Settings are the defaults but for the horizon.
name: heavy10-diagonal-15s
description: "heavy10, 2.66 m (1.9 body lengths) in 15 s, heading imposed"
robot: {links: 10, length: 0.14, mass: 1.0, inertia: 1.6333333333333333e-3}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.5, cn: 3.0}
drive: {type: compliant, stiffness: 200.0, damping: 5.0}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 15, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [1.966822, 1.783975, 0.816422]
plan:
  horizon: 15
expect: reachable
