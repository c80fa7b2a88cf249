# pivotal::cvode: the CVODE shim (trap A in DEPENDENCIES.md). libSimTKmath exports an old
# copy of about a hundred SUNDIALS functions; linked plainly beside it, SUNDIALS or Simbody
# breaks depending on the link order. So this is a SHARED library that carries its own
# static SUNDIALS, makes every symbol of it local (--exclude-libs,ALL), binds its own
# references to itself (-Bsymbolic) and exports only pivotal::cvode::Integrator.
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)

add_library(pivotal_cvode SHARED src/integrator.cpp)
add_library(pivotal::cvode ALIAS pivotal_cvode)
set_target_properties(pivotal_cvode PROPERTIES
  EXPORT_NAME cvode
  OUTPUT_NAME pivotal_cvode
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(pivotal_cvode PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# BUILD_INTERFACE: the static archives are swallowed whole by this library; the installed
# export must not ask its users for SUNDIALS. cvode_static comes first: its archive already
# holds the serial vector, dense matrix and dense solver, the others only repeat them.
# The archives by file, not by target: Debian's SUNDIALS::sunlinsoldense_static and
# sunmatrixdense_static carry SUNDIALS::sunmatrixdense_shared in their link interface, so
# that linking the targets puts libsundials_sunmatrixdense.so on the command line, and it
# becomes a NEEDED entry wherever the linker's --as-needed is off (GCC drops it under
# -fsanitize: issue 14).
target_link_libraries(pivotal_cvode PRIVATE
  $<BUILD_INTERFACE:$<TARGET_FILE:SUNDIALS::cvode_static>>
  $<BUILD_INTERFACE:$<TARGET_FILE:SUNDIALS::nvecserial_static>>
  $<BUILD_INTERFACE:$<TARGET_FILE:SUNDIALS::sunmatrixdense_static>>
  $<BUILD_INTERFACE:$<TARGET_FILE:SUNDIALS::sunlinsoldense_static>>
  m)
target_include_directories(pivotal_cvode SYSTEM PRIVATE
  $<BUILD_INTERFACE:$<TARGET_PROPERTY:SUNDIALS::cvode_static,INTERFACE_INCLUDE_DIRECTORIES>>)
# --no-undefined: a SUNDIALS symbol left undefined here would be bound at run time to
# Simbody's copy, the very clash this library exists to avoid. --no-as-needed: every
# library on the command line becomes NEEDED whatever the toolchain's default, so that
# cvode_exports_no_sundials (tests/cvode) checks the worst case.
target_link_options(pivotal_cvode PRIVATE
  LINKER:--no-as-needed
  LINKER:--exclude-libs,ALL
  LINKER:-Bsymbolic
  LINKER:--no-undefined)
# Eigen (header-only): the Newton systems' LU (src/integrator.cpp).
target_link_libraries(pivotal_cvode PRIVATE Eigen3::Eigen)
pivotal_warnings(pivotal_cvode)

install(TARGETS pivotal_cvode EXPORT pivotal-cvode-targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
