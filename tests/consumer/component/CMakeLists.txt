# A project outside Pivotal that asks the installed package for one component alone, as a
# user who needs only that library would: find_package(pivotal COMPONENTS <it>) on a
# machine where CMake sees only that component's third-party packages (run_component.cmake
# hides the others with CMAKE_DISABLE_FIND_PACKAGE_<Name>), then builds and links
# <component>.cpp. PIVOTAL_NO_AS_NEEDED links with --no-as-needed, so that every library
# on the link line becomes a NEEDED entry that run_component.cmake reads with readelf -d;
# off, with --as-needed, said explicitly (Debian's GCC drops its default --as-needed under
# -fsanitize, as in the sanitizer build's install).
cmake_minimum_required(VERSION 3.25)
project(pivotal_component_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(PIVOTAL_COMPONENT "" CACHE STRING "the one component asked for")
option(PIVOTAL_NO_AS_NEEDED "link with --no-as-needed" ON)
find_package(pivotal 0.1 REQUIRED COMPONENTS ${PIVOTAL_COMPONENT})
# What the component does not use is not loaded: a component that drags in another one
# (control once loaded analysis, reports once loaded sim) fails here.
set(_uses_models "")
set(_uses_mechanics models)
set(_uses_analysis models mechanics)
set(_uses_estimation models mechanics analysis)
set(_uses_control models mechanics)
set(_uses_sim models mechanics control cvode)
set(_uses_reports models mechanics analysis estimation)
foreach(c models mechanics analysis estimation control cvode sim reports)
  if(NOT c STREQUAL PIVOTAL_COMPONENT AND NOT c IN_LIST _uses_${PIVOTAL_COMPONENT} AND TARGET pivotal::${c})
    message(FATAL_ERROR "pivotal::${c} was loaded although only ${PIVOTAL_COMPONENT} was asked for")
  endif()
endforeach()
add_executable(consumer ${PIVOTAL_COMPONENT}.cpp)
target_link_libraries(consumer PRIVATE pivotal::${PIVOTAL_COMPONENT})
if(PIVOTAL_NO_AS_NEEDED)
  target_link_options(consumer PRIVATE LINKER:--no-as-needed)
else()
  target_link_options(consumer PRIVATE LINKER:--as-needed)
endif()
