# sidestep-paper-schedule: a lateral sidestep of 0.15 m in 6 s, ending with
# the heading unchanged.
#
# Tests: the schedule mode (two nodes at 0 and 6 s, 8 gait variables): no
# constant gait does this (problems/sidestep.yaml: Ipopt proves the constant
# problem locally infeasible with 4 starts), a schedule can.
# The paper's robot (9 links of 0.1 m, 0.1 kg, J = 0.1 kg m^2, K = 1e4 N m/rad)
# with joint damping D = 20 N m s/rad (as problems/forward.yaml: undamped, its
# ~50 Hz joint modes make each simulation ~10x dearer).
# Ground: viscous, c_n/c_t = 10. Reachable: problems/sidestep.yaml reaches it.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: sidestep-paper-schedule
description: "the paper's robot, damped: 0.15 m sideways with the heading unchanged (a 2-node schedule)"
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.3, frequency: 1.5, phase_lag: 0.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 6.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [0.0, 0.15, 0.0]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 6.0
  segments: 1
  nodes: 2
  mode: schedule
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
