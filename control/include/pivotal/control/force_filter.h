// The paper's force filter: the mean of the last N samples of a force sensor.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>

namespace pivotal::control {

class ForceFilter {
 public:
  /// samples >= 1 (a programmer error otherwise: the scenario validates its own key).
  explicit ForceFilter(int samples);
  void push(const Eigen::Vector3d& f);
  /// Mean of the samples pushed so far, at most the last N; zero before the first.
  Eigen::Vector3d mean() const;
  std::size_t size() const { return history_.size(); }

 private:
  std::size_t samples_;
  std::deque<Eigen::Vector3d> history_;
};

}  // namespace pivotal::control
