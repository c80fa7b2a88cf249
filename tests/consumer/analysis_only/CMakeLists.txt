# A user who only analyses hardware logs: find_package(pivotal COMPONENTS analysis) on a
# machine where CMake cannot see Simbody, SUNDIALS or Ceres (run.cmake configures it with
# CMAKE_DISABLE_FIND_PACKAGE_<them>=ON). Linked with --no-as-needed, so that every library
# on the link line becomes a NEEDED entry that run.cmake can inspect with readelf -d.
cmake_minimum_required(VERSION 3.25)
project(pivotal_analysis_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(pivotal 0.1 REQUIRED COMPONENTS analysis)
foreach(t pivotal::sim pivotal::estimation pivotal::cvode)
  if(TARGET ${t})
    message(FATAL_ERROR "${t} was loaded although only the analysis component was asked for")
  endif()
endforeach()
add_executable(analysis_consumer main.cpp)
target_link_libraries(analysis_consumer PRIVATE pivotal::analysis)
target_link_options(analysis_consumer PRIVATE LINKER:--no-as-needed)
