#!/usr/bin/env bash
# The README's test command, on a fresh Debian bookworm machine: set up (the Debian
# packages), configure and build in Release (build/), then run the whole suite with ctest.
# Its inner loop, seconds long, is `ctest --test-dir build -L unit`; the second tier (the
# sanitizer build and suite, the fuzzing) is scripts/check.sh, and CI runs both (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
