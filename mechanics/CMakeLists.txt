# pivotal::mechanics: the mechanics that both the controllers (pivotal::control) and the
# analyses (pivotal::analysis) compute — the static and dynamic balancing points (paper
# eqs. 4-5, derived) — in one place, with nothing heavy: Eigen and pivotal::models'
# constants only (no CGAL, no Ceres, no Simbody), so that a controller links no geometry
# kernel.
pivotal_library(mechanics SOURCES src/balance.cpp src/grip_loop.cpp src/pivot_statics.cpp)
target_link_libraries(pivotal_mechanics PUBLIC pivotal::models Eigen3::Eigen)
