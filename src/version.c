/* version.c: the run-time version (rootless/version.h). */
#include "rootless/version.h"

#define RR_STR_(x) #x
#define RR_STR(x) RR_STR_(x)

const char *rr_version(void) {
  return RR_STR(ROOTLESS_VERSION_MAJOR) "." RR_STR(ROOTLESS_VERSION_MINOR) "." RR_STR(
      ROOTLESS_VERSION_PATCH);
}

int rr_version_number(void) { return ROOTLESS_VERSION_NUMBER; }
