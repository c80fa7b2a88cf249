# pivotal::analysis: the equations and checks on any trace (simulated or logged):
# object contact mode and statics, static balancing point, support polygons, margins.
pivotal_library(analysis SOURCES src/contact.cpp src/tare.cpp src/motion.cpp src/statics.cpp src/support.cpp src/margins.cpp src/simulate_checks.cpp src/plan_checks.cpp src/preflight.cpp src/paper_figures.cpp src/validate.cpp)
target_link_libraries(pivotal_analysis PUBLIC pivotal::models pivotal::mechanics)
# CGAL (header-only, GMP/MPFR) stays private to this library and is compiled only in
# src/support.cpp's object; -frounding-math comes with it.
find_package(CGAL 5.5 REQUIRED CONFIG)
target_link_libraries(pivotal_analysis PRIVATE CGAL::CGAL)
