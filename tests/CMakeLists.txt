include(GoogleTest)

add_library(pivotal_test_support STATIC support.cpp synthetic.cpp degrade.cpp)
target_link_libraries(pivotal_test_support PUBLIC pivotal::models)
target_compile_definitions(pivotal_test_support PRIVATE
  PIVOTAL_EXE="$<TARGET_FILE:pivotal>"
  PIVOTAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pivotal_warnings(pivotal_test_support)

function(pivotal_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} pivotal_test_support GTest::gtest_main)
  pivotal_warnings(${name})
  add_dependencies(${name} pivotal)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

pivotal_test(scenario_test pivotal::models)
pivotal_test(trace_test pivotal::models)
pivotal_test(planner_test pivotal::models)
pivotal_test(contact_test pivotal::analysis)
pivotal_test(motion_test pivotal::analysis)
pivotal_test(report_test pivotal::reports)
pivotal_test(balance_test pivotal::analysis)
pivotal_test(support_test pivotal::analysis)
pivotal_test(statics_test pivotal::analysis)
pivotal_test(margins_test pivotal::analysis nlohmann_json::nlohmann_json)
pivotal_test(identify_test pivotal::estimation nlohmann_json::nlohmann_json)
pivotal_test(sim_box_test pivotal::models)
pivotal_test(sim_robot_test pivotal::analysis)
pivotal_test(cli_test pivotal::models nlohmann_json::nlohmann_json)
pivotal_test(degrade_test pivotal::models)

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

add_executable(synthetic_log synthetic_log.cpp)
target_link_libraries(synthetic_log PRIVATE pivotal_test_support)
pivotal_warnings(synthetic_log)

add_executable(degrade_log degrade_log.cpp)
target_link_libraries(degrade_log PRIVATE pivotal_test_support)
pivotal_warnings(degrade_log)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cvode/CMakeLists.txt AND TARGET pivotal_cvode)
  add_subdirectory(cvode)
endif()
