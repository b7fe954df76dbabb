/* simulate.c: load a problem file, integrate its gait, print the head's pose. */
#include <stdio.h>
#include <stdlib.h>
#include "rootless/problem.h"

int main(int argc, char **argv) {
  rr_Problem *p;
  rr_ProblemError perr;
  char err[256];
  if (argc != 2) return fprintf(stderr, "usage: simulate PROBLEM.yaml\n"), 2;
  if (rr_problem_load(argv[1], NULL, 0, &p, &perr) != RR_OK) return fprintf(stderr, "%s\n", perr.message), 2;
  rr_Model *m = rr_model_create(&p->model, err, sizeof err);
  rr_Sim *sim = m ? rr_sim_create(m, &p->sim, err, sizeof err) : NULL;
  double *y = calloc((size_t)(m ? rr_model_nstates(m) : 1), sizeof *y);
  rr_Gait g;
  if (!sim || !y || rr_problem_gait(p, &g) != RR_OK) return fprintf(stderr, "%s\n", err), 1;
  if (rr_initial_state(m, &g, 0.0, p->head, p->nominal_rates, y, err, sizeof err) != RR_OK)
    return fprintf(stderr, "%s\n", err), 3; /* the message is in err, not on the integrator */
  if (rr_sim_reset(sim, 0.0, y, &g) != RR_OK || rr_sim_advance(sim, p->sim.duration, y) != RR_OK)
    return fprintf(stderr, "%s\n", rr_sim_error(sim)), 3;
  /* with the PPR nominal mechanism the first coordinates are the head's x, y, phi */
  printf("t = %g s: head at x = %.6f m, y = %.6f m, phi = %.6f rad\n", p->sim.duration, y[0], y[1], y[2]);
  free(y), rr_sim_destroy(sim), rr_model_destroy(m), rr_problem_free(p);
  return 0;
}
