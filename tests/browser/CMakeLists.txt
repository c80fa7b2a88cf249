# The reports in a real browser: run.sh makes one report of every kind with the pivotal
# program, then report_browser_test.mjs opens each in headless Chromium (DevTools Protocol
# over a pipe, no npm packages) with the network off, once with WebGL in software and once
# without it: every plot and the replay drew, the cursors follow the time, nothing threw.
# Skipped (exit 77) without Chromium or Node.js; screenshots in build/browser-screenshots/.
find_program(PIVOTAL_NODE NAMES node nodejs)
add_test(NAME report_browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:pivotal> ${CMAKE_BINARY_DIR}/browser-screenshots
          ${PIVOTAL_NODE} ${CMAKE_CURRENT_BINARY_DIR}/work)
# COST: ctest -j starts the costliest tests first; on a fresh build (no timings yet) this
# one, a minute long, would otherwise start last and run alone at the end.
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "browser;slow" COST 60)
