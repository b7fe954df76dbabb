/* library_impl.h: what the gait library's files share (not installed). */
#ifndef ROOTLESS_LIBRARY_IMPL_H
#define ROOTLESS_LIBRARY_IMPL_H

#include <stddef.h>

#include "problem_spec.h"
#include "rootless/library.h"

/* The spec as text, its hashes and comparisons: problem_spec.h
 * (rr__problem_yaml, rr__problem_hash, rr__problem_diff over a part). */

/* Wrap an angle to [-pi, pi]. */
double rr__library_wrap(double a);

#endif
