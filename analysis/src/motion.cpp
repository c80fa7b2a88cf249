#include "pivotal/analysis/motion.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

namespace pivotal::analysis {

std::string MotionOptions::validate() const {
  if (!(half_window_s > 0.0 && std::isfinite(half_window_s))) return "the motion half window must be positive";
  if (!(rate_half_window_s >= half_window_s && std::isfinite(rate_half_window_s)))
    return "the rate window must be at least the pose window";
  if (min_samples_per_side < 1) return "the motion fit needs at least one sample on each side";
  return {};
}

namespace {

// Rotation vector of a unit quaternion (the shorter way round).
Eigen::Vector3d log_map(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  const double w = q.w();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  const double angle = 2.0 * std::atan2(s, std::abs(w));
  return (w < 0 ? -1.0 : 1.0) * (angle / s) * v;
}

Eigen::Matrix3d exp_map(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

}  // namespace

namespace {
ObjectMotion fit_motion(const models::Trace& tr, const MotionOptions& opt, int parity);
}

ObjectMotion object_motion(const models::Trace& tr, const MotionOptions& opt) { return fit_motion(tr, opt, -1); }

ObjectMotion object_motion_half(const models::Trace& tr, int parity, const MotionOptions& opt) {
  return fit_motion(tr, opt, parity == 0 ? 0 : 1);
}

namespace {

// parity -1: every row; 0 or 1: only the rows of that index parity enter the fits.
ObjectMotion fit_motion(const models::Trace& tr, const MotionOptions& opt, int parity) {
  const std::size_t n = tr.rows();
  const auto& t = tr.column("t");
  const double* c[7];
  for (int k = 0; k < 7; ++k) c[k] = tr.column(models::kObjectPoseColumns[static_cast<std::size_t>(k)]).data();
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = Eigen::Quaterniond(c[3][i], c[4][i], c[5][i], c[6][i]).normalized();
    p[i] = Eigen::Vector3d(c[0][i], c[1][i], c[2][i]);
  }
  ObjectMotion m;
  m.R_WO.resize(n);
  m.p_WO.resize(n);
  m.w_W.assign(n, Eigen::Vector3d::Zero());
  m.alpha_W.assign(n, Eigen::Vector3d::Zero());
  m.a_WO.assign(n, Eigen::Vector3d::Zero());
  m.valid.assign(n, false);
  std::vector<double> scatter;  // residual variances about the pose fits
  const double w = opt.half_window_s, wr = opt.rate_half_window_s;
  std::size_t lo = 0, hi = 0, rlo = 0, rhi = 0;  // the windows [lo, hi), [rlo, rhi)
  std::vector<Eigen::Vector3d> phi;
  for (std::size_t i = 0; i < n; ++i) {
    while (t[lo] < t[i] - w) ++lo;
    while (t[rlo] < t[i] - wr) ++rlo;
    if (hi < i + 1) hi = i + 1;
    if (rhi < i + 1) rhi = i + 1;
    while (hi < n && t[hi] <= t[i] + w) ++hi;
    while (rhi < n && t[rhi] <= t[i] + wr) ++rhi;
    // The anchor: the centre row, or with a parity its nearest row of that parity.
    std::size_t a = i;
    if (parity >= 0 && static_cast<int>(i % 2) != parity) a = i > 0 ? i - 1 : i + 1;
    if (a >= n) continue;
    const auto use = [&](std::size_t j) { return parity < 0 || static_cast<int>(j % 2) == parity; };
    const Eigen::Matrix3d R_i = q[a].toRotationMatrix();
    m.R_WO[i] = R_i;
    m.p_WO[i] = p[a];
    const long side = opt.min_samples_per_side;
    const auto count = [&](std::size_t from, std::size_t to) {
      long c = 0;
      for (std::size_t j = from; j < to; ++j) c += use(j) ? 1 : 0;
      return c;
    };
    const bool enough = parity < 0 ? static_cast<long>(i - lo) >= side && static_cast<long>(hi - i - 1) >= side &&
                                         static_cast<long>(i - rlo) >= side + 1 && static_cast<long>(rhi - i - 1) >= side + 1
                                   : count(lo, i) >= side && count(i + 1, hi) >= side && count(rlo, i) >= side + 1 &&
                                         count(i + 1, rhi) >= side + 1;
    if (!enough) continue;
    // Rotation vectors about the anchor over the wide window (the narrow one is inside it).
    const Eigen::Quaterniond qi_inv = q[a].conjugate();
    phi.resize(rhi - rlo);
    for (std::size_t j = rlo; j < rhi; ++j)
      if (use(j)) phi[j - rlo] = log_map(qi_inv * q[j]);
    // The pose: a quadratic over the narrow window, time in units of its half width.
    {
      Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
      Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
      for (std::size_t j = lo; j < hi; ++j) {
        if (!use(j)) continue;
        const double d = (t[j] - t[i]) / w;
        const Eigen::Vector3d x(1.0, d, d * d);
        N.noalias() += x * x.transpose();
        Eigen::Matrix<double, 1, 6> y;
        y.head<3>() = phi[j - rlo].transpose();
        y.tail<3>() = (p[j] - p[a]).transpose();
        B.noalias() += x * y;
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
      const Eigen::Matrix<double, 3, 6> C = ldlt.solve(B);
      m.R_WO[i] = R_i * exp_map(C.block<1, 3>(0, 0).transpose());
      m.p_WO[i] = p[a] + C.block<1, 3>(0, 3).transpose();
      const std::size_t cnt = static_cast<std::size_t>(count(lo, hi));
      if (cnt > 3) {
        double rss = 0.0;
        for (std::size_t j = lo; j < hi; ++j) {
          if (!use(j)) continue;
          const double d = (t[j] - t[i]) / w;
          const Eigen::Vector3d x(1.0, d, d * d);
          rss += (phi[j - rlo] - C.block<3, 3>(0, 0).transpose() * x).squaredNorm();
        }
        scatter.push_back(rss / (3.0 * static_cast<double>(cnt - 3)));
      }
    }
    // The rates: a quartic over the wide window.
    {
      using V5 = Eigen::Matrix<double, 5, 1>;
      Eigen::Matrix<double, 5, 5> N = Eigen::Matrix<double, 5, 5>::Zero();
      Eigen::Matrix<double, 5, 6> B = Eigen::Matrix<double, 5, 6>::Zero();
      for (std::size_t j = rlo; j < rhi; ++j) {
        if (!use(j)) continue;
        const double d = (t[j] - t[i]) / wr, d2 = d * d;
        const V5 x(1.0, d, d2, d2 * d, d2 * d2);
        N.noalias() += x * x.transpose();
        Eigen::Matrix<double, 1, 6> y;
        y.head<3>() = phi[j - rlo].transpose();
        y.tail<3>() = (p[j] - p[a]).transpose();
        B.noalias() += x * y;
      }
      const Eigen::Matrix<double, 5, 6> C = N.ldlt().solve(B);
      m.w_W[i] = R_i * C.block<1, 3>(1, 0).transpose() / wr;
      m.alpha_W[i] = R_i * (2.0 * C.block<1, 3>(2, 0).transpose() / (wr * wr));
      m.a_WO[i] = 2.0 * C.block<1, 3>(2, 3).transpose() / (wr * wr);
    }
    m.valid[i] = true;
  }
  if (!scatter.empty()) {
    std::nth_element(scatter.begin(), scatter.begin() + static_cast<long>(scatter.size() / 2), scatter.end());
    // The median of chi^2-like variances sits below their mean (~(1 - 2/(9k))^3 for k
    // degrees of freedom); with windows of tens of samples the difference is a few %.
    const double var = scatter[scatter.size() / 2];
    m.orientation_noise_rad = std::sqrt(var);
  }
  return m;
}

}  // namespace

}  // namespace pivotal::analysis
