# pivotal::sim: the robot-box-floor simulation in Simbody (world, contact forces, joint
# servos, stepper, recorder, box scene) and the CVODE shim. The only library that
# includes Simbody headers, and only in its .cpp files and src/ headers: its public
# header (pivotal/sim/simulation.h) has no Simbody type. Two traps:
# - Debian builds Simbody without NDEBUG and a header's struct layout depends on it
#   (third_party_notes/simbody.md): compiled with -UNDEBUG.
# - Simbody 3.7's headers are not C++20-clean (C++20's rewritten operator== makes its
#   index-type comparisons ambiguous): C++17, and the headers it includes from the other
#   libraries stay C++17-compatible.
find_package(Simbody 3.7 REQUIRED CONFIG)

# The CVODE shim (third_party_notes/sundials.md): a shared library that hides its
# static SUNDIALS copy from Simbody's.
add_subdirectory(cvode)

pivotal_library(sim SOURCES
  src/contact_force.cpp
  src/point_contact.cpp
  src/stepper.cpp
  src/box_scene.cpp
  src/world.cpp
  src/simulate.cpp
  src/observer.cpp
  src/sensor_model.cpp
  src/trace_recorder.cpp
  src/fall_detector.cpp
  src/ik.cpp
  src/reduced_dynamics.cpp
  src/robot_tree.cpp
  src/servo_dynamics.cpp
  src/tree_contacts.cpp
  src/dormand_prince.cpp)
set_target_properties(pivotal_sim PROPERTIES CXX_STANDARD 17)
target_compile_options(pivotal_sim PRIVATE -UNDEBUG)
# -UNDEBUG would also switch Eigen's index assertions on, in our own equations of motion
# (servo_dynamics.cpp, reduced_dynamics.cpp: most of a run's time): EIGEN_NO_DEBUG keeps
# them off as in the other libraries' Release builds (Eigen's layout does not depend on it).
target_compile_definitions(pivotal_sim PRIVATE $<$<NOT:$<CONFIG:Debug>>:EIGEN_NO_DEBUG>)
# -Wno-array-bounds: GCC 12 flags Simbody's own inline Rotation code (a strided Vec over a
# Mat33) as out of bounds once inlined into our files; the access is within the object.
target_compile_options(pivotal_sim PRIVATE -Wno-array-bounds)
target_include_directories(pivotal_sim SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(pivotal_sim PUBLIC pivotal::models pivotal::control PRIVATE Eigen3::Eigen pivotal_cvode SimTKsimbody SimTKmath SimTKcommon)
