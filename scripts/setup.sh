#!/usr/bin/env bash
# Installs the Debian bookworm packages Pivotal builds with. Idempotent: it runs
# apt-get (update once, then install) only when something is missing.
set -euo pipefail

packages=(
  cmake g++ make
  libeigen3-dev libsimbody-dev libsundials-dev libceres-dev libcgal-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev liburdfdom-dev libconsole-bridge-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium  # tests/browser opens the reports in it, headless (its fonts come with it)
  clang-14 libclang-rt-14-dev  # fuzz/: libFuzzer and its sanitizer runtimes (scripts/fuzz.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm installs the report's pinned front-end libraries; any Node.js with npm will do,
# Debian's if the machine has none.
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
echo "setup: done"
