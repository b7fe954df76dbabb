/* rootless/status.h: status codes shared by every rootless function.
 *
 * Zero is success, negative is failure. The library never prints and never
 * exits; a function that fails returns one of these and, where it has an
 * object to hold it, leaves a message with context on that object. */
#ifndef ROOTLESS_STATUS_H
#define ROOTLESS_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rr_Status {
  RR_OK = 0,
  RR_ERR_INPUT = -1,     /* invalid argument or problem definition */
  RR_ERR_MEMORY = -2,    /* allocation failed */
  RR_ERR_SINGULAR = -3,  /* singular configuration (RPR d2 -> 0) or M not positive definite */
  RR_ERR_INTEGRATOR = -4,/* CVODES could not continue (tolerance, step size, ...) */
  RR_ERR_NONFINITE = -5, /* a NaN or infinity appeared in a computed quantity */
  RR_ERR_IO = -6,        /* a file could not be read or written */
  RR_ERR_SOLVER = -7,    /* an optimizer failed */
  RR_ERR_INTERRUPTED = -8/* stopped on request (signal, callback) */
} rr_Status;

/* A short English description of a status code; never NULL, static storage. */
const char *rr_status_str(rr_Status status);

#ifdef __cplusplus
}
#endif
#endif
