include(GoogleTest)

add_library(pivotal_test_support STATIC support.cpp synthetic.cpp degrade.cpp)
target_link_libraries(pivotal_test_support PUBLIC pivotal::models PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pivotal_test_support PRIVATE
  PIVOTAL_EXE="$<TARGET_FILE:pivotal>"
  PIVOTAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pivotal_warnings(pivotal_test_support)

# pivotal_test(name [CLI] [UNIT] [SIM] LIBS...): a GoogleTest suite linking only LIBS (and
# the test support). CLI: it runs the `pivotal` program (built first). The labels say what
# a suite does, so that `ctest -L` picks a tier:
#   unit     fast (each test well under a second), without the simulator or the program:
#            `ctest --test-dir build -L unit` is the seconds-long inner loop;
#   sim      it runs the simulator, in the process or through the program;
#   family   the family of boxes (tests/data/family);
#   browser  the reports in headless Chromium;
#   slow     the tests that take more than 5 s on the project's 2-core machine, named in
#            slow_tests.cmake (with their measured times) and labelled after discovery.
set(PIVOTAL_UNIT_TESTS "")
# PAPER: its tests read the paper's simulation (testing::paper_simulation), run once per
# ctest run by the PaperSimulation fixture.
set(PIVOTAL_PAPER_SIMULATION_DIR ${CMAKE_CURRENT_BINARY_DIR}/paper-simulation)
function(pivotal_test name)
  cmake_parse_arguments(ARG "CLI;UNIT;SIM;PAPER" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_UNPARSED_ARGUMENTS} pivotal_test_support GTest::gtest_main)
  pivotal_warnings(${name})
  if(ARG_CLI)
    add_dependencies(${name} pivotal)
  endif()
  set(labels "")
  if(ARG_UNIT)
    list(APPEND labels unit)
    set(PIVOTAL_UNIT_TESTS ${PIVOTAL_UNIT_TESTS} ${name} PARENT_SCOPE)
  endif()
  if(ARG_SIM)
    list(APPEND labels sim)
  endif()
  set(props "")
  if(labels)
    list(APPEND props LABELS "${labels}")
  endif()
  if(ARG_PAPER)
    list(APPEND props FIXTURES_REQUIRED paper_simulation ENVIRONMENT PIVOTAL_PAPER_SIMULATION=${PIVOTAL_PAPER_SIMULATION_DIR})
  endif()
  if(props)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES ${props})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
  endif()
endfunction()

