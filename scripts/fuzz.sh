#!/usr/bin/env bash
# libFuzzer on the three input readers (issue 14): the scenario loader, the trace reader
# and the URDF loader, each for SECONDS (default 600; CI runs 60), seeded from the tests'
# own inputs. Builds its own configuration with Debian's clang into build-fuzz/ (models
# and the harnesses only, ASan + UBSan on). Prints each target's executions; exits 1 if
# any target found a crash, a leak, a timeout or a broken invariant (fuzz/invariant.h),
# leaving the input in build-fuzz/artifacts/ (make it a regression test).
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
scripts/setup.sh
cmake -S . -B build-fuzz -DPIVOTAL_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target fuzz_scenario fuzz_trace fuzz_urdf

# Seeds: every scenario, reference and robot description the tests use, and the head of
# each trace (a few rows: the reader's paths are all in the header and the first lines).
corpus=build-fuzz/corpus
mkdir -p "$corpus"/{scenario,trace,urdf} build-fuzz/artifacts
cp models/scenarios/*.yaml tests/data/family/*.yaml "$corpus/scenario/"
for f in tests/data/*.yaml; do cp "$f" "$corpus/scenario/"; done
for f in tests/data/*.csv; do head -n 12 "$f" > "$corpus/trace/$(basename "$f")"; done
cp models/robots/*.urdf fuzz/seeds/urdf/*.urdf "$corpus/urdf/"
# A dictionary of the scenario's keys, so that mutations reach past the unknown-key check.
grep -ohE '^[[:space:]]*[a-z_]+:' models/scenarios/paper.yaml | tr -d ' ' | sort -u | sed 's/.*/"&"/' > build-fuzz/scenario.dict

status=0
for target in scenario trace urdf; do
  dict=()
  [ "$target" = scenario ] && dict=(-dict=build-fuzz/scenario.dict)
  # The longest input tried: a scenario or a trace's head is a few kB; a robot description
  # up to the built-in one (40 kB).
  max_len=16384
  [ "$target" = urdf ] && max_len=65536
  log="build-fuzz/fuzz_$target.log"
  if ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1 \
     "build-fuzz/fuzz/fuzz_$target" "$corpus/$target" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$target-" \
       >"$log" 2>&1; then
    verdict="nothing found"
  else
    verdict="FOUND SOMETHING (see $log and build-fuzz/artifacts/)"
    status=1
  fi
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  echo "fuzz: $target: $runs executions in ${seconds} s, $(ls "$corpus/$target" | wc -l) inputs in the corpus; $verdict"
done
exit $status
