/* run.c: the library's sampled run (rootless/run.h) as the CLI runs it: a
 * progress line, and stopped by SIGINT/SIGTERM. Shared by simulate, analyze
 * and plan --trajectory. */
#include "cli/cli.h"

typedef struct Progressed {
  rr_SampleFn fn;
  void *user;
  rr_Progress *progress;
  double duration;
} Progressed;

static int sample(const rr_Observation *o, const double *y, void *user) {
  Progressed *c = user;
  if (c->fn && c->fn(o, y, c->user)) return 1;
  char detail[64];
  snprintf(detail, sizeof detail, "t = %.3g / %.3g s", o->t, c->duration);
  rr_progress_update(c->progress, o->t / c->duration, detail);
  return 0;
}

void rr_cli_run(const rr_Problem *p, const rr_Model *m, const rr_Gait *g, rr_SampleFn fn,
                void *user, rr_Progress *progress, rr_RunResult *res) {
  Progressed c = {fn, user, progress, p->sim.duration};
  rr_run(m, g, &p->sim, p->head, p->nominal_rates, progress ? sample : fn,
         progress ? (void *)&c : user, &rr_cli_interrupted, res);
  if (progress) rr_progress_end(progress);
}
