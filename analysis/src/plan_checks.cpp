#include "pivotal/analysis/plan_checks.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace pivotal::analysis {

namespace {
std::string fmt_deg(double rad) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", rad * (180.0 / std::numbers::pi));
  return b;
}
}  // namespace

std::vector<Check> plan_checks(const models::Plan& plan) {
  using models::kLiftedTolerance_m;
  using models::kOnFloorTolerance_m;
  std::vector<Check> checks;
  for (const models::PlannedStep& ps : plan.steps) {
    const models::PivotStep& st = ps.step;
    const std::string name = ps.label();
    const std::string where = " at t = " + std::to_string(ps.t_start_s) + " s (scenario line " + std::to_string(st.line) + ")";
    checks.push_back(make_check(name + ": pivot vertex on the floor", std::abs(ps.pivot_height_m), Check::Relation::AtMost,
                                kOnFloorTolerance_m, "m", "the named vertex must touch the floor when the step starts" + where));
    checks.push_back(make_check(name + ": no corner below the floor", ps.min_corner_height_m, Check::Relation::AtLeast,
                                -kOnFloorTolerance_m, "m", "the lowest of the eight corners during the step" + where));
    if (st.type == models::StepType::Incline)
      checks.push_back(make_check(name + ": object left on the named vertex alone", ps.min_other_bottom_height_m,
                                  Check::Relation::AtLeast, kLiftedTolerance_m, "m",
                                  "the lowest other bottom vertex at the step's end, angle " + fmt_deg(st.angle_rad) + " deg" +
                                      where));
  }
  checks.push_back(make_check("final pose: object rests on its bottom face", plan.final_bottom_height_m,
                              Check::Relation::AtMost, kOnFloorTolerance_m, "m",
                              "the highest bottom vertex at the end of the sequence"));
  return checks;
}

}  // namespace pivotal::analysis
