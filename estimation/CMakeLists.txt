# pivotal::estimation: identification of the object's mass and centre of mass from force
# logs. Ceres stays private to this library and is included only in src/identify.cpp.
find_package(Ceres 2.1 REQUIRED CONFIG)
pivotal_library(estimation SOURCES src/identify.cpp src/truth_checks.cpp)
target_link_libraries(pivotal_estimation PUBLIC pivotal::analysis PRIVATE Ceres::ceres)
