# pivotal::control: what runs on the robot. Sensors in, joint commands out, stepped at
# the control period; a Plant interface that the simulation (pivotal::sim) implements and
# a fake plant in a test can; run_closed_loop; the paper's force filter; the pivot task.
# Depends on pivotal::models (descriptions, the plan), pivotal::mechanics (the balancing
# point the balance law centres: the one copy of the equations, which the analysis shares)
# and Eigen: no Simbody, no Ceres, no CGAL. Its headers stay C++17-compatible (pivotal::sim, C++17, includes them).
pivotal_library(control SOURCES src/force_filter.cpp src/closed_loop.cpp src/pivot_task.cpp src/pivot_laws.cpp src/impedance_grip.cpp src/balance.cpp)
target_link_libraries(pivotal_control PRIVATE pivotal::mechanics)
target_link_libraries(pivotal_control PUBLIC pivotal::models Eigen3::Eigen)
