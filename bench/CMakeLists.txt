function(pivotal_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark)
  pivotal_warnings(${name})
endfunction()

pivotal_bench(bench_trace pivotal::models)
pivotal_bench(bench_plan pivotal::models)
if(TARGET pivotal_test_support)  # the synthetic-log generator lives with the tests
  pivotal_bench(bench_margins pivotal::analysis pivotal_test_support)
  target_include_directories(bench_margins PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()
if(TARGET pivotal_test_support)
  pivotal_bench(bench_identify pivotal::estimation pivotal_test_support)
  target_include_directories(bench_identify PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()
pivotal_bench(bench_simulate pivotal::sim)
# Whole-command peak memory against the log's length (not a Google benchmark: each command
# is a child process, measured by wait4).
if(TARGET pivotal_test_support)
  add_executable(bench_memory bench_memory.cpp)
  target_link_libraries(bench_memory PRIVATE pivotal_test_support)
  target_include_directories(bench_memory PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  pivotal_warnings(bench_memory)
endif()

# MuJoCo side by side (issue 13): built when Debian's libmujoco-dev is installed
# (scripts/bench.sh installs it); bench/README.md argues the matched scene. Not through
# Debian's mujocoConfig.cmake: its imported target names /usr/include/libqhull_r/, which
# only libqhull-dev provides, and CMake refuses a target with a missing include path.
find_path(PIVOTAL_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(PIVOTAL_MUJOCO_LIBRARY mujoco)
if(PIVOTAL_MUJOCO_INCLUDE AND PIVOTAL_MUJOCO_LIBRARY)
  add_executable(bench_mujoco bench_mujoco.cpp)
  target_include_directories(bench_mujoco SYSTEM PRIVATE ${PIVOTAL_MUJOCO_INCLUDE})
  target_link_libraries(bench_mujoco PRIVATE pivotal::sim pivotal::models ${PIVOTAL_MUJOCO_LIBRARY})
  pivotal_warnings(bench_mujoco)
else()
  message(STATUS "MuJoCo (libmujoco-dev) not found: bench_mujoco is not built")
endif()
