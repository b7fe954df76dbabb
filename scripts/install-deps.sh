#!/bin/sh
# install-deps.sh: the Debian 12 packages rootless builds, tests and
# benchmarks with. Run as root (or with sudo). Safe to run again.
set -eu
export DEBIAN_FRONTEND=noninteractive
# packages, one concern per line
PACKAGES="
  cmake make gcc pkg-config
  help2man
  libsundials-dev
  libfyaml-dev
  libnlopt-dev
  libcmocka-dev
  libmujoco-dev
  gnuplot-nox
  chromium
  libpng-dev
  libsqlite3-dev
  libopenmpi-dev openmpi-bin
  coinor-libipopt-dev libcjson-dev
  python3-cffi python3-numpy python3-pytest python3-matplotlib
  clang libclang-rt-14-dev libomp-14-dev clang-tidy cppcheck valgrind
"
if [ "$(id -u)" != 0 ]; then
  echo "install-deps.sh: run as root (sudo $0)" >&2
  exit 2
fi
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends $PACKAGES >/dev/null
echo "install-deps.sh: installed:$(echo $PACKAGES | tr -s ' \n' ' ')"
