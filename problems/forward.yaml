# forward: the paper's robot reaches a point 0.25 m ahead of its head.
#
# The robot is the paper's 8R (problems/paper-8r.yaml) on the same ground,
# with one change: joint damping D = 20 N m s/rad (a damping ratio of 0.32
# for the 50 Hz joint modes, sqrt(K/J) = 316 rad/s). Undamped, those modes
# ring through every plan: the integrator must resolve them, so each
# simulation takes 10 times the steps (10058 against 1003 for 5 s at
# rtol 1e-6), and the sensitivities excite them further. The damping moves
# the paper gait's 5 s end pose by under 1e-4 m: the heavy links
# (J = 0.1 kg m^2) follow the reference closely either way.
#
# With links this heavy the robot is dominated by inertia and turns a lot;
# most gaits carry it backwards. The initial guess below came from a coarse
# scan of the gait grid (A in {0.3, 0.6, 0.9}, beta in +-{0.5, 1, 2, 3},
# gamma in {-0.3, 0, 0.3}, omega in {1.5, 3, 6, 10}): the nearest end pose
# to the target was 0.094 m from it.
#
# One shooting segment (single shooting over the 4 gait parameters) is the
# lean transcription here: see results/BENCHMARKS.md for 1 against 10.
name: forward
description: the paper's 8R robot with damped joints reaches a point 0.25 m ahead
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.3, frequency: 1.5, phase_lag: 0.5, offset: 0.3, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 5.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.25, 0.0, free]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 5.0
  segments: 1
  mode: constant
  objective: effort
