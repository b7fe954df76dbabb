/* bench_mujoco.h: the same planar snake in MuJoCo, for timing beside rootless.
 *
 * The MuJoCo model has a slide x, slide y and hinge z joint on the head link
 * (whose body frame sits at the head tip, x axis along e(phi_1)) and a hinge
 * about z at every joint point down the chain, so its qpos and qvel are
 * exactly the PPR coordinates (x_h, y_h, phi_1, q_1 .. q_{N-1}) and their
 * rates. Gravity, contacts and the constraint solver are disabled; the
 * viscous ground friction and the compliant drive K (theta_s(t) - q) +
 * D (theta_s_dot(t) - q_dot) are added through mjcb_passive, so both
 * programs compute the same physics. Without libmujoco-dev every function
 * here fails politely and bm_available() is 0. */
#ifndef ROOTLESS_BENCH_MUJOCO_H
#define ROOTLESS_BENCH_MUJOCO_H

#include "rootless/gait.h"
#include "rootless/model.h"

typedef struct bm_Snake bm_Snake;

/* 1 when the benchmark was built with MuJoCo. */
int bm_available(void);
/* "2.2.2", or "not built" */
const char *bm_version(void);

/* The model's robot (viscous friction, compliant drive) under gait g, which
 * must outlive the snake. NULL on failure with a message in err. Only one
 * snake is active at a time (mjcb_passive is global): the last one used. */
bm_Snake *bm_create(const rr_Model *model, const rr_Gait *g, char *err, int errlen);
void bm_destroy(bm_Snake *s);

/* Set time t (s), qpos, qvel (N+2 each, PPR coordinates). */
void bm_set_state(bm_Snake *s, double t, const double *qpos, const double *qvel);
/* mj_forward at the state set; a bu_Fn for timing. */
void bm_forward(void *snake);
/* mj_forward with the passive callback switched off: MuJoCo's own share
 * of the cost (the accelerations are then not the snake's). */
void bm_forward_engine(void *snake);
/* qacc (N+2) of the last mj_forward. */
const double *bm_qacc(const bm_Snake *s);

/* Integrate with MuJoCo's RK4 (mj_step) from time 0 and (qpos0, qvel0) for
 * nsteps fixed steps of T / nsteps; the final head pose (x, y, phi) in pose.
 * Returns 0, or -1 when the run went unstable (non-finite or exploding
 * state: MuJoCo would silently reset it). */
int bm_rk4_run(bm_Snake *s, const double *qpos0, const double *qvel0, double T, long nsteps,
               double pose[3]);

#endif
