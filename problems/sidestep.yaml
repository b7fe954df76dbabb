# sidestep: move 0.15 m to the left and end with the heading unchanged.
#
# The paper's 8R robot with damped joints (as in problems/forward.yaml). No
# constant serpenoid gait does this (with 4 starts Ipopt proves the
# constant-gait problem locally infeasible and the best end pose misses by
# 0.149 m): a constant gait turns the robot steadily. A schedule lets the
# parameters change along the horizon; here two nodes, at 0 s and 6 s,
# blended by a smoothstep, with the phase the integral of the frequency so
# the joint reference never jumps.
name: sidestep
description: the paper's 8R robot with damped joints steps 0.15 m sideways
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
  objective: effort
