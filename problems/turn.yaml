# turn: the paper's robot turns 90 degrees to its left.
#
# The paper's 8R robot with damped joints (as in problems/forward.yaml) ends
# facing +y after 5 s, its head 0.35 m behind and 0.40 m to the left of where
# it started: heavy links (J = 0.1 kg m^2) make this robot back up as it
# turns, and the target is a pose it can reach. The initial guess is the
# paper's gait with the phase lag reversed (a wave from head to tail).
name: turn
description: the paper's 8R robot with damped joints makes a 90 degree left turn
robot: {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal: {type: PPR}
friction: {model: viscous, ct: 0.1, cn: 1.0}
drive: {type: compliant, stiffness: 1.0e4, damping: 20.0}
gait: {amplitude: 0.5235987755982988, frequency: 3.141592653589793,
       phase_lag: -2.0943951023931953, offset: 0.0, phase0: 1.0471975511965976}
initial: {head: [0.0, 0.0, 0.0], nominal_rates: zero}
simulation: {duration: 5.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf}
target:
  pose: [-0.35, 0.40, 1.5707963267948966]
  tolerance: {position: 1.0e-3, heading: 1.0e-2}
plan:
  horizon: 5.0
  segments: 1
  mode: constant
  objective: effort
