/* model_impl.h: the layout of rr_Model, shared by the library's own files. */
#ifndef ROOTLESS_MODEL_IMPL_H
#define ROOTLESS_MODEL_IMPL_H

#include "rootless/model.h"

struct rr_Model {
  int N;            /* links */
  int n;            /* generalized coordinates, N + 2 */
  int nj;           /* actual joints, N - 1 */
  rr_NominalType nominal;
  double base[2];   /* RPR base point (m) */
  double dmin;      /* RPR singularity threshold on d_2 (m) */
  rr_FrictionDef friction;
  rr_DriveType drive;
  double mtot;      /* total mass (kg) */
  /* one block, N + N + N + N + (N-1) + (N-1) doubles */
  double *l;        /* (N) link lengths */
  double *m;        /* (N) link masses */
  double *J;        /* (N) central inertias */
  double *cr;       /* (N) rotational viscous coefficients, resolved per link */
  double *K;        /* (N-1) joint stiffness */
  double *D;        /* (N-1) joint damping */
};

#endif
