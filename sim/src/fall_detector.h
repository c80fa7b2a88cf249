// When the simulated robot has fallen, from the ground truth of each sample: the base tilts
// more than max_tilt_deg from vertical, or sinks more than max_sink_m below the height the
// controller holds it at (a squat to reach is commanded; a collapse is not), or no sole
// touches the floor for longer than max_no_support_s. The first such sample is the fall.
#pragma once

#include <string>

#include "observation.h"

namespace pivotal::sim {

struct FallCriteria {
  double max_tilt_deg = 30.0;
  double max_sink_m = 0.15;
  double max_no_support_s = 0.25;
};

class FallDetector {
 public:
  explicit FallDetector(const FallCriteria& criteria = {}) : c_(criteria) {}
  /// One sample; base_z_ref_m is the base height the controller holds now.
  void update(const Observation& truth, double base_z_ref_m);
  bool fell() const { return fell_; }
  const std::string& reason() const { return reason_; }
  double t_s() const { return t_s_; }

 private:
  FallCriteria c_;
  bool fell_ = false;
  std::string reason_;
  double t_s_ = 0.0;
  double no_support_since_ = -1.0;
};

}  // namespace pivotal::sim
