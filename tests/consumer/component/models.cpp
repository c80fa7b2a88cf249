// The descriptions and the planner alone (find_package(pivotal COMPONENTS models)): the
// paper's sequence planned through the installed library, against the displacement worked
// by hand in tests/planner_test.cpp (0.0906 m, -0.0119 m).
#include <cmath>
#include <cstdio>

#include "pivotal/models/planner.h"
#include "pivotal/models/scenario.h"

int main() {
  const auto plan = pivotal::models::plan_pivot(pivotal::models::paper_scenario());
  constexpr double kPrinted_m = 1e-4;  // the hand derivation's figures are printed to 0.1 mm
  const bool ok = std::abs(plan.displacement_m.x() - 0.0906) < kPrinted_m && std::abs(plan.displacement_m.y() + 0.0119) < kPrinted_m;
  std::printf("models consumer: displacement (%.4f, %.4f) m, %s\n", plan.displacement_m.x(), plan.displacement_m.y(),
              ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
