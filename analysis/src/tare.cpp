#include "pivotal/analysis/tare.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pivotal::analysis {

namespace {

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::string TareOptions::validate() const {
  if (!(clearance_m > 0.0) || !std::isfinite(clearance_m)) return "the tare clearance must be positive";
  if (min_samples < 1) return "the tare needs at least one sample";
  return {};
}

Eigen::Vector3d box_excess_m(const models::BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                             const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d half = 0.5 * box.size_m;
  // The object frame's origin is the bottom face's centre: the box spans z in [0, size_z].
  const Eigen::Vector3d p_O = R_WO.transpose() * (p_W - p_WO) - Eigen::Vector3d(0, 0, half.z());
  return p_O.cwiseAbs() - half;
}

double outside_box_m(const models::BoxObject& box, const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO,
                     const Eigen::Vector3d& p_W) {
  return box_excess_m(box, R_WO, p_WO, p_W).cwiseMax(0.0).norm();
}

bool HandTare::add(std::size_t row, double outside_m, const Eigen::Vector3d& f_N, const TareOptions& o) {
  if (!o.enabled || !(outside_m >= o.clearance_m)) return false;
  if (row % stride_ != 0) return true;
  rows_.push_back(row);
  f_.push_back(f_N);
  if (rows_.size() > max_) {
    stride_ *= 2;
    std::size_t k = 0;
    for (std::size_t j = 0; j < rows_.size(); ++j)
      if (rows_[j] % stride_ == 0) rows_[k] = rows_[j], f_[k++] = f_[j];
    rows_.resize(k);
    f_.resize(k);
  }
  return true;
}

TareResult HandTare::result(const TareOptions& o) const {
  TareResult r;
  r.samples = f_.size();
  if (!o.enabled || r.samples < o.min_samples) return r;
  r.applied = true;
  std::array<std::vector<double>, 3> v;
  for (const Eigen::Vector3d& f : f_)
    for (int k = 0; k < 3; ++k) v[static_cast<std::size_t>(k)].push_back(f[k]);
  for (int k = 0; k < 3; ++k) {
    auto& c = v[static_cast<std::size_t>(k)];
    const double med = median_of(c);
    r.offset_N[k] = med;
    for (double& x : c) x = std::abs(x - med);
    r.noise_N += 1.4826 * median_of(c) / 3.0;  // MAD, Gaussian consistency
  }
  return r;
}

}  // namespace pivotal::analysis
