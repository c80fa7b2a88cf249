# pivotal::reports: what people read — summary.json, CSV and the self-contained HTML
# report (our page template, the run's data as JSON, pinned uPlot and three.js inlined).

# The front-end libraries come from the npm registry, pinned by web/package-lock.json,
# installed into the build tree (never the source tree) and linked into the library.
find_program(PIVOTAL_NPM npm REQUIRED)
set(web_build ${CMAKE_CURRENT_BINARY_DIR}/web)
file(MAKE_DIRECTORY ${web_build})
file(SHA256 ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json lock_hash)
set(stamp ${web_build}/.installed-${lock_hash})
if(NOT EXISTS ${stamp})
  message(STATUS "Installing the report's front-end libraries (npm ci, pinned by package-lock.json)")
  configure_file(web/package.json ${web_build}/package.json COPYONLY)
  configure_file(web/package-lock.json ${web_build}/package-lock.json COPYONLY)
  execute_process(COMMAND ${PIVOTAL_NPM} ci --ignore-scripts --no-audit --no-fund
    WORKING_DIRECTORY ${web_build} RESULT_VARIABLE npm_rc OUTPUT_QUIET)
  if(NOT npm_rc EQUAL 0)
    message(FATAL_ERROR "npm ci failed (${npm_rc}) in ${web_build}: the report's libraries could not be installed")
  endif()
  file(GLOB old_stamps ${web_build}/.installed-*)
  if(old_stamps)
    file(REMOVE ${old_stamps})
  endif()
  file(TOUCH ${stamp})
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS web/package-lock.json)

pivotal_library(reports SOURCES src/report.cpp src/plan_report.cpp src/margins_report.cpp src/identify_report.cpp
                 src/simulate_report.cpp src/run_report.cpp src/validate_report.cpp src/replay.cpp)
target_link_libraries(pivotal_reports PUBLIC pivotal::models pivotal::analysis pivotal::estimation nlohmann_json::nlohmann_json)
target_compile_definitions(pivotal_reports PRIVATE PIVOTAL_VERSION="${PROJECT_VERSION}")
pivotal_embed(pivotal_reports pivotal_web_template ${CMAKE_CURRENT_SOURCE_DIR}/web/template.html)
pivotal_embed(pivotal_reports pivotal_web_app ${CMAKE_CURRENT_SOURCE_DIR}/web/pivotal.js)
pivotal_embed(pivotal_reports pivotal_web_uplot_js ${web_build}/node_modules/uplot/dist/uPlot.iife.min.js)
pivotal_embed(pivotal_reports pivotal_web_uplot_css ${web_build}/node_modules/uplot/dist/uPlot.min.css)
pivotal_embed(pivotal_reports pivotal_web_three_js ${web_build}/node_modules/three/build/three.min.js)
