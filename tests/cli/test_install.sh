#!/usr/bin/env bash
# test_install.sh: `cmake --install` into a fresh prefix, then a small C
# program that creates a model builds and runs against it both ways the
# README gives: CMake's find_package(rootless 0.1) and pkg-config, plain and
# --static. The installed documents, problems and man page are there, and
# the version is one truth (version.h, rr_version(), the CMake version file,
# the .pc, CITATION.cff, rootless --version).
# ROOTLESS_BIN's directory is the build tree to install.
source "$(dirname "$0")/lib.sh"
BUILD=$(dirname "$ROOTLESS")
PREFIX="$WORK/prefix"
CHECKS=$((CHECKS + 1))
cmake --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$WORK/install.log")"
mkdir -p "$WORK/consumer"
cat >"$WORK/consumer/main.c" <<'C'
#include <stdio.h>
#include <string.h>
#include "rootless/dynamics.h"
#include "rootless/version.h"
#define STR_(x) #x
#define STR(x) STR_(x)
int main(void) {
  char err[256];
  const char *compiled = STR(ROOTLESS_VERSION_MAJOR) "." STR(ROOTLESS_VERSION_MINOR) "." STR(ROOTLESS_VERSION_PATCH);
  if (strcmp(rr_version(), compiled) || rr_version_number() != ROOTLESS_VERSION_NUMBER) {
    fprintf(stderr, "rr_version %s, header %s\n", rr_version(), compiled);
    return 1;
  }
  printf("version %s\n", rr_version());
  rr_ModelDef def = rr_default_model_def();
  rr_Model *m = rr_model_create(&def, err, sizeof err);
  if (!m) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  printf("joints %d\n", rr_model_njoints(m));
  rr_model_destroy(m);
  return 0;
}
C
cat >"$WORK/consumer/CMakeLists.txt" <<'C'
cmake_minimum_required(VERSION 3.16)
project(consumer C)
find_package(rootless 0.1 REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE rootless::rootless)
C
CHECKS=$((CHECKS + 1))
if cmake -S "$WORK/consumer" -B "$WORK/consumer/b" -DCMAKE_PREFIX_PATH="$PREFIX" >"$WORK/cm.log" 2>&1 &&
  cmake --build "$WORK/consumer/b" >>"$WORK/cm.log" 2>&1; then
  "$WORK/consumer/b/consumer" | grep -q "^joints 8$" || fail "the find_package consumer did not run"
else
  fail "find_package(rootless): $(grep -iE 'error|not found' "$WORK/cm.log" | head -5)"
fi
CHECKS=$((CHECKS + 1))
version=$("$ROOTLESS" --version | awk '{ print $2 }')
grep -q "^version $version\$" <("$WORK/consumer/b/consumer") || fail "rr_version() is not rootless --version ($version)"
grep -q "^version: $version\$" "$SRC/CITATION.cff" || fail "CITATION.cff's version is not $version"
CHECKS=$((CHECKS + 1))
cat >"$WORK/consumer/CMakeLists.txt" <<'C'
cmake_minimum_required(VERSION 3.16)
project(consumer C)
find_package(rootless 9.0 QUIET)
if(rootless_FOUND)
  message(FATAL_ERROR "find_package(rootless 9.0) accepted version ${rootless_VERSION}")
endif()
C
cmake -S "$WORK/consumer" -B "$WORK/consumer/b9" -DCMAKE_PREFIX_PATH="$PREFIX" >"$WORK/cm9.log" 2>&1 ||
  fail "find_package(rootless 9.0) was not refused: $(grep -i 'error' "$WORK/cm9.log" | head -3)"
CHECKS=$((CHECKS + 1))
for f in share/doc/rootless/README.md share/doc/rootless/LICENSE share/doc/rootless/CITATION.cff \
  share/doc/rootless/docs/MODEL.md share/rootless/problems/turn.yaml share/man/man1/rootless.1; do
  [ -s "$PREFIX/$f" ] || fail "cmake --install did not install $f"
done
grep -q "^\.SH \"COMMAND: PLAN\"" "$PREFIX/share/man/man1/rootless.1" || fail "rootless.1 has no plan section"
CHECKS=$((CHECKS + 1))
export PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig:$(dirname "$(find "$PREFIX" -name rootless.pc | head -1)")"
if cc "$WORK/consumer/main.c" -o "$WORK/pc" $(pkg-config --static --cflags --libs rootless) >"$WORK/pc.log" 2>&1; then
  "$WORK/pc" | grep -q "^joints 8$" || fail "the pkg-config consumer did not run"
else
  fail "pkg-config --static --libs rootless: $(head -5 "$WORK/pc.log")"
fi
CHECKS=$((CHECKS + 1))
if cc "$WORK/consumer/main.c" -o "$WORK/pc-plain" $(pkg-config --cflags --libs rootless) >"$WORK/pc-plain.log" 2>&1; then
  "$WORK/pc-plain" | grep -q "^joints 8$" || fail "the plain pkg-config consumer did not run"
else
  fail "pkg-config --libs rootless: $(head -5 "$WORK/pc-plain.log")"
fi
finish
