#!/usr/bin/env bash
# The test suite on a fresh Debian bookworm machine: set up, build, run ctest (Release,
# the whole suite); then the whole suite again in the sanitizer build (build-sanitize/,
# CMakePresets.json "sanitize": AddressSanitizer and UndefinedBehaviorSanitizer on every
# target, assert() on, -O1), where any report fails the test it comes from; then a short
# run of each libFuzzer harness (scripts/fuzz.sh 60: the scenario loader, the trace reader
# and the URDF loader, a minute each; `scripts/fuzz.sh` alone runs ten minutes each).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j "$(nproc)"
ctest --preset sanitize -j "$(nproc)"
scripts/fuzz.sh 60
