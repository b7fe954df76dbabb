# rod12-too-far-10s: a target 30 m (50 body lengths of 0.6 m) ahead in 10 s: not reachable.
#
# Robot: a light 12-link rod (links of 0.05 m, 0.02 kg, uniform rods;
# prescribed joints) on viscous ground c_n/c_t = 50.
# Not reachable: the fastest constant gaits of a scan over the default bounds
# (A in {0.4, 0.7, 1}, omega in {2, 4, 8, 12}, beta in +-{0.8, 1.5, 2.5},
# gamma 0) carry the head 5.5 m in 10 s at most (A 0.4, omega 12, beta -0.8:
# to (5.451, 0.539)), and the planner's gait-cycle map finds 8.3 m (A 0.35,
# omega 12, beta -0.52: to (8.313, 0.476)): 30 m needs 3 m/s, 5 body lengths a
# second. A schedule cannot go faster than its fastest gait by more than the
# start-up transient. The planner should say so quickly.
name: rod12-too-far-10s
description: "rod12, 30 m (50 body lengths) in 10 s: beyond the robot's speed"
robot: {links: 12, length: 0.05, mass: 0.02, inertia: 4.1666666666666666e-6}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.02, cn: 1.0}
drive: {type: prescribed}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793, phase_lag: 2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 10, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [30.0, 0.0, free]
plan:
  horizon: 10
expect: unreachable
