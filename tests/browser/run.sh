#!/usr/bin/env bash
# The reports in a real browser (ctest report_browser): makes one report of every kind with
# the built pivotal program, then opens them all in headless Chromium twice, with WebGL (in
# software) and without it (report_browser_test.mjs says what is checked).
#
#   run.sh PIVOTAL_EXE SCREENSHOT_DIR [NODE] [WORK_DIR]
#
# Exit 0: every report of every kind was made and passed in both modes; 1: something
# failed; 77: skipped, no Chromium or no Node.js (ctest SKIP_RETURN_CODE).
set -uo pipefail

exe=${1:?usage: run.sh PIVOTAL_EXE SCREENSHOT_DIR [NODE] [WORK_DIR]}
shots=${2:?usage: run.sh PIVOTAL_EXE SCREENSHOT_DIR [NODE] [WORK_DIR]}
node=${3:-node}
work=${4:-${TMPDIR:-/tmp}/pivotal-browser-test}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# Making one report must not hang the test: the run takes about 15 s, the simulation 10 s.
REPORT_TIMEOUT_S=180

# Skips first, before the reports are made. The same search as the node script's.
chromium=${CHROMIUM:-}
if [ -z "$chromium" ]; then
  for c in /usr/lib/chromium/chromium chromium chromium-browser google-chrome google-chrome-stable; do
    if command -v "$c" >/dev/null 2>&1; then chromium=$(command -v "$c"); break; fi
  done
fi
if [ -z "$chromium" ] || [ ! -x "$chromium" ]; then
  echo "SKIP: no Chromium found (install Debian's chromium, scripts/setup.sh, or set CHROMIUM=/path/to/chromium)"
  exit 77
fi
if ! command -v "$node" >/dev/null 2>&1; then
  echo "SKIP: no Node.js ('$node' not found; CMake's find_program(PIVOTAL_NODE node) found none)"
  exit 77
fi
if [ ! -x "$exe" ]; then
  echo "FAIL: no pivotal program at $exe"
  exit 1
fi

rm -rf "$work"
mkdir -p "$work" "$shots"
rm -f "$shots"/*.png

# make KIND ARGS...: pivotal ARGS... --out WORK/KIND. Exit 0 or 1 both make a report (a
# report of a failed check is still a report); 2 (bad input, or "not implemented"), 3
# (numerical failure), a timeout or no report.html is a report not made.
kinds=()
missing=()
make_report() {
  local kind=$1; shift
  local out=$work/$kind log=$work/$kind.log rc t0=$SECONDS
  kinds+=("$kind")
  timeout "$REPORT_TIMEOUT_S" "$exe" "$@" --out "$out" >"$log" 2>&1
  rc=$?
  local why=""
  if [ "$rc" -eq 124 ]; then why="timed out after ${REPORT_TIMEOUT_S} s"
  elif [ "$rc" -eq 2 ] && grep -qi "not implemented" "$log"; then why="pivotal $1 is not implemented (exit 2)"
  elif [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then why="pivotal $1 exited $rc"
  elif [ ! -s "$out/report.html" ]; then why="pivotal $1 exited $rc but wrote no $out/report.html"
  fi
  if [ -n "$why" ]; then
    missing+=("$kind")
    echo "FAIL $kind: no report to test: $why; its output ($log) ends:"
    tail -n 5 "$log" | sed 's/^/    | /'
  else
    echo "made $kind report ($((SECONDS - t0)) s, pivotal exit $rc): $out/report.html"
  fi
}
# needs KIND FILE: FILE (made by an earlier command) exists, else KIND is a report not made.
needs() {
  if [ -s "$2" ]; then return 0; fi
  kinds+=("$1"); missing+=("$1")
  echo "FAIL $1: no report to test: it needs $2, which an earlier command did not write"
  return 1
}

make_report run run
make_report plan plan paper
make_report simulate simulate paper
# The high-gain plant's page: its label and the implied joint torques' plot and table.
printf 'version: 1\nname: paper-high-gain\nsimulation: {plant: high-gain}\n' >"$work/high-gain.yaml"
make_report simulate-high-gain simulate "$work/high-gain.yaml"
needs margins "$work/run/trace.csv" && make_report margins margins "$work/run/trace.csv"
needs identify "$work/run/trace.csv" && make_report identify identify "$work/run/trace.csv"
needs validate "$work/run/trace.csv" && needs validate "$work/simulate/trace.csv" &&
  make_report validate validate "$work/run/trace.csv" --reference "$work/simulate/trace.csv"

# Every kind goes to the browser, made or not: a missing one fails in each mode too
# ("no report at ..."), so that each mode's count covers all seven.
reports=()
for k in run plan simulate simulate-high-gain margins identify validate; do reports+=("$k=$work/$k/report.html"); done

passed=0 failed=0 rcs=()
for mode in webgl nowebgl; do
  p=0 f=0
  "$node" "$here/report_browser_test.mjs" --mode "$mode" --screenshots "$shots" --chromium "$chromium" \
    "${reports[@]}" | tee "$work/browser-$mode.log"
  rc=${PIPESTATUS[0]}
  rcs+=("$mode exit $rc")
  if [ "$rc" -eq 77 ]; then echo "SKIP: $(grep '^SKIP' "$work/browser-$mode.log" | head -n 1)"; exit 77; fi
  line=$(grep -E "^$mode: [0-9]+ passed, [0-9]+ failed$" "$work/browser-$mode.log" | tail -n 1)
  if [ -n "$line" ]; then
    p=${line#*: }; p=${p%% passed*}
    f=${line##*, }; f=${f%% failed}
    passed=$((passed + p)); failed=$((failed + f))
  fi
  # A mode that ended without its summary (crash, timeout) or with a failure still counts.
  if [ "$rc" -ne 0 ] && { [ -z "$line" ] || [ "$f" -eq 0 ]; }; then failed=$((failed + 1)); fi
done

echo "screenshots: $shots"
note=""
[ ${#missing[@]} -gt 0 ] && note="; reports not made: ${missing[*]}"
echo "report_browser: $passed passed, $failed failed (${rcs[*]}$note)"
[ "$failed" -eq 0 ] && [ ${#missing[@]} -eq 0 ] && exit 0
exit 1
