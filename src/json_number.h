/* json_number.h: a double as a cJSON item that reads back to the same
 * double (result_json.c). Not installed. */
#ifndef ROOTLESS_JSON_NUMBER_H
#define ROOTLESS_JSON_NUMBER_H

#include <cjson/cJSON.h>

/* The shortest of 15, 16 or 17 significant digits that round-trips, in the
 * C locale's notation; null for a non-finite v. NULL when out of memory. */
cJSON *rr__json_number(double v);

#endif
