# ctest -P script: install the build tree into a scratch prefix, then configure and build
# the analysis-only consumer with Simbody, SUNDIALS and Ceres hidden from CMake, run it,
# and read its NEEDED entries (readelf -d; it is linked with --no-as-needed, so nothing
# on its link line can hide): no SimTK, no pivotal_cvode, no SUNDIALS, no Ceres, no glog.
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build -DCMAKE_PREFIX_PATH=${prefix}
                -DCMAKE_BUILD_TYPE=Release
                -DCMAKE_DISABLE_FIND_PACKAGE_Simbody=ON -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON
                -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the analysis-only consumer with Simbody and Ceres hidden failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the analysis-only consumer failed: ${rc}")
endif()
set(exe ${WORK}/build/analysis_consumer)
execute_process(COMMAND ${exe} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the analysis-only consumer failed: ${rc}")
endif()
execute_process(COMMAND ${READELF} -d ${exe} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${exe} failed: ${rc}")
endif()
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${dyn}")
# The list must hold what the analysis does link (CGAL's GMP), or an empty one would pass.
if(NOT needed MATCHES "libgmp")
  message(FATAL_ERROR "expected libgmp among the NEEDED entries (CGAL's), found: ${needed}")
endif()
if(needed MATCHES "SimTK|pivotal_cvode|sundials|ceres|glog")
  message(FATAL_ERROR "the analysis-only consumer needs a simulation or estimation library: ${needed}")
endif()
message(STATUS "analysis-only consumer NEEDED: ${needed}")
file(REMOVE_RECURSE ${WORK})
