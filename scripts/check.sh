#!/usr/bin/env bash
# The second tier of the tests, after scripts/test.sh (the Release suite): the whole suite
# again in the sanitizer build (build-sanitize/, CMakePresets.json "sanitize":
# AddressSanitizer and UndefinedBehaviorSanitizer on every target, assert() on, -O1), where
# any report fails the test it comes from; then a short run of each libFuzzer harness
# (scripts/fuzz.sh 60: the scenario loader, the trace reader and the URDF loader, a minute
# each; `scripts/fuzz.sh` alone runs ten minutes each). About half an hour on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j "$(nproc)"
ctest --preset sanitize -j "$(nproc)"
scripts/fuzz.sh 60
