/* rootless/version.h: the library's version, at compile time and at run time.
 *
 * The macros say which header a program was compiled against; rr_version()
 * says which library it runs with (they differ when a program built against
 * one release runs with another's shared library). CMakeLists.txt reads the
 * project version from the three numbers below: this file is its one source. */
#ifndef ROOTLESS_VERSION_H
#define ROOTLESS_VERSION_H

#ifdef __cplusplus
extern "C" {
#endif

#define ROOTLESS_VERSION_MAJOR 0
#define ROOTLESS_VERSION_MINOR 1
#define ROOTLESS_VERSION_PATCH 0

/* MAJOR * 10000 + MINOR * 100 + PATCH, for #if tests. */
#define ROOTLESS_VERSION_NUMBER \
  (ROOTLESS_VERSION_MAJOR * 10000 + ROOTLESS_VERSION_MINOR * 100 + ROOTLESS_VERSION_PATCH)

/* The version string of the library linked at run time, "MAJOR.MINOR.PATCH";
 * static storage, never NULL. */
const char *rr_version(void);

/* The version number of the library linked at run time (as
 * ROOTLESS_VERSION_NUMBER). */
int rr_version_number(void);

#ifdef __cplusplus
}
#endif
#endif
