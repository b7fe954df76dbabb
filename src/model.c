/* model.c: validating a model definition and making the immutable model. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"

/* paper-8r (MODEL.md section 8): 9 links of 0.1 m, 0.1 kg, 0.1 kg m^2 */
static const double paper_length[9] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
static const double paper_mass[9] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
static const double paper_inertia[9] = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
static const double paper_stiffness[8] = {1e4, 1e4, 1e4, 1e4, 1e4, 1e4, 1e4, 1e4};
static const double paper_damping[8] = {0, 0, 0, 0, 0, 0, 0, 0};

rr_FrictionDef rr_default_friction_def(void) {
  rr_FrictionDef f;
  f.model = RR_FRICTION_VISCOUS;
  f.ct = 0.1;
  f.cn = 1.0;
  f.cr = -1.0; /* resolved per link to c_n l^2 / 12 */
  f.mu_t = 0.1;
  f.mu_n = 1.0;
  f.eps = 1e-3;
  f.g = 9.81;
  return f;
}

rr_ModelDef rr_default_model_def(void) {
  rr_ModelDef d;
  d.nlinks = 9;
  d.length = paper_length;
  d.mass = paper_mass;
  d.inertia = paper_inertia;
  d.nominal = RR_NOMINAL_RPR;
  d.base[0] = 0.0;
  d.base[1] = 0.0;
  d.singular_distance = 1e-6;
  d.friction = rr_default_friction_def();
  d.drive = RR_DRIVE_COMPLIANT;
  d.stiffness = paper_stiffness;
  d.damping = paper_damping;
  return d;
}

static int fail(char *err, size_t errlen, const char *msg, const char *field, int index) {
  if (err && errlen) {
    if (index >= 0)
      snprintf(err, errlen, "%s[%d]: %s", field, index, msg);
    else
      snprintf(err, errlen, "%s: %s", field, msg);
  }
  return 0;
}

/* every entry finite and > 0 (positive) or >= 0 */
static int check_array(const double *a, int n, int positive, const char *field,
                       char *err, size_t errlen) {
  if (!a) return fail(err, errlen, "missing", field, -1);
  for (int i = 0; i < n; i++) {
    if (!isfinite(a[i])) return fail(err, errlen, "not a finite number", field, i);
    if (positive && !(a[i] > 0)) return fail(err, errlen, "must be > 0", field, i);
    if (!positive && a[i] < 0) return fail(err, errlen, "must be >= 0", field, i);
  }
  return 1;
}

static int check_def(const rr_ModelDef *d, char *err, size_t errlen) {
  const rr_FrictionDef *f = &d->friction;
  if (d->nlinks < 2) return fail(err, errlen, "need at least 2 links", "nlinks", -1);
  if (d->nlinks > RR_MAX_LINKS) return fail(err, errlen, "more links than supported", "nlinks", -1);
  int N = d->nlinks;
  if (!check_array(d->length, N, 1, "length", err, errlen)) return 0;
  if (!check_array(d->mass, N, 1, "mass", err, errlen)) return 0;
  if (!check_array(d->inertia, N, 1, "inertia", err, errlen)) return 0;
  if (d->nominal != RR_NOMINAL_RPR && d->nominal != RR_NOMINAL_PPR)
    return fail(err, errlen, "unknown nominal mechanism", "nominal", -1);
  if (!isfinite(d->base[0]) || !isfinite(d->base[1]))
    return fail(err, errlen, "not a finite number", "base", -1);
  if (!(d->singular_distance > 0) || !isfinite(d->singular_distance))
    return fail(err, errlen, "must be a finite number > 0", "singular_distance", -1);
  if (f->model != RR_FRICTION_VISCOUS && f->model != RR_FRICTION_COULOMB &&
      f->model != RR_FRICTION_NONE)
    return fail(err, errlen, "unknown friction model", "friction.model", -1);
  const double fv[] = {f->ct, f->cn, f->mu_t, f->mu_n, f->g};
  const char *fn[] = {"friction.ct", "friction.cn", "friction.mu_t", "friction.mu_n", "friction.g"};
  for (int i = 0; i < 5; i++)
    if (!isfinite(fv[i]) || fv[i] < 0) return fail(err, errlen, "must be a finite number >= 0", fn[i], -1);
  if (!isfinite(f->cr)) return fail(err, errlen, "not a finite number", "friction.cr", -1);
  if (!(f->eps > 0) || !isfinite(f->eps))
    return fail(err, errlen, "must be a finite number > 0", "friction.eps", -1);
  if (d->drive != RR_DRIVE_COMPLIANT && d->drive != RR_DRIVE_PRESCRIBED)
    return fail(err, errlen, "unknown drive type", "drive", -1);
  if (d->drive == RR_DRIVE_COMPLIANT) {
    if (!check_array(d->stiffness, N - 1, 0, "stiffness", err, errlen)) return 0;
    if (!check_array(d->damping, N - 1, 0, "damping", err, errlen)) return 0;
  }
  return 1;
}

