# The paper's 8R simulation (MODEL.md section 8), every section spelled out.
# Used by tests/test_problem.c: the values below are asserted there.
name: paper-8r
description: "Li et al., 9 links, 8 actual joints, RPR nominal mechanism"

robot:      {links: 9, length: 0.1, mass: 0.1, inertia: 0.1}
nominal:    {type: RPR, base: [0.0, 0.0], singular_distance: 1.0e-6}
friction:   {model: viscous, ct: 0.1, cn: 1.0, mu_t: 0.1, mu_n: 1.0, eps: 1.0e-3, g: 9.81}
drive:      {type: compliant, stiffness: 1.0e4, damping: 0.0}
gait:       {amplitude: 0.5236, frequency: 3.1416, phase_lag: 2.0944, offset: 0.0, phase0: 1.0472}
initial:    {head: [1.0, 0.5, 0.0], nominal_rates: zero}
simulation: {duration: 10.0, output_step: 0.01, rtol: 1.0e-8, atol: 1.0e-10, method: bdf,
             linear_solver: structured, max_steps: 100000, max_step: 0}
