#include "pivotal/estimation/truth_checks.h"

#include <cmath>
#include <limits>

namespace pivotal::estimation {

std::vector<Check> identify_against_truth(const IdentifySummary& id, const models::BoxObject& truth) {
  using R = Check::Relation;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<Check> checks;
  // Only what the identification calls precise is held to the simulated object's limits.
  Solution est = id.robust;
  if (!est.mass.precise) est.mass.value.reset();
  for (std::size_t k = 0; k < 3; ++k)
    if (!est.com.component_precise[k]) est.com.value[k].reset();
  const double M = truth.mass_kg;
  checks.push_back(make_check("mass against the simulated object", est.mass.value ? std::abs(*est.mass.value - M) / M : kNaN,
                              R::AtMost, kIdentifyMassShare, "share",
                              est.mass.value ? "|identified - simulated| / simulated mass"
                                             : "not identified precisely from the simulated log: " + est.mass.reason));
  // Horizontal and vertical apart: the log may determine one and not the other.
  const bool horizontal_known = est.com.value[0] && est.com.value[1];
  const bool vertical_known = est.com.value[2].has_value();
  const Eigen::Vector3d& c = truth.p_OOcm_O;
  const double e_h = horizontal_known ? std::hypot(*est.com.value[0] - c.x(), *est.com.value[1] - c.y()) : kNaN;
  const double e_v = vertical_known ? std::abs(*est.com.value[2] - c.z()) : kNaN;
  const std::string unknown = "not identified precisely from the simulated log: " + est.com.reason;
  checks.push_back(make_check("CoM against the simulated object, horizontal", e_h, R::AtMost, kIdentifyComHorizontal_m,
                              "m", horizontal_known ? "|identified - simulated| in the object's x-y" : unknown));
  checks.push_back(make_check("CoM against the simulated object, vertical", e_v, R::AtMost, kIdentifyComVertical_m, "m",
                              vertical_known ? "|identified - simulated| in z_O" : unknown));
  return checks;
}

}  // namespace pivotal::estimation
