# lane-change-paper-schedule6: a lane change in 6 s: 0.2 m ahead and 0.2 m to
# the left, ending with the heading unchanged, by a schedule of 6 nodes (24
# gait variables).
#
# Tests: a schedule with many variables, where a derivative-free method
# faces dozens of parameters while the gradient-based planner's cost per
# iteration grows only with the sensitivity directions. A constant gait turns
# steadily: with plan.mode constant and 4 starts Ipopt's best misses by 0.07 m
# and 0.09 rad.
# The paper's robot (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2, K = 1e4 N m/rad)
# with joint damping D = 20 N m s/rad (as problems/forward.yaml: undamped, its
# ~50 Hz joint modes make each simulation ~10x dearer).
# Ground: viscous, c_n/c_t = 10. Reachable: Ipopt reaches it (verified); the
# initial guess is the constant gait of problems/sidestep.yaml.
# Budget (for the bench's time): plan.nlopt.maxeval 2000, plan.ipopt.max_iter 150.
name: lane-change-paper-schedule6
description: "the paper's robot, damped: a lane change (0.2 m ahead, 0.2 m left, heading kept) with a 6-node schedule"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.3, frequency: 1.5, phase_lag: 0.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 6.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.2, 0.2, 0.0]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 6.0
  segments: 1
  nodes: 6
  mode: schedule
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 2000}
expect: reachable
