#!/usr/bin/env bash
# The test suite on a fresh Debian bookworm machine: set up, build, run ctest (Release,
# the whole suite); then the unit tests once more in a Debug build (build-debug/), where
# assert() is on: the libraries and unit tests that need neither the simulator nor the
# program (ctest label "unit"), so that the second build stays a fraction of the first
# (no Simbody, Ceres or CGAL-heavy program to compile, no simulation at -O0).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
cmake -S . -B build-debug -DCMAKE_BUILD_TYPE=Debug -DPIVOTAL_BUILD_BENCH=OFF >/dev/null
cmake --build build-debug -j "$(nproc)" --target pivotal_unit_tests
ctest --test-dir build-debug --output-on-failure -j "$(nproc)" -L unit
