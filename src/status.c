/* status.c: status strings and the CLI exit code of each status. */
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

int rr_status_exit_code(rr_Status status) {
  switch (status) {
    case RR_OK: return 0;
    case RR_ERR_INPUT:
    case RR_ERR_IO: return 2;
    case RR_ERR_INTERRUPTED: return 130;
    case RR_ERR_MEMORY:
    case RR_ERR_SINGULAR:
    case RR_ERR_INTEGRATOR:
    case RR_ERR_NONFINITE:
    case RR_ERR_SOLVER: return 3;
  }
  return 3;
}
