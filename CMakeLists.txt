cmake_minimum_required(VERSION 3.25)
project(pivotal VERSION 0.1.0 DESCRIPTION "Verification and analysis of whole-body pivoting manipulation by humanoid robots" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PIVOTAL_BUILD_TESTS "Build the test suite" ON)
option(PIVOTAL_BUILD_BENCH "Build the benchmarks" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer on every target (the "sanitize" preset,
# CMakePresets.json; CI runs the whole suite with it): any report fails the test it
# comes from (-fno-sanitize-recover).
option(PIVOTAL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(PIVOTAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/PivotalTarget.cmake)

# Every dependency is a Debian bookworm package (see third_party_notes/ and
# third_party_notes/ for the CMake names and their traps).
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(yaml-cpp 0.7 REQUIRED CONFIG)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)

# The fuzzing configuration (scripts/fuzz.sh, clang only): pivotal::models and the
# libFuzzer harnesses of fuzz/, every object with ASan, UBSan and libFuzzer's coverage.
option(PIVOTAL_FUZZ "Build only pivotal::models and the libFuzzer harnesses (clang)" OFF)
if(PIVOTAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PIVOTAL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(models)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(models)
add_subdirectory(mechanics)
add_subdirectory(analysis)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(reports)
add_subdirectory(app)

if(PIVOTAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(tests)
endif()
if(PIVOTAL_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()

# The exported package, one export set per library (component): find_package(pivotal
# COMPONENTS analysis) loads pivotal::models and pivotal::analysis and looks only for
# their dependencies (cmake/pivotalConfig.cmake.in).
foreach(component models mechanics analysis estimation control cvode sim reports app)
  install(EXPORT pivotal-${component}-targets NAMESPACE pivotal:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pivotal)
endforeach()
configure_package_config_file(cmake/pivotalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pivotalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pivotal)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pivotalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pivotalConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pivotalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pivotal)
