#include "pivotal/estimation/truth_checks.h"

#include <cmath>
#include <limits>

namespace pivotal::estimation {

std::vector<Check> identify_against_truth(const IdentifySummary& id, const models::BoxObject& truth) {
  using R = Check::Relation;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<Check> checks;
  const auto& est = id.robust;
  const double M = truth.mass_kg;
  checks.push_back(make_check("mass against the simulated object", est.mass.value ? std::abs(*est.mass.value - M) / M : kNaN,
                              R::AtMost, kIdentifyMassShare, "share",
                              est.mass.value ? "|identified - simulated| / simulated mass"
                                             : "not identifiable from the simulated log: " + est.mass.reason));
  const bool com_known = est.com.value[0] && est.com.value[1] && est.com.value[2];
  Eigen::Vector3d e = Eigen::Vector3d::Constant(kNaN);
  if (com_known) e = Eigen::Vector3d(*est.com.value[0], *est.com.value[1], *est.com.value[2]) - truth.p_OOcm_O;
  const std::string unknown = "not identifiable from the simulated log: " + est.com.reason;
  checks.push_back(make_check("CoM against the simulated object, horizontal", e.head<2>().norm(), R::AtMost,
                              kIdentifyComHorizontal_m, "m", com_known ? "|identified - simulated| in the object's x-y" : unknown));
  checks.push_back(make_check("CoM against the simulated object, vertical", std::abs(e.z()), R::AtMost, kIdentifyComVertical_m,
                              "m", com_known ? "|identified - simulated| in z_O" : unknown));
  return checks;
}

}  // namespace pivotal::estimation
