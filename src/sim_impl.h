/* sim_impl.h: internals shared by the CVODES integrator files. */
#ifndef ROOTLESS_SIM_IMPL_H
#define ROOTLESS_SIM_IMPL_H

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

/* The structured Newton solver for second-order systems (linsol_structured.c):
 * a SUNLinearSolver for 2n-square CVODES Newton matrices. */
SUNLinearSolver rr__linsol_structured(sunindextype n, SUNContext ctx);

/* Replace the arithmetic of a serial vector or a dense matrix by kernels
 * compiled with the library (sundials_fast.c); the results are bit-for-bit
 * SUNDIALS' own. Clones made afterwards inherit them. Other kinds: no-op. */
void rr__nvector_fast_ops(N_Vector v);
void rr__dense_fast_ops(SUNMatrix A);

#endif
