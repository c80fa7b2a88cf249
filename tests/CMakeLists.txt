include(GoogleTest)

add_library(pivotal_test_support STATIC support.cpp synthetic.cpp degrade.cpp)
target_link_libraries(pivotal_test_support PUBLIC pivotal::models PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pivotal_test_support PRIVATE
  PIVOTAL_EXE="$<TARGET_FILE:pivotal>"
  PIVOTAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pivotal_warnings(pivotal_test_support)

# pivotal_test(name [CLI] [UNIT] LIBS...): a GoogleTest suite linking only LIBS (and the
# test support). CLI: it runs the `pivotal` program (built first). UNIT: a unit test, fast
# and without the simulator or the program, also run in the Debug build (label "unit":
# scripts/test.sh builds them in build-debug/ and runs `ctest -L unit` there).
set(PIVOTAL_UNIT_TESTS "")
function(pivotal_test name)
  cmake_parse_arguments(ARG "CLI;UNIT" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_UNPARSED_ARGUMENTS} pivotal_test_support GTest::gtest_main)
  pivotal_warnings(${name})
  if(ARG_CLI)
    add_dependencies(${name} pivotal)
  endif()
  if(ARG_UNIT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
    set(PIVOTAL_UNIT_TESTS ${PIVOTAL_UNIT_TESTS} ${name} PARENT_SCOPE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
  endif()
endfunction()

pivotal_test(scenario_test UNIT pivotal::models)
pivotal_test(trace_test UNIT pivotal::models)
pivotal_test(planner_test UNIT pivotal::analysis)  # the planner (models) and its checks (analysis)
pivotal_test(contact_test UNIT pivotal::analysis)
pivotal_test(motion_test UNIT pivotal::analysis)
pivotal_test(report_test pivotal::reports)
pivotal_test(balance_test UNIT pivotal::analysis)
pivotal_test(support_test UNIT pivotal::analysis)
pivotal_test(statics_test UNIT pivotal::analysis)
pivotal_test(paper_figures_test UNIT pivotal::analysis)
pivotal_test(margins_test CLI pivotal::analysis nlohmann_json::nlohmann_json)
pivotal_test(streaming_test CLI pivotal::reports pivotal::estimation pivotal::analysis nlohmann_json::nlohmann_json)
pivotal_test(sweep_test CLI nlohmann_json::nlohmann_json)
pivotal_test(simulate_checks_test UNIT pivotal::analysis)
pivotal_test(identify_test CLI pivotal::estimation nlohmann_json::nlohmann_json)
pivotal_test(control_test UNIT pivotal::control)
pivotal_test(invariants_test UNIT pivotal::analysis pivotal::control)
pivotal_test(robot_profile_test CLI pivotal::models)
pivotal_test(scenario_keys_test CLI pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(sim_box_test pivotal::sim)
pivotal_test(sim_robot_test pivotal::sim pivotal::analysis)
# An internal part of the plant (the IK's CoM Jacobian): its headers are sim/src's, and it
# compiles Simbody's headers as pivotal_sim does (sim/CMakeLists.txt: C++17, -UNDEBUG).
find_package(Simbody 3.7 REQUIRED CONFIG)
pivotal_test(sim_ik_test pivotal::sim SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(sim_ik_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(sim_ik_test SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
set_target_properties(sim_ik_test PROPERTIES CXX_STANDARD 17)
target_compile_options(sim_ik_test PRIVATE -UNDEBUG -Wno-array-bounds)
pivotal_test(sim_high_gain_test pivotal::sim pivotal::cvode SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(sim_high_gain_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(sim_high_gain_test SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
set_target_properties(sim_high_gain_test PROPERTIES CXX_STANDARD 17)
target_compile_options(sim_high_gain_test PRIVATE -UNDEBUG -Wno-array-bounds)
pivotal_test(sim_equations_test pivotal::sim SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(sim_equations_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(sim_equations_test SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
set_target_properties(sim_equations_test PROPERTIES CXX_STANDARD 17)
target_compile_options(sim_equations_test PRIVATE -UNDEBUG -Wno-array-bounds)
pivotal_test(cli_test CLI pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(output_set_test CLI pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(degrade_test CLI pivotal::models)
pivotal_test(validate_test UNIT pivotal::analysis)

# The unit tests, for the Debug build: cmake --build build-debug --target pivotal_unit_tests
add_custom_target(pivotal_unit_tests DEPENDS ${PIVOTAL_UNIT_TESTS})

# Issue 9's acceptance on the family of simulated boxes: one ctest per box (its simulation,
# then four identifications), then the aggregate over all eight (coverage, what is reported).
add_executable(family_test family_test.cpp)
target_link_libraries(family_test PRIVATE pivotal::models pivotal_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(family_test PRIVATE PIVOTAL_FAMILY_WORK="${CMAKE_CURRENT_BINARY_DIR}/family-work")
pivotal_warnings(family_test)
add_dependencies(family_test pivotal)
set(_family_boxes box_01 box_02 box_03 box_04 box_05 box_06 box_07 box_08)
foreach(box IN LISTS _family_boxes)
  add_test(NAME Family.${box} COMMAND family_test --gtest_filter=Family/Box.SimulateThenIdentify/${box})
  set_tests_properties(Family.${box} PROPERTIES LABELS "family;slow" FIXTURES_SETUP family_scores TIMEOUT 300)
endforeach()
add_test(NAME Family.Aggregate COMMAND family_test --gtest_filter=FamilyAggregate.*)
set_tests_properties(Family.Aggregate PROPERTIES LABELS "family" FIXTURES_REQUIRED family_scores)

# The exported package: install, then find_package(pivotal) from another project.
add_test(NAME Package.FindPackageConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
# A user who only analyses logs: find_package(pivotal COMPONENTS analysis) with Simbody,
# SUNDIALS and Ceres hidden from CMake, and no SimTK, CVODE or Ceres in its NEEDED entries.
find_program(PIVOTAL_READELF NAMES readelf REQUIRED)
add_test(NAME Package.AnalysisOnlyConsumer
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/analysis_only
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-analysis-work -DREADELF=${PIVOTAL_READELF}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_analysis_only.cmake)
# Both consumers install the build tree: not at the same time.
set_tests_properties(Package.FindPackageConsumer Package.AnalysisOnlyConsumer PROPERTIES RESOURCE_LOCK pivotal_install)
# control_test runs the controllers against a fake plant: no simulator on its link line.
# (The balance law computes p_s with pivotal::analysis's equations, so the analysis and its
# CGAL/GMP come along.)
add_test(NAME Link.ControlTestHasNoSimulator
  COMMAND ${CMAKE_COMMAND} -DLINK_TXT=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/control_test.dir/link.txt
          -DREQUIRED=libpivotal_control -DFORBIDDEN=SimTK|pivotal_cvode|sundials|ceres|glog|pivotal_sim|pivotal_estimation
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_line_check.cmake)
# margins_test links the analysis and nothing of the simulation or the estimation.
add_test(NAME Link.MarginsTestHasNoSimulationOrEstimation
  COMMAND ${CMAKE_COMMAND} -DLINK_TXT=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/margins_test.dir/link.txt
          -DREQUIRED=libpivotal_analysis -DFORBIDDEN=SimTK|pivotal_cvode|sundials|ceres|glog|pivotal_sim|pivotal_estimation
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_line_check.cmake)

# The regression reference: this build's paper run against the checked-in one.
add_test(NAME Regression.PaperRun
  COMMAND ${CMAKE_COMMAND} -DPIVOTAL=$<TARGET_FILE:pivotal> -DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/data/paper_regression.yaml
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/regression-work -P ${CMAKE_CURRENT_SOURCE_DIR}/regression.cmake)
set_tests_properties(Regression.PaperRun PROPERTIES LABELS "slow" TIMEOUT 300)

add_executable(synthetic_log synthetic_log.cpp)
target_link_libraries(synthetic_log PRIVATE pivotal_test_support)
pivotal_warnings(synthetic_log)

add_executable(degrade_log degrade_log.cpp)
target_link_libraries(degrade_log PRIVATE pivotal_test_support)
pivotal_warnings(degrade_log)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cvode/CMakeLists.txt AND TARGET pivotal_cvode)
  add_subdirectory(cvode)
endif()

# The reports in a real browser (Debian chromium, headless): tests/browser/README.md.
add_subdirectory(browser)
