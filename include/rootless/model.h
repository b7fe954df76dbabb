/* rootless/model.h: the immutable robot model (MODEL.md sections 1-4, 6).
 *
 * A model is made once from a definition filled by value (start from
 * rr_default_model_def()) and never changes; every mutable buffer lives in an
 * rr_Data workspace (dynamics.h). Several workspaces may share one model, one
 * per thread. */
#ifndef ROOTLESS_MODEL_H
#define ROOTLESS_MODEL_H

#include <stddef.h>

#include "rootless/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The largest robot a model accepts. The inertia matrix is dense (N+2)^2 and
 * factored every step, so beyond this a run would take hours, not seconds. */
#define RR_MAX_LINKS 1000

typedef enum rr_NominalType {
  RR_NOMINAL_RPR = 0, /* the paper's: theta_v = (theta_1, d_2, theta_3) about a base point */
  RR_NOMINAL_PPR = 1  /* Cartesian: theta_v = (x_h, y_h, phi_1); no singularity */
} rr_NominalType;

typedef enum rr_FrictionModel {
  RR_FRICTION_VISCOUS = 0, /* anisotropic viscous, MODEL.md section 4 */
  RR_FRICTION_COULOMB = 1, /* anisotropic Coulomb, smoothed by tanh(v/eps) */
  RR_FRICTION_NONE = 2     /* free-floating: momentum is conserved */
} rr_FrictionModel;

typedef enum rr_DriveType {
  RR_DRIVE_COMPLIANT = 0, /* tau = K (theta_s - q) + D (theta_s_dot - q_dot); 2(N+2) states */
  RR_DRIVE_PRESCRIBED = 1 /* K -> infinity: q = theta_s(t) exactly; 6 states */
} rr_DriveType;

typedef struct rr_FrictionDef {
  rr_FrictionModel model;
  double ct;   /* viscous tangential coefficient c_t (N s/m) */
  double cn;   /* viscous normal coefficient c_n (N s/m) */
  double cr;   /* viscous rotational coefficient c_r (N m s); negative: c_n l_i^2 / 12 per link */
  double mu_t; /* Coulomb tangential coefficient (-) */
  double mu_n; /* Coulomb normal coefficient (-) */
  double eps;  /* Coulomb smoothing speed (m/s) */
  double g;    /* gravitational acceleration for the Coulomb normal load (m/s^2) */
} rr_FrictionDef;

/* A definition of a model, filled by value. Arrays are read, not kept: the
 * model copies them. */
typedef struct rr_ModelDef {
  int nlinks;              /* N >= 2 */
  const double *length;    /* (N) link lengths l_i (m) */
  const double *mass;      /* (N) link masses m_i (kg) */
  const double *inertia;   /* (N) central moments of inertia J_i (kg m^2) */
  rr_NominalType nominal;
  double base[2];          /* RPR base point b (m) */
  double singular_distance;/* RPR: d_2 below this is the singularity (m) */
  rr_FrictionDef friction;
  rr_DriveType drive;
  const double *stiffness; /* (N-1) joint stiffness K_j (N m/rad), compliant only */
  const double *damping;   /* (N-1) joint damping D_j (N m s/rad), compliant only */
} rr_ModelDef;

/* The paper-8r values of MODEL.md section 8 with viscous friction
 * c_t = 0.1, c_n = 1.0; arrays point at static storage for N = 9. */
rr_ModelDef rr_default_model_def(void);
rr_FrictionDef rr_default_friction_def(void);

typedef struct rr_Model rr_Model;

/* Validate a definition and make a model. On failure returns NULL and, when
 * err is not NULL, writes a message of at most errlen bytes naming the field. */
rr_Model *rr_model_create(const rr_ModelDef *def, char *err, size_t errlen);
void rr_model_destroy(rr_Model *model);

int rr_model_nlinks(const rr_Model *m);   /* N */
int rr_model_ncoords(const rr_Model *m);  /* N + 2 generalized coordinates */
int rr_model_njoints(const rr_Model *m);  /* N - 1 actual joints */
/* Number of integrator states: 2(N+2) compliant, 6 prescribed. */
int rr_model_nstates(const rr_Model *m);
rr_NominalType rr_model_nominal(const rr_Model *m);
rr_DriveType rr_model_drive(const rr_Model *m);
const rr_FrictionDef *rr_model_friction(const rr_Model *m);
const double *rr_model_base(const rr_Model *m);   /* (2) */
const double *rr_model_length(const rr_Model *m); /* (N) */
const double *rr_model_mass(const rr_Model *m);   /* (N) */
const double *rr_model_inertia(const rr_Model *m);/* (N) */
const double *rr_model_stiffness(const rr_Model *m); /* (N-1) */
const double *rr_model_damping(const rr_Model *m);   /* (N-1) */
double rr_model_total_mass(const rr_Model *m);
double rr_model_singular_distance(const rr_Model *m);

const char *rr_nominal_name(rr_NominalType t);   /* "RPR" | "PPR" */
const char *rr_friction_name(rr_FrictionModel f);/* "viscous" | "coulomb" | "none" */
const char *rr_drive_name(rr_DriveType d);       /* "compliant" | "prescribed" */

#ifdef __cplusplus
}
#endif
#endif
