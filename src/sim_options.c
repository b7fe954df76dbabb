/* sim_options.c: integrator option defaults and their validation. */
#include <math.h>
#include <stdio.h>

#include "rootless/sim.h"

/* At most this many output times: each is a row written, and they are counted
 * in a long (a duration of 1e300 s overflowed it and ran zero steps). */
#define RR_MAX_OUTPUT_STEPS 1e7

rr_SimOptions rr_default_sim_options(void) {
  rr_SimOptions o;
  o.duration = 10.0;
  o.output_step = 0.01;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.method = RR_METHOD_BDF;
  o.linear_solver = RR_LINSOL_STRUCTURED;
  o.max_steps = 100000;
  o.max_step = 0.0;
  return o;
}

static rr_Status bad(char *err, size_t errlen, const char *msg) {
  if (err && errlen) snprintf(err, errlen, "%s", msg);
  return RR_ERR_INPUT;
}

rr_Status rr_sim_options_check(const rr_SimOptions *o, char *err, size_t errlen) {
  if (!(o->duration > 0) || !isfinite(o->duration))
    return bad(err, errlen, "simulation.duration: must be a finite number > 0");
  if (!(o->output_step > 0) || !isfinite(o->output_step))
    return bad(err, errlen, "simulation.output_step: must be a finite number > 0");
  if (o->duration / o->output_step > RR_MAX_OUTPUT_STEPS) {
    /* Too many rows: blame an output step finer than the default, else the
     * duration (1e308 s is too long at any sensible step; duration /
     * output_step may be inf, which is no count to print). */
    char msg[200];
    const double ratio = o->duration / o->output_step;
    if (o->output_step < rr_default_sim_options().output_step)
      snprintf(msg, sizeof msg,
               "simulation.output_step: %.3g s over simulation.duration %.3g s is %.3g output "
               "steps, more than %.0e (use output_step >= %.3g s)",
               o->output_step, o->duration, ratio, RR_MAX_OUTPUT_STEPS,
               o->duration / RR_MAX_OUTPUT_STEPS);
    else
      snprintf(msg, sizeof msg,
               "simulation.duration: %.3g s at simulation.output_step %.3g s is more than %.0e "
               "output steps (at this step, at most %.3g s)",
               o->duration, o->output_step, RR_MAX_OUTPUT_STEPS,
               o->output_step * RR_MAX_OUTPUT_STEPS);
    return bad(err, errlen, msg);
  }
  if (!(o->rtol >= RR_RTOL_MIN && o->rtol <= RR_RTOL_MAX)) {
    char msg[160];
    snprintf(msg, sizeof msg, "simulation.rtol: must be in [%g, %g], got %.15g", RR_RTOL_MIN,
             RR_RTOL_MAX, o->rtol);
    return bad(err, errlen, msg);
  }
  if (!(o->atol >= RR_ATOL_MIN && o->atol <= RR_ATOL_MAX)) {
    char msg[160];
    snprintf(msg, sizeof msg, "simulation.atol: must be in [%g, %g], got %.15g", RR_ATOL_MIN,
             RR_ATOL_MAX, o->atol);
    return bad(err, errlen, msg);
  }
  if (o->method != RR_METHOD_BDF && o->method != RR_METHOD_ADAMS)
    return bad(err, errlen, "simulation.method: must be bdf or adams");
  if (o->linear_solver != RR_LINSOL_STRUCTURED && o->linear_solver != RR_LINSOL_DENSE)
    return bad(err, errlen, "simulation.linear_solver: must be structured or dense");
  if (o->max_steps < 1) return bad(err, errlen, "simulation.max_steps: must be >= 1");
  if (!(o->max_step >= 0) || !isfinite(o->max_step))
    return bad(err, errlen, "simulation.max_step: must be a finite number >= 0");
  return RR_OK;
}
