#!/usr/bin/env bash
# Benchmarks (not part of the test suite): builds, then runs each Google Benchmark binary,
# then the MuJoCo side-by-side (bench/README.md), installing Debian's libmujoco-dev for it
# when missing, then the log commands' peak memory against the log's length.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! dpkg-query -W -f='${Status}' libmujoco-dev 2>/dev/null | grep -q "install ok installed"; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "bench: installing libmujoco-dev (the MuJoCo side-by-side)"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq libmujoco-dev >/dev/null
fi
scripts/build.sh
for b in build/bench/bench_*; do
  case "$(basename "$b")" in bench_mujoco | bench_memory) continue ;; esac
  [ -x "$b" ] && "$b" --benchmark_counters_tabular=true "$@"
done
# Three interleaved rounds: Pivotal's paper run, then MuJoCo's matched scene.
build/bench/bench_mujoco 3
# Peak memory of the log commands at 72 k, 720 k and 7.2 M rows (2.2 GB of temporary logs).
build/bench/bench_memory build/app/pivotal
