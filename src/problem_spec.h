/* problem_spec.h: a resolved problem as a library spec: its text, hashes
 * and comparisons, derived from the schema's rows (problem_write.c;
 * internal). */
#ifndef ROOTLESS_PROBLEM_SPEC_H
#define ROOTLESS_PROBLEM_SPEC_H

#include <stddef.h>

#include "rootless/problem.h"

/* Which keys take part in a hash or a comparison (the schema's IN_* flags). */
typedef enum rr__SpecPart {
  RR_SPEC_ENTRIES = 0, /* what the kind's entries depend on (rr_library_spec_hash) */
  RR_SPEC_ROBOT = 1    /* the physical robot: the robot, friction and drive sections */
} rr__SpecPart;

/* The resolved problem as YAML text, as rr_problem_write_yaml writes it
 * (malloc'd, NUL-terminated; *len its length if len is not NULL), or NULL. */
char *rr__problem_yaml(const rr_Problem *p, size_t *len);

/* FNV-1a 64 of the part's lines "dotted.key: value\n" (the value as written),
 * as 16 hex digits. RR_ERR_MEMORY, or RR_OK. */
rr_Status rr__problem_hash(const rr_Problem *p, rr__SpecPart part, char out[17]);

/* Compare a and b over part. 0 when equal; otherwise 1 with the dotted key
 * of the first line that differs and its two values in why ("robot.links: 9
 * in A, 5 in B" with the labels given), or -1 when out of memory. */
int rr__problem_diff(const rr_Problem *a, const rr_Problem *b, rr__SpecPart part,
                     const char *label_a, const char *label_b, char *why, size_t whylen);

#endif
