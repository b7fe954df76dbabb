/* library_impl.h: what the gait library's files share (not installed). */
#ifndef ROOTLESS_LIBRARY_IMPL_H
#define ROOTLESS_LIBRARY_IMPL_H

#include <stddef.h>

#include "rootless/library.h"

/* Which lines of a resolved spec take part in a comparison. */
typedef enum rr__SpecPart {
  RR_SPEC_ENTRIES = 0, /* what the kind's entries depend on (rr_library_spec_hash) */
  RR_SPEC_ROBOT = 1    /* the physical robot: the robot, friction and drive sections */
} rr__SpecPart;

/* The resolved spec as YAML text (malloc'd, NUL-terminated), or NULL. */
char *rr__library_yaml(const rr_Problem *spec, size_t *len);

/* FNV-1a 64 of the lines of YAML text in part, as 16 hex digits. */
void rr__library_hash_text(const char *yaml, rr__SpecPart part, char out[17]);

/* Compare two resolved YAML texts over part. 0 when equal; otherwise 1 with
 * the dotted key of the first line that differs and its two values in why
 * ("robot.links: 9 in A, 5 in B" with the labels given). */
int rr__library_compare(const char *a, const char *b, rr__SpecPart part, const char *label_a,
                        const char *label_b, char *why, size_t whylen);

/* Wrap an angle to [-pi, pi]. */
double rr__library_wrap(double a);

#endif
