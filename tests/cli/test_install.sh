#!/usr/bin/env bash
# test_install.sh: `cmake --install` into a fresh prefix, then a small C
# program that creates a model builds and runs against it both ways the
# README gives: CMake's find_package(rootless) and `pkg-config --static`.
# ROOTLESS_BIN's directory is the build tree to install.
source "$(dirname "$0")/lib.sh"
BUILD=$(dirname "$ROOTLESS")
PREFIX="$WORK/prefix"
CHECKS=$((CHECKS + 1))
cmake --install "$BUILD" --prefix "$PREFIX" >"$WORK/install.log" 2>&1 || fail "cmake --install: $(tail -5 "$WORK/install.log")"
mkdir -p "$WORK/consumer"
cat >"$WORK/consumer/main.c" <<'C'
#include <stdio.h>
#include "rootless/dynamics.h"
int main(void) {
  char err[256];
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
find_package(rootless REQUIRED)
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
export PKG_CONFIG_PATH="$PREFIX/lib/pkgconfig:$(dirname "$(find "$PREFIX" -name rootless.pc | head -1)")"
if cc "$WORK/consumer/main.c" -o "$WORK/pc" $(pkg-config --static --cflags --libs rootless) >"$WORK/pc.log" 2>&1; then
  "$WORK/pc" | grep -q "^joints 8$" || fail "the pkg-config consumer did not run"
else
  fail "pkg-config --static --libs rootless: $(head -5 "$WORK/pc.log")"
fi
finish
