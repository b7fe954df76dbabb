/* bench_mujoco.c: the planar snake in MuJoCo (see bench_mujoco.h). */
#include "bench_mujoco.h"

#ifdef BENCH_HAVE_MUJOCO

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

struct bm_Snake {
  mjModel *m;
  mjData *d;
  const rr_Gait *gait;
  int N, nj;
  double ct, cn;
  double *cr, *K, *D; /* (N), (N-1), (N-1) */
  double *ref, *refd; /* (N-1) */
};

/* mjcb_passive is one global hook: it serves the snake used last */
static bm_Snake *active;

int bm_available(void) { return 1; }

const char *bm_version(void) { return mj_versionString(); }

/* MuJoCo would print a warning and reset an unstable run; bm_rk4_run reads
 * the warning counters in mjData instead */
static void quiet_warning(const char *msg) { (void)msg; }

/* the drive's joint torques and the ground's wrench on every link, added to
 * qfrc_passive: the same physics as rootless' tau_e + tau_f */
static void passive(const mjModel *m, mjData *d) {
  bm_Snake *s = active;
  if (!s || s->m != m) return;
  rr_gait_reference(s->gait, d->time, s->nj, s->ref, s->refd, NULL);
  for (int j = 0; j < s->nj; j++)
    d->qfrc_passive[3 + j] += s->K[j] * (s->ref[j] - d->qpos[3 + j]) +
                              s->D[j] * (s->refd[j] - d->qvel[3 + j]);
  for (int k = 0; k < s->N; k++) {
    int b = k + 1;
    mjtNum vel[6]; /* (angular, linear) at the centre of mass, world axes */
    mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);
    double ex = d->xmat[9 * b + 0], ey = d->xmat[9 * b + 3]; /* body x axis = e(phi_k) */
    double vt = ex * vel[3] + ey * vel[4], dc = s->ct - s->cn;
    mjtNum f[3] = {-s->cn * vel[3] - dc * vt * ex, -s->cn * vel[4] - dc * vt * ey, 0};
    mjtNum tq[3] = {0, 0, -s->cr[k] * vel[2]};
    mj_applyFT(m, d, f, tq, d->xipos + 3 * b, b, d->qfrc_passive);
  }
}

/* append to a growing string; returns -1 when out of memory */
static int put(char **buf, size_t *len, size_t *cap, const char *fmt, ...) {
  char tmp[512];
  va_list ap;
  va_start(ap, fmt);
  int k = vsnprintf(tmp, sizeof tmp, fmt, ap);
  va_end(ap);
  if (k < 0) return -1;
  if (*len + (size_t)k + 1 > *cap) {
    size_t nc = 2 * (*cap + (size_t)k + 1);
    char *nb = realloc(*buf, nc);
    if (!nb) return -1;
    *buf = nb;
    *cap = nc;
  }
  memcpy(*buf + *len, tmp, (size_t)k + 1);
  *len += (size_t)k;
  return 0;
}

/* MJCF of the chain: link k's body frame at its front joint point, x axis
 * along e(phi_k), centre of mass at (-l_k/2, 0); the next body at (-l_k, 0) */
static char *snake_xml(const rr_Model *model) {
  const int N = rr_model_nlinks(model);
  const double *l = rr_model_length(model), *mass = rr_model_mass(model);
  const double *J = rr_model_inertia(model);
  char *buf = NULL;
  size_t len = 0, cap = 0;
  int bad = put(&buf, &len, &cap,
                "<mujoco model=\"rootless-snake\">\n"
                "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
                "  <option timestep=\"0.001\" integrator=\"RK4\" gravity=\"0 0 0\">\n"
                "    <flag contact=\"disable\" constraint=\"disable\" gravity=\"disable\"/>\n"
                "  </option>\n  <worldbody>\n");
  for (int k = 0; k < N && !bad; k++) {
    /* x and y rotational inertias never act (every axis is z): J keeps
     * MuJoCo's triangle inequality satisfied */
    bad |= put(&buf, &len, &cap, "<body name=\"link%d\" pos=\"%.17g 0 0\">\n", k,
               k == 0 ? 0.0 : -l[k - 1]);
    if (k == 0)
      bad |= put(&buf, &len, &cap,
                 "<joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/>\n"
                 "<joint name=\"y\" type=\"slide\" axis=\"0 1 0\"/>\n"
                 "<joint name=\"phi\" type=\"hinge\" axis=\"0 0 1\"/>\n");
    else
      bad |= put(&buf, &len, &cap, "<joint name=\"q%d\" type=\"hinge\" axis=\"0 0 1\"/>\n", k);
    bad |= put(&buf, &len, &cap,
               "<inertial pos=\"%.17g 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
               -0.5 * l[k], mass[k], J[k], J[k], J[k]);
  }
  for (int k = 0; k < N && !bad; k++) bad |= put(&buf, &len, &cap, "</body>\n");
  bad |= put(&buf, &len, &cap, "  </worldbody>\n</mujoco>\n");
  if (bad) {
    free(buf);
    return NULL;
  }
  return buf;
}

static mjModel *compile(const char *xml, char *err, int errlen) {
  mjVFS *vfs = malloc(sizeof *vfs); /* about 2 MB: not on the stack */
  if (!vfs) return NULL;
  mj_defaultVFS(vfs);
  mjModel *m = NULL;
  int size = (int)strlen(xml);
  if (mj_makeEmptyFileVFS(vfs, "snake.xml", size) == 0) {
    memcpy(vfs->filedata[mj_findFileVFS(vfs, "snake.xml")], xml, (size_t)size);
    m = mj_loadXML("snake.xml", vfs, err, errlen);
  }
  mj_deleteVFS(vfs);
  free(vfs);
  return m;
}

