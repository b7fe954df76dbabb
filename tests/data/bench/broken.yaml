# broken: a malformed problem (an unknown key) the bench must skip by name.
robot: {links: 5, length: 0.1, mass: 0.1, inertia: 8.3e-5}
gait: {amplitude: 0.5, frequency: 4.0, phase_lag: -1.0}
initial: {head: [0.0, 0.0, 0.0]}
simulation: {duration: 2.0, durration: 3.0}
target: {pose: [0.1, 0.0, free]}
