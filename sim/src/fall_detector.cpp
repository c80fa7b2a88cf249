#include "fall_detector.h"

namespace pivotal::sim {

void FallDetector::update(const Observation& o, double base_z_ref_m) {
  if (fell_) return;
  const bool support = o.soles[0].in_contact || o.soles[1].in_contact;
  if (!support && no_support_since_ < 0) no_support_since_ = o.t_s;
  if (support) no_support_since_ = -1.0;
  const double z = o.X_WB.translation().z();
  std::string why;
  if (o.base_tilt_deg > c_.max_tilt_deg) why = "the base tilted " + std::to_string(o.base_tilt_deg) + " deg from vertical";
  else if (z < base_z_ref_m - c_.max_sink_m)
    why = "the base sank to " + std::to_string(z) + " m, " + std::to_string(base_z_ref_m - z) +
          " m below where the controller holds it";
  else if (no_support_since_ >= 0 && o.t_s - no_support_since_ > c_.max_no_support_s) why = "no sole touched the floor";
  if (!why.empty()) {
    fell_ = true;
    reason_ = why;
    t_s_ = o.t_s;
  }
}

}  // namespace pivotal::sim