pivotal_test(scenario_test UNIT pivotal::models)
pivotal_test(trace_test UNIT pivotal::models)
pivotal_test(trace_schema_test UNIT pivotal::models)
pivotal_test(trace_segments_test UNIT pivotal::models)
pivotal_test(planner_test UNIT pivotal::analysis)  # the planner (models) and its checks (analysis)
pivotal_test(preflight_test CLI UNIT pivotal::analysis nlohmann_json::nlohmann_json)
pivotal_test(contact_test UNIT pivotal::analysis)
pivotal_test(motion_test UNIT pivotal::analysis)
pivotal_test(report_test pivotal::reports)
pivotal_test(balance_test UNIT pivotal::analysis)
pivotal_test(support_test UNIT pivotal::analysis)
pivotal_test(statics_test UNIT pivotal::analysis)
pivotal_test(paper_figures_test UNIT pivotal::analysis)
pivotal_test(margins_test CLI SIM PAPER pivotal::analysis nlohmann_json::nlohmann_json)
pivotal_test(streaming_test CLI pivotal::reports pivotal::estimation pivotal::analysis nlohmann_json::nlohmann_json)
pivotal_test(sweep_test CLI SIM nlohmann_json::nlohmann_json)
pivotal_test(simulate_checks_test UNIT pivotal::analysis)
pivotal_test(identify_test CLI pivotal::estimation nlohmann_json::nlohmann_json)
pivotal_test(control_test UNIT pivotal::control)
pivotal_test(control_laws_test UNIT pivotal::control)
pivotal_test(invariants_test UNIT pivotal::analysis pivotal::control)
pivotal_test(robot_profile_test CLI pivotal::models)
pivotal_test(scenario_keys_test CLI SIM pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(sim_box_test SIM pivotal::sim)
# The plant's sensor model, trace recorder and fall detector (sim/src headers without
# Simbody types), each on its own.
pivotal_test(sim_sensors_test UNIT pivotal::sim)
target_include_directories(sim_sensors_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
pivotal_test(sim_robot_test SIM pivotal::sim pivotal::analysis)
# An internal part of the plant (the IK's CoM Jacobian): its headers are sim/src's, and it
# compiles Simbody's headers as pivotal_sim does (sim/CMakeLists.txt: C++17, -UNDEBUG).
find_package(Simbody 3.7 REQUIRED CONFIG)
pivotal_test(sim_ik_loop_test SIM pivotal::sim pivotal::analysis)
pivotal_test(closed_loop_family_test CLI SIM pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(sim_ik_test SIM pivotal::sim SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(sim_ik_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(sim_ik_test SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
set_target_properties(sim_ik_test PROPERTIES CXX_STANDARD 17)
target_compile_options(sim_ik_test PRIVATE -UNDEBUG -Wno-array-bounds)
pivotal_test(sim_high_gain_test SIM pivotal::sim pivotal::cvode SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(sim_high_gain_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(sim_high_gain_test SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
set_target_properties(sim_high_gain_test PROPERTIES CXX_STANDARD 17)
target_compile_options(sim_high_gain_test PRIVATE -UNDEBUG -Wno-array-bounds)
pivotal_test(sim_equations_test SIM pivotal::sim SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(sim_equations_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_include_directories(sim_equations_test SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
set_target_properties(sim_equations_test PROPERTIES CXX_STANDARD 17)
target_compile_options(sim_equations_test PRIVATE -UNDEBUG -Wno-array-bounds)
pivotal_test(cli_test CLI SIM PAPER pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(output_set_test CLI SIM pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(degrade_test CLI pivotal::models)
pivotal_test(validate_test UNIT pivotal::analysis)

# The unit tests alone: cmake --build build --target pivotal_unit_tests, then ctest -L unit.
add_custom_target(pivotal_unit_tests DEPENDS ${PIVOTAL_UNIT_TESTS})
# The slow label, set on the discovered tests it names (after their discovery files).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/slow_tests.cmake)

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
  set_tests_properties(Family.${box} PROPERTIES LABELS "family;sim" FIXTURES_SETUP family_scores TIMEOUT 300)
endforeach()
add_test(NAME Family.Aggregate COMMAND family_test --gtest_filter=FamilyAggregate.*)
set_tests_properties(Family.Aggregate PROPERTIES LABELS "family;sim" FIXTURES_REQUIRED family_scores)

# The exported package: installed once (the Package.Install fixture), then found from
# projects outside Pivotal: every component together, and each component alone with only
# its own third-party packages visible to CMake, its NEEDED entries read with readelf -d.
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer-prefix)
add_test(NAME Package.Install
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${_prefix} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install.cmake)
set_tests_properties(Package.Install PROPERTIES FIXTURES_SETUP pivotal_installed)
add_test(NAME Package.FindPackageConsumer
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(Package.FindPackageConsumer PROPERTIES FIXTURES_REQUIRED pivotal_installed LABELS slow)
find_program(PIVOTAL_READELF NAMES readelf REQUIRED)
# pivotal_component_consumer(component NEEDS <third-party packages it may see>
#   REQUIRED <regexes its NEEDED entries must match> FORBIDDEN <regex none may match>
#   [LINK_FORBIDDEN <regex its link line may not match>] [ARGS <the consumer's argument>]
#   [AS_NEEDED]): the third-party packages the component does not need are hidden.
set(_third_party CGAL Ceres Simbody SUNDIALS nlohmann_json)
function(pivotal_component_consumer component)
  cmake_parse_arguments(ARG "AS_NEEDED" "FORBIDDEN;LINK_FORBIDDEN;ARGS" "NEEDS;REQUIRED" ${ARGN})
  set(hide ${_third_party})
  if(ARG_NEEDS)
    list(REMOVE_ITEM hide ${ARG_NEEDS})
  endif()
  list(JOIN hide "|" hide)
  list(JOIN ARG_REQUIRED "|" required)
  if(ARG_AS_NEEDED)
    set(no_as_needed OFF)
  else()
    set(no_as_needed ON)
  endif()
  add_test(NAME Package.Consumer.${component}
    COMMAND ${CMAKE_COMMAND} -DPREFIX=${_prefix} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/component
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer-${component}-work -DCOMPONENT=${component} -DHIDE=${hide}
            -DREQUIRED=${required} -DFORBIDDEN=${ARG_FORBIDDEN} -DLINK_FORBIDDEN=${ARG_LINK_FORBIDDEN}
            -DNO_AS_NEEDED=${no_as_needed} -DREADELF=${PIVOTAL_READELF} -DARGS=${ARG_ARGS}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_component.cmake)
  set_tests_properties(Package.Consumer.${component} PROPERTIES FIXTURES_REQUIRED pivotal_installed)
  if(component STREQUAL "reports" OR component STREQUAL "estimation")  # 5.6-6.9 s: a consumer that builds the most
    set_tests_properties(Package.Consumer.${component} PROPERTIES LABELS slow)
  endif()
endfunction()
# Debian's Ceres is a static archive: a binary that links it needs its glog (and SuiteSparse).
# Linked --no-as-needed (every library on the link line becomes NEEDED), but for reports:
# its link line carries the estimation's archive and so Ceres for the identify page, whose
# objects a margins or plan report never pulls in; linked --as-needed (Debian's toolchain's
# default), its binary needs no Ceres, and its link line names no simulator.
set(_sim_libs "SimTK|pivotal_cvode|sundials|pivotal_sim")
pivotal_component_consumer(models REQUIRED yaml-cpp urdfdom FORBIDDEN "gmp|mpfr|ceres|glog|${_sim_libs}")
pivotal_component_consumer(mechanics REQUIRED yaml-cpp FORBIDDEN "gmp|mpfr|ceres|glog|${_sim_libs}")
pivotal_component_consumer(analysis NEEDS CGAL REQUIRED gmp FORBIDDEN "ceres|glog|${_sim_libs}")
pivotal_component_consumer(estimation NEEDS CGAL Ceres REQUIRED gmp glog FORBIDDEN "${_sim_libs}"
                           ARGS ${CMAKE_CURRENT_SOURCE_DIR}/data/paper_reference_trace.csv)
pivotal_component_consumer(control REQUIRED yaml-cpp FORBIDDEN "gmp|mpfr|ceres|glog|${_sim_libs}")
pivotal_component_consumer(sim NEEDS Simbody REQUIRED SimTKsimbody pivotal_cvode FORBIDDEN "gmp|mpfr|ceres|glog|sundials")
pivotal_component_consumer(reports NEEDS CGAL Ceres nlohmann_json AS_NEEDED REQUIRED gmp
                           FORBIDDEN "ceres|glog|${_sim_libs}" LINK_FORBIDDEN "${_sim_libs}")
# control_test runs the controllers against a fake plant: no simulator on its link line,
# and no geometry kernel either (the balance law's p_s comes from pivotal::mechanics).
add_test(NAME Link.ControlTestHasNoSimulator
  COMMAND ${CMAKE_COMMAND} -DLINK_TXT=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/control_test.dir/link.txt
          -DREQUIRED=libpivotal_control -DFORBIDDEN=SimTK|pivotal_cvode|sundials|ceres|glog|gmp|pivotal_sim|pivotal_estimation|pivotal_analysis
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_line_check.cmake)
# margins_test links the analysis and nothing of the simulation or the estimation.
add_test(NAME Link.MarginsTestHasNoSimulationOrEstimation
  COMMAND ${CMAKE_COMMAND} -DLINK_TXT=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/margins_test.dir/link.txt
          -DREQUIRED=libpivotal_analysis -DFORBIDDEN=SimTK|pivotal_cvode|sundials|ceres|glog|pivotal_sim|pivotal_estimation
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_line_check.cmake)

# The paper's simulation, once per ctest run, for the suites marked PAPER.
add_test(NAME PaperSimulation
  COMMAND ${CMAKE_COMMAND} -DPIVOTAL=$<TARGET_FILE:pivotal> -DDIR=${PIVOTAL_PAPER_SIMULATION_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/paper_simulation.cmake)
set_tests_properties(PaperSimulation PROPERTIES FIXTURES_SETUP paper_simulation LABELS sim COST 5)

# The regression reference: this build's paper run against the checked-in one.
add_test(NAME Regression.PaperRun
  COMMAND ${CMAKE_COMMAND} -DPIVOTAL=$<TARGET_FILE:pivotal> -DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/data/paper_regression.yaml
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/regression-work -P ${CMAKE_CURRENT_SOURCE_DIR}/regression.cmake)
set_tests_properties(Regression.PaperRun PROPERTIES LABELS "sim" TIMEOUT 300)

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

# Identification on robot-like logs (issue 27): the Family tests' simulations (their
# fixture) and four chattering runs simulated here, each degraded as a robot logs.
add_executable(identify_robot_logs_test identify_robot_logs_test.cpp)
target_link_libraries(identify_robot_logs_test PRIVATE pivotal::estimation pivotal::sim pivotal_test_support GTest::gtest_main)
target_compile_definitions(identify_robot_logs_test PRIVATE PIVOTAL_FAMILY_WORK="${CMAKE_CURRENT_BINARY_DIR}/family-work")
pivotal_warnings(identify_robot_logs_test)
add_test(NAME IdentifyRobotLogs COMMAND identify_robot_logs_test)
set_tests_properties(IdentifyRobotLogs PROPERTIES LABELS "family;sim" FIXTURES_REQUIRED family_scores TIMEOUT 1200 COST 10)
