/* sim_impl.h: internals shared by the CVODES integrator files. */
#ifndef ROOTLESS_SIM_IMPL_H
#define ROOTLESS_SIM_IMPL_H

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

/* The structured Newton solver for second-order systems (linsol_structured.c):
 * a SUNLinearSolver for 2n-square CVODES Newton matrices. */
SUNLinearSolver rr__linsol_structured(sunindextype n, SUNContext ctx);

#endif
