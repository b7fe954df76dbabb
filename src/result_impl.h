/* result_impl.h: the plan-result file reader with a stop flag
 * (result_json.c; the CLI passes rr_cli_interrupted). Not installed. */
#ifndef ROOTLESS_RESULT_IMPL_H
#define ROOTLESS_RESULT_IMPL_H

#include <signal.h>

#include "rootless/result.h"

/* rr_result_read_json, the file read whole by rr__read_bounded (at most
 * RR_READ_CAP bytes) polling stop (may be NULL): RR_ERR_INTERRUPTED as soon
 * as it is set. A read that fails says "PATH: why" in err. */
rr_Status rr__result_read_json(const char *path, const volatile sig_atomic_t *stop,
                               rr_PlanResult *r, char *err, int errlen);

#endif
