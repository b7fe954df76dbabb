# Only the required keys: everything else takes its default.
robot:
  links: 4
  length: 0.2
  mass: 0.5
  inertia: 0.01
gait:
  amplitude: 0.4
  frequency: 2.0
  phase_lag: 1.0
initial:
  head: [0.0, 1.0, 0.5]
simulation:
  duration: 2.0
