#include "pivotal/control/force_filter.h"

#include "pivotal/models/check_macros.h"

namespace pivotal::control {

ForceFilter::ForceFilter(int samples) : samples_(static_cast<std::size_t>(samples)) {
  PIVOTAL_DEMAND(samples >= 1);
}

void ForceFilter::push(const Eigen::Vector3d& f) {
  history_.push_back(f);
  if (history_.size() > samples_) history_.pop_front();
}

Eigen::Vector3d ForceFilter::mean() const {
  // Each sample divided by the count, then summed in time order (the order the
  // simulation has always summed in: its trace is compared bit for bit).
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  const double n = static_cast<double>(history_.size());
  for (const Eigen::Vector3d& f : history_) m += f / n;
  return m;
}

}  // namespace pivotal::control
