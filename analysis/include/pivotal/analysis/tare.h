// The wrist force sensors' offsets, tared where a hand touches nothing: one rule for every
// analysis of a log (identify, margins).
//
// A hand is clear of the object when its logged point lies more than `clearance_m` outside
// the object's box at the logged pose (the approach, the release); what its sensor reads
// then is its offset plus its noise. With at least `min_samples` such samples the offset is
// their per-component median and the noise their MAD sigma (the mean over the components).
// A log whose hands never leave the object has no tare: the offsets stay zero and `applied`
// false.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "pivotal/models/scenario.h"

namespace pivotal::analysis {

struct TareOptions {
  bool enabled = true;
  // 2 cm outside the box: the palms' compliance and the pose's noise keep a touching hand's
  // point within a few millimetres of its face.
  double clearance_m = 0.02;
  // Fewer clear samples are no tare (the median of 20 samples of 0.5 N noise is within
  // 0.14 N of the offset).
  std::size_t min_samples = 20;
  std::string validate() const;  // empty when valid
};

/// A world point against the object's box at pose (R_WO, p_WO), per object axis: |p_O| less
/// the half-size (> 0 outside that slab; the object frame's origin at the bottom face).
Eigen::Vector3d box_excess_m(const models::BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                             const Eigen::Vector3d& p_W);

/// Distance (m) of a world point outside the object's box at pose (R_WO, p_WO): 0 inside.
double outside_box_m(const models::BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                     const Eigen::Vector3d& p_W);

struct TareResult {
  bool applied = false;
  std::size_t samples = 0;
  Eigen::Vector3d offset_N = Eigen::Vector3d::Zero();
  double noise_N = 0.0;  // MAD sigma of the clear samples, mean over the components
};

/// One hand's tare, gathered sample by sample. Memory is bounded: past max_values clear
/// samples it keeps one row in two (by row index), then one in four, ...: the median of
/// 131,072 of a hand's clear samples is within 0.3 % of their noise of the median of all.
class HandTare {
 public:
  explicit HandTare(std::size_t max_values = std::size_t{1} << 17) : max_(max_values) {}
  /// A sample at log row `row`, its point `outside_m` outside the object, its force f.
  /// Returns whether it is clear (whether or not it was kept).
  bool add(std::size_t row, double outside_m, const Eigen::Vector3d& f_N, const TareOptions& o);
  std::size_t clear_samples() const { return rows_.size(); }
  TareResult result(const TareOptions& o) const;

 private:
  std::size_t max_, stride_ = 1;
  std::vector<std::size_t> rows_;
  std::vector<Eigen::Vector3d> f_;
};

}  // namespace pivotal::analysis
