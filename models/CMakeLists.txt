# pivotal::models: the descriptions (scenario, robot, object, floor, trace format) and
# the planner. No Simbody, no SUNDIALS, no CGAL, no Ceres.
pivotal_library(models SOURCES
  src/error.cpp
  src/memory.cpp
  src/io.cpp
  src/output_set.cpp
  src/interrupt.cpp
  src/scenario.cpp
  src/trace.cpp
  src/trace_schema.cpp
  src/trace_segments.cpp
  src/planner.cpp
  src/contact_model.cpp
  src/robot_model.cpp
  src/robot_profile.cpp
  src/integrator_kind.cpp
  src/reference.cpp)
target_link_libraries(pivotal_models PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
find_package(urdfdom CONFIG REQUIRED)  # no version file: a version request fails (DEPENDENCIES.md)
target_link_libraries(pivotal_models PRIVATE urdfdom::urdfdom_model console_bridge::console_bridge)
pivotal_embed(pivotal_models pivotal_hrp2_urdf ${CMAKE_CURRENT_SOURCE_DIR}/robots/hrp2_like.urdf)
pivotal_embed(pivotal_models pivotal_hrp2_profile ${CMAKE_CURRENT_SOURCE_DIR}/robots/hrp2_like.profile.yaml)
install(FILES robots/hrp2_like.urdf robots/hrp2_like.profile.yaml robots/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/pivotal/robots)

pivotal_embed(pivotal_models pivotal_paper_yaml ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.yaml)
install(FILES scenarios/paper.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/pivotal/scenarios)

pivotal_embed(pivotal_models pivotal_paper_figures_yaml ${CMAKE_CURRENT_SOURCE_DIR}/references/paper_figures.yaml)
install(FILES references/paper_figures.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/pivotal/references)