bm_Snake *bm_create(const rr_Model *model, const rr_Gait *g, char *err, int errlen) {
  if (err && errlen > 0) err[0] = '\0';
  if (rr_model_friction(model)->model != RR_FRICTION_VISCOUS ||
      rr_model_drive(model) != RR_DRIVE_COMPLIANT) {
    if (err) snprintf(err, (size_t)errlen, "the MuJoCo snake has viscous friction and a compliant drive only");
    return NULL;
  }
  bm_Snake *s = calloc(1, sizeof *s);
  char *xml = snake_xml(model);
  if (!s || !xml) goto fail;
  const int N = rr_model_nlinks(model), nj = N - 1;
  s->N = N;
  s->nj = nj;
  s->gait = g;
  s->cr = malloc((size_t)(N + 4 * nj) * sizeof(double));
  if (!s->cr) goto fail;
  s->K = s->cr + N;
  s->D = s->K + nj;
  s->ref = s->D + nj;
  s->refd = s->ref + nj;
  const rr_FrictionDef *fr = rr_model_friction(model);
  const double *l = rr_model_length(model);
  s->ct = fr->ct;
  s->cn = fr->cn;
  for (int k = 0; k < N; k++) s->cr[k] = fr->cr >= 0 ? fr->cr : fr->cn * l[k] * l[k] / 12.0;
  memcpy(s->K, rr_model_stiffness(model), (size_t)nj * sizeof(double));
  memcpy(s->D, rr_model_damping(model), (size_t)nj * sizeof(double));
  s->m = compile(xml, err, errlen);
  if (!s->m) goto fail;
  if (s->m->nq != N + 2 || s->m->nv != N + 2) {
    if (err) snprintf(err, (size_t)errlen, "MuJoCo model has nq %d, nv %d", s->m->nq, s->m->nv);
    goto fail;
  }
  s->m->opt.integrator = mjINT_RK4;
  s->d = mj_makeData(s->m);
  if (!s->d) goto fail;
  mju_user_warning = quiet_warning;
  mjcb_passive = passive;
  free(xml);
  return s;
fail:
  if (err && errlen > 0 && !err[0]) snprintf(err, (size_t)errlen, "out of memory");
  free(xml);
  bm_destroy(s);
  return NULL;
}

void bm_destroy(bm_Snake *s) {
  if (!s) return;
  if (active == s) active = NULL;
  if (s->d) mj_deleteData(s->d);
  if (s->m) mj_deleteModel(s->m);
  free(s->cr);
  free(s);
}

void bm_set_state(bm_Snake *s, double t, const double *qpos, const double *qvel) {
  const int n = s->N + 2;
  active = s;
  s->d->time = t;
  memcpy(s->d->qpos, qpos, (size_t)n * sizeof(double));
  memcpy(s->d->qvel, qvel, (size_t)n * sizeof(double));
}

void bm_forward(void *snake) {
  bm_Snake *s = snake;
  active = s;
  mj_forward(s->m, s->d);
}

void bm_forward_engine(void *snake) {
  bm_Snake *s = snake;
  active = NULL;
  mj_forward(s->m, s->d);
}

const double *bm_qacc(const bm_Snake *s) { return s->d->qacc; }

/* an exploding state: MuJoCo's own check flags it only once it is NaN */
static int unstable(const bm_Snake *s) {
  const mjData *d = s->d;
  if (d->warning[mjWARN_BADQACC].number || d->warning[mjWARN_BADQVEL].number ||
      d->warning[mjWARN_BADQPOS].number)
    return 1;
  for (int i = 0; i < s->N + 2; i++)
    if (!isfinite(d->qvel[i]) || fabs(d->qvel[i]) > 1e6) return 1;
  return 0;
}

int bm_rk4_run(bm_Snake *s, const double *qpos0, const double *qvel0, double T, long nsteps,
               double pose[3]) {
  mj_resetData(s->m, s->d);
  s->m->opt.timestep = T / (double)nsteps;
  bm_set_state(s, 0.0, qpos0, qvel0);
  for (long k = 0; k < nsteps; k++) {
    mj_step(s->m, s->d);
    if ((k & 255) == 255 && unstable(s)) return -1;
  }
  if (unstable(s)) return -1;
  memcpy(pose, s->d->qpos, 3 * sizeof(double));
  return 0;
}

#else /* no MuJoCo at build time */

#include <stdio.h>

int bm_available(void) { return 0; }
const char *bm_version(void) { return "not built"; }
bm_Snake *bm_create(const rr_Model *model, const rr_Gait *g, char *err, int errlen) {
  (void)model;
  (void)g;
  if (err) snprintf(err, (size_t)errlen, "built without MuJoCo (libmujoco-dev not found)");
  return NULL;
}
void bm_destroy(bm_Snake *s) { (void)s; }
void bm_set_state(bm_Snake *s, double t, const double *qpos, const double *qvel) {
  (void)s;
  (void)t;
  (void)qpos;
  (void)qvel;
}
void bm_forward(void *snake) { (void)snake; }
void bm_forward_engine(void *snake) { (void)snake; }
const double *bm_qacc(const bm_Snake *s) {
  (void)s;
  return NULL;
}
int bm_rk4_run(bm_Snake *s, const double *qpos0, const double *qvel0, double T, long nsteps,
               double pose[3]) {
  (void)s;
  (void)qpos0;
  (void)qvel0;
  (void)T;
  (void)nsteps;
  (void)pose;
  return -1;
}

#endif