rr_Model *rr_model_create(const rr_ModelDef *def, char *err, size_t errlen) {
  if (!def) {
    fail(err, errlen, "no definition", "model", -1);
    return NULL;
  }
  if (!check_def(def, err, errlen)) return NULL;
  int N = def->nlinks;
  rr_Model *m = calloc(1, sizeof *m);
  double *block = calloc((size_t)(6 * N - 2), sizeof(double));
  if (!m || !block) {
    free(m);
    free(block);
    fail(err, errlen, "out of memory", "model", -1);
    return NULL;
  }
  m->N = N;
  m->n = N + 2;
  m->nj = N - 1;
  m->nominal = def->nominal;
  m->base[0] = def->base[0];
  m->base[1] = def->base[1];
  m->dmin = def->singular_distance;
  m->friction = def->friction;
  m->drive = def->drive;
  m->l = block;
  m->m = block + N;
  m->J = block + 2 * N;
  m->cr = block + 3 * N;
  m->K = block + 4 * N;
  m->D = block + 5 * N - 1;
  memcpy(m->l, def->length, (size_t)N * sizeof(double));
  memcpy(m->m, def->mass, (size_t)N * sizeof(double));
  memcpy(m->J, def->inertia, (size_t)N * sizeof(double));
  if (def->drive == RR_DRIVE_COMPLIANT) {
    memcpy(m->K, def->stiffness, (size_t)(N - 1) * sizeof(double));
    memcpy(m->D, def->damping, (size_t)(N - 1) * sizeof(double));
  }
  m->mtot = 0;
  for (int i = 0; i < N; i++) {
    m->mtot += m->m[i];
    /* the torque of a normal drag c_n spread evenly along the link */
    m->cr[i] = def->friction.cr >= 0 ? def->friction.cr
                                     : def->friction.cn * m->l[i] * m->l[i] / 12.0;
  }
  return m;
}

void rr_model_destroy(rr_Model *m) {
  if (!m) return;
  free(m->l);
  free(m);
}

int rr_model_nlinks(const rr_Model *m) { return m->N; }
int rr_model_ncoords(const rr_Model *m) { return m->n; }
int rr_model_njoints(const rr_Model *m) { return m->nj; }
int rr_model_nstates(const rr_Model *m) {
  return m->drive == RR_DRIVE_PRESCRIBED ? 6 : 2 * m->n;
}
rr_NominalType rr_model_nominal(const rr_Model *m) { return m->nominal; }
rr_DriveType rr_model_drive(const rr_Model *m) { return m->drive; }
const rr_FrictionDef *rr_model_friction(const rr_Model *m) { return &m->friction; }
const double *rr_model_base(const rr_Model *m) { return m->base; }
const double *rr_model_length(const rr_Model *m) { return m->l; }
const double *rr_model_mass(const rr_Model *m) { return m->m; }
const double *rr_model_inertia(const rr_Model *m) { return m->J; }
const double *rr_model_stiffness(const rr_Model *m) { return m->K; }
const double *rr_model_damping(const rr_Model *m) { return m->D; }
double rr_model_total_mass(const rr_Model *m) { return m->mtot; }
double rr_model_singular_distance(const rr_Model *m) { return m->dmin; }

const char *rr_nominal_name(rr_NominalType t) {
  return t == RR_NOMINAL_RPR ? "RPR" : t == RR_NOMINAL_PPR ? "PPR" : "?";
}
const char *rr_friction_name(rr_FrictionModel f) {
  switch (f) {
    case RR_FRICTION_VISCOUS: return "viscous";
    case RR_FRICTION_COULOMB: return "coulomb";
    case RR_FRICTION_NONE: return "none";
  }
  return "?";
}
const char *rr_drive_name(rr_DriveType d) {
  return d == RR_DRIVE_COMPLIANT ? "compliant" : d == RR_DRIVE_PRESCRIBED ? "prescribed" : "?";
}
