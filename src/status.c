/* status.c: status strings. (Exit codes are the command-line program's
 * business: src/cli/args.c maps statuses to them.) */
#include "rootless/status.h"

const char *rr_status_str(rr_Status status) {
  switch (status) {
    case RR_OK: return "ok";
    case RR_ERR_INPUT: return "invalid input";
    case RR_ERR_MEMORY: return "out of memory";
    case RR_ERR_SINGULAR: return "singular configuration";
    case RR_ERR_INTEGRATOR: return "integrator failure";
    case RR_ERR_NONFINITE: return "non-finite value";
    case RR_ERR_IO: return "input/output error";
    case RR_ERR_SOLVER: return "solver failure";
    case RR_ERR_INTERRUPTED: return "interrupted";
  }
  return "unknown status";
}
