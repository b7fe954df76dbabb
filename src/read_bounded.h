/* read_bounded.h: a whole input file into memory, bounded and interruptible
 * (internal; the loader and the CLI's readers share it). */
#ifndef ROOTLESS_READ_BOUNDED_H
#define ROOTLESS_READ_BOUNDED_H

#include <signal.h>
#include <stddef.h>

#include "rootless/status.h"

/* The cap on every input file (problem files, specs, warm starts, CSVs):
 * 64 MiB, thousands of times any real one. */
#define RR_READ_CAP ((size_t)64 << 20)

/* Read the file at path into *text (malloc'd, NUL-terminated; the caller
 * frees it) and its length into *len. At most cap bytes: beyond them
 * RR_ERR_INPUT ("larger than 64 MiB, the cap on an input file"), so
 * /dev/zero or an endless pipe ends at once. stop (may be NULL; e.g. a
 * signal handler's flag) is polled between reads and after a read a signal
 * interrupted: RR_ERR_INTERRUPTED as soon as it is set. RR_ERR_IO when the
 * file cannot be opened or read, RR_ERR_MEMORY. On failure *text is NULL and
 * err (may be NULL) says why, without the path ("cannot open: ..."). */
rr_Status rr__read_bounded(const char *path, size_t cap, const volatile sig_atomic_t *stop,
                           char **text, size_t *len, char *err, size_t errlen);

#endif
