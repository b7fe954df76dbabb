/* layout.c: the sizes and field offsets of the structures the Python package
 * declares (python/rootless/_ffi.py), as the C compiler lays them out, for
 * tests/python/test_layout.py. Prints lines "STRUCT SIZE" and
 * "STRUCT.FIELD OFFSET". */
#include <stddef.h>
#include <stdio.h>

#include "rootless/library.h"
#include "rootless/problem.h"
#include "rootless/run.h"

#define S(T) printf(#T " %zu\n", sizeof(T))
#define F(T, f) printf(#T "." #f " %zu\n", offsetof(T, f))

int main(void) {
  S(rr_ProblemError); F(rr_ProblemError, message); F(rr_ProblemError, key);
  F(rr_ProblemError, line); F(rr_ProblemError, column);
  S(rr_GaitParams); F(rr_GaitParams, amplitude); F(rr_GaitParams, frequency);
  F(rr_GaitParams, phase_lag); F(rr_GaitParams, offset);
  S(rr_PlanResult); F(rr_PlanResult, status); F(rr_PlanResult, solver);
  F(rr_PlanResult, solver_code); F(rr_PlanResult, solver_status); F(rr_PlanResult, message);
  F(rr_PlanResult, mode); F(rr_PlanResult, nnodes); F(rr_PlanResult, params);
  F(rr_PlanResult, times); F(rr_PlanResult, phases); F(rr_PlanResult, phase0);
  F(rr_PlanResult, horizon); F(rr_PlanResult, reached); F(rr_PlanResult, head);
  F(rr_PlanResult, com); F(rr_PlanResult, err_position); F(rr_PlanResult, err_heading);
  F(rr_PlanResult, objective); F(rr_PlanResult, solver_objective);
  F(rr_PlanResult, iterations); F(rr_PlanResult, simulations);
  F(rr_PlanResult, rhs_evaluations); F(rr_PlanResult, wall_time); F(rr_PlanResult, start);
  F(rr_PlanResult, starts); F(rr_PlanResult, jacobian_check); F(rr_PlanResult, peak_torque);
  F(rr_PlanResult, peak_torque_time); F(rr_PlanResult, peak_torque_joint);
  F(rr_PlanResult, segments); F(rr_PlanResult, guess); F(rr_PlanResult, guess_gait);
  F(rr_PlanResult, nhistory); F(rr_PlanResult, history); F(rr_PlanResult, map);
  F(rr_PlanResult, map_simulations); F(rr_PlanResult, map_note);
  S(rr_PlanIterate); F(rr_PlanIterate, start); F(rr_PlanIterate, phase);
  F(rr_PlanIterate, iteration); F(rr_PlanIterate, objective); F(rr_PlanIterate, infeasibility);
  S(rr_PlanProgress); F(rr_PlanProgress, start); F(rr_PlanProgress, starts);
  F(rr_PlanProgress, iteration); F(rr_PlanProgress, objective);
  F(rr_PlanProgress, infeasibility); F(rr_PlanProgress, elapsed);
  S(rr_SimStats); F(rr_SimStats, steps); F(rr_SimStats, rhs_evals); F(rr_SimStats, jac_evals);
  F(rr_SimStats, lin_setups); F(rr_SimStats, nonlin_iters); F(rr_SimStats, err_fails);
  F(rr_SimStats, sens_rhs_evals); F(rr_SimStats, tangent_evals); F(rr_SimStats, last_step);
  S(rr_RunResult); F(rr_RunResult, status); F(rr_RunResult, message);
  F(rr_RunResult, samples); F(rr_RunResult, t_end); F(rr_RunResult, quad);
  F(rr_RunResult, stats); F(rr_RunResult, wall_time);
  S(rr_MotionResult); F(rr_MotionResult, forward); F(rr_MotionResult, lateral);
  F(rr_MotionResult, turn); F(rr_MotionResult, speed); F(rr_MotionResult, distance);
  F(rr_MotionResult, period); F(rr_MotionResult, energy); F(rr_MotionResult, drive_work);
  F(rr_MotionResult, effort); F(rr_MotionResult, cot); F(rr_MotionResult, spread);
  F(rr_MotionResult, transient); F(rr_MotionResult, settled);
  S(rr_TargetResult); F(rr_TargetResult, reached); F(rr_TargetResult, err_position);
  F(rr_TargetResult, err_heading); F(rr_TargetResult, objective); F(rr_TargetResult, energy);
  F(rr_TargetResult, cot); F(rr_TargetResult, horizon); F(rr_TargetResult, nnodes);
  F(rr_TargetResult, params); F(rr_TargetResult, times); F(rr_TargetResult, phases);
  F(rr_TargetResult, phase0); F(rr_TargetResult, iterations); F(rr_TargetResult, simulations);
  F(rr_TargetResult, solver_status);
  S(rr_LibraryEntry); F(rr_LibraryEntry, idx); F(rr_LibraryEntry, kind);
  F(rr_LibraryEntry, status); F(rr_LibraryEntry, index); F(rr_LibraryEntry, gait);
  F(rr_LibraryEntry, target); F(rr_LibraryEntry, wall_time); F(rr_LibraryEntry, message);
  F(rr_LibraryEntry, motion); F(rr_LibraryEntry, plan);
  S(rr_LibraryHit); F(rr_LibraryHit, distance); F(rr_LibraryHit, entry);
  printf("sig_atomic_t %zu\n", sizeof(sig_atomic_t));
  printf("rr_Status %zu\n", sizeof(rr_Status));
  return 0;
}
