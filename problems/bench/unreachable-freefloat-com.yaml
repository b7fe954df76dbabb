# unreachable-freefloat-com: put the centre of mass 1 m ahead of the head's
# start, with no ground to push against.
#
# Tests: a target no gait can reach, for a physical reason: with friction
# none and momentum-free initial rates, linear momentum stays zero and the
# centre of mass cannot move (MODEL.md section 4), whatever the joints do.
# The initial centre of mass depends on the gait (the joints start on the
# reference), but every link centre lies within 0.45 m of the head tip at
# (0, 0), so no gait puts it at 1 m. Every solver must report it not reached.
# Uniform-rod links (J = m l^2/12), K = 1e4, D = 2 N m s/rad.
# Budget (for the bench's time): plan.nlopt.maxeval 500, plan.ipopt.max_iter 150.
name: unreachable-freefloat-com
description: "a free-floating 5-link robot asked to move its centre of mass: impossible"
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: none}
drive: {type: compliant, stiffness: 1.0e4, damping: 10.0}
gait: {amplitude: 0.5, frequency: 3.0, phase_lag: -1.5, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: momentum-free}
simulation: {duration: 3.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [1.0, 0.0, free]
  point: com
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 3.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 500}
expect: unreachable
