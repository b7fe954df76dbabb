# behind-side-prescribed-rod32: a pose behind and to the right (0.2 m back,
# 0.3 m right, heading unchanged) in 3 s for a 32-link robot with prescribed
# joints.
#
# Tests: N = 32 (a 3.2 m chain), the prescribed drive (joints exactly on the
# reference, 6 states, not stiff; MODEL.md section 6), and a target behind and
# to the side as a full pose.
# Uniform-rod links (J = m l^2/12); viscous, c_n/c_t = 10.
# Reachable: the gait (0.6, 1.5, 0.7, 0) ends at (-0.210, -0.337, 0.144).
# The initial guess is a rough one near it, as a user would give.
# Budget (for the bench's time): plan.nlopt.maxeval 1000, plan.ipopt.max_iter 150.
name: behind-side-prescribed-rod32
description: "32-link uniform rod, prescribed joints: a pose behind and to the right in 3 s"
robot: {links: 32, length: 0.1, mass: 0.1, inertia: 8.333333333333333e-5}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: prescribed}
gait: {amplitude: 0.5, frequency: 2.0, phase_lag: 1.0, offset: 0.1, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 3.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.2, -0.3, 0.0]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 3.0
  segments: 1
  mode: constant
  objective: none
  ipopt: {max_iter: 150}
  nlopt: {maxeval: 1000}
expect: reachable
