# paper-8r: the simulation of Li, Jiang, Xing and Zhang (MODEL.md section 8).
#
# 9 links ("8R": eight actual joints) of 0.1 m, 0.1 kg and 0.1 kg m^2 (as
# printed; a uniform rod would have m l^2 / 12 = 8.3e-5 kg m^2), joint
# stiffness 10 kN m/rad, no damping, on the paper's RPR nominal mechanism,
# driven by theta_i(t) = pi/6 sin(pi t + 2 pi/3 (i-1) + pi/3).
#
# The paper gives no friction coefficients. We use anisotropic viscous
# friction with c_t = 0.1 N s/m along each link and c_n = 1.0 N s/m across it
# (a ratio of 10, as for a snake on wheels or with scales), and the default
# rotational coefficient c_r = c_n l^2 / 12 per link.
#
# The undamped joints ring at about 50 Hz (sqrt(K/J) = 316 rad/s): the system
# is oscillatory rather than stiff, so the Adams method is the faster one.
name: paper-8r
description: the paper's 8R rootless robot under its serpenoid input
robot:
  links: 9
  length: 0.1
  mass: 0.1
  inertia: 0.1
nominal:
  type: RPR
  base: [0.0, 0.0]
friction:
  model: viscous
  ct: 0.1
  cn: 1.0
drive:
  type: compliant
  stiffness: 1.0e4
  damping: 0.0
gait:
  amplitude: 0.5235987755982988   # pi/6
  frequency: 3.141592653589793    # pi rad/s
  phase_lag: 2.0943951023931953   # 2 pi/3
  offset: 0.0
  phase0: 1.0471975511965976      # pi/3
initial:
  head: [1.0, 0.5, 0.0]
  nominal_rates: zero
simulation:
  duration: 10.0
  output_step: 0.01
  rtol: 1.0e-8
  atol: 1.0e-10
  method: adams
