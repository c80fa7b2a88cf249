#include "pivotal/analysis/motion.h"

#include "pivotal/models/check_macros.h"
#include "pivotal/models/error.h"
#include "pivotal/models/memory.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace pivotal::analysis {

std::string MotionOptions::validate() const {
  if (!(half_window_s > 0.0 && std::isfinite(half_window_s))) return "the motion half window must be positive";
  if (!(rate_half_window_s >= half_window_s && std::isfinite(rate_half_window_s)))
    return "the rate window must be at least the pose window";
  if (min_samples_per_side < 1) return "the motion fit needs at least one sample on each side";
  return {};
}

namespace {

Eigen::Matrix3d exp_map(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

// The window kernels, cloned for AVX2 where the CPU has it (GCC dispatches at load
// time; the default clone is the baseline x86-64 build). No FMA contraction either way
// (ISO mode): the clones compute the same values.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define PIVOTAL_WINDOW_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define PIVOTAL_WINDOW_KERNEL
#endif

// atan(x) / x as a series in r = x^2, for r <= kSeriesMaxR: the alternating Taylor
// series sum_n (-r)^n / (2n + 1); after 13 terms the remainder is below
// r^13 / 27 = 8e-18, under the half ulp of the result (~1), so this is as exact as
// atan2 (within a few ulp, from the rounding of the Horner steps).
constexpr double kSeriesMaxR = 1.0 / 16.0;  // |x| <= 1/4: relative rotations up to 28 deg
inline double atan_over_x(double r) {
  double f = 1.0 / 25.0;
  f = 1.0 / 23.0 - r * f;
  f = 1.0 / 21.0 - r * f;
  f = 1.0 / 19.0 - r * f;
  f = 1.0 / 17.0 - r * f;
  f = 1.0 / 15.0 - r * f;
  f = 1.0 / 13.0 - r * f;
  f = 1.0 / 11.0 - r * f;
  f = 1.0 / 9.0 - r * f;
  f = 1.0 / 7.0 - r * f;
  f = 1.0 / 5.0 - r * f;
  f = 1.0 / 3.0 - r * f;
  return 1.0 - r * f;
}


// The rotation vectors of conj(q_i) q_j for a run of q_j (components as columns): for
// each, 2 atan2(|v|, |w|) v / |v|, the shorter way round. Two passes: a branch-free one
// the compiler vectorises (the series, one division), then the rare relative rotations
// beyond the series' range (r > kSeriesMaxR, or not finite) again by atan2. r is scratch.
PIVOTAL_WINDOW_KERNEL
void relative_rotation_vectors(double w0, double x0, double y0, double z0, const double* __restrict qw,
                               const double* __restrict qx, const double* __restrict qy,
                               const double* __restrict qz, std::size_t m, double* __restrict phx,
                               double* __restrict phy, double* __restrict phz, double* __restrict r) {
  const double aw = w0, ax = -x0, ay = -y0, az = -z0;
  for (std::size_t j = 0; j < m; ++j) {
    const double rw = aw * qw[j] - ax * qx[j] - ay * qy[j] - az * qz[j];
    const double rx = aw * qx[j] + ax * qw[j] + ay * qz[j] - az * qy[j];
    const double ry = aw * qy[j] + ay * qw[j] + az * qx[j] - ax * qz[j];
    const double rz = aw * qz[j] + az * qw[j] + ax * qy[j] - ay * qx[j];
    const double s2 = rx * rx + ry * ry + rz * rz;
    const double ia = 1.0 / std::abs(rw);
    const double rj = s2 * ia * ia;  // x^2, x = |v| / |w|
    // angle / |v| = 2 atan(x) / |v| = 2 (atan(x) / x) / |w|.
    const double k = 2.0 * atan_over_x(rj) * ia;
    const double ks = rw < 0 ? -k : k;
    phx[j] = ks * rx;
    phy[j] = ks * ry;
    phz[j] = ks * rz;
    r[j] = rj;
  }
  for (std::size_t j = 0; j < m; ++j) {
    if (r[j] <= kSeriesMaxR) continue;  // false for NaN too: atan2 decides
    const double rw = aw * qw[j] - ax * qx[j] - ay * qy[j] - az * qz[j];
    const double rx = aw * qx[j] + ax * qw[j] + ay * qz[j] - az * qy[j];
    const double ry = aw * qy[j] + ay * qw[j] + az * qx[j] - ax * qz[j];
    const double rz = aw * qz[j] + az * qw[j] + ax * qy[j] - ay * qx[j];
    const double s = std::sqrt(rx * rx + ry * ry + rz * rz);
    double k = 0.0;
    if (!(s < 1e-300)) k = (rw < 0 ? -1.0 : 1.0) * 2.0 * std::atan2(s, std::abs(rw)) / s;
    phx[j] = k * rx;
    phy[j] = k * ry;
    phz[j] = k * rz;
  }
}

// The position differences from the centre sample and the powers d .. d^4 of the scaled
// time d = (t_j - t_i) / w over a window (vectorised: no aliasing).
PIVOTAL_WINDOW_KERNEL
void window_terms(const double* __restrict t, const double* __restrict px, const double* __restrict py,
                  const double* __restrict pz, double ti, double pxi, double pyi, double pzi, double inv_w,
                  std::size_t m, double* __restrict yx, double* __restrict yy, double* __restrict yz,
                  double* __restrict d1, double* __restrict d2, double* __restrict d3, double* __restrict d4) {
  for (std::size_t j = 0; j < m; ++j) {
    yx[j] = px[j] - pxi;
    yy[j] = py[j] - pyi;
    yz[j] = pz[j] - pzi;
    const double d = (t[j] - ti) * inv_w, dd = d * d;
    d1[j] = d;
    d2[j] = dd;
    d3[j] = dd * d;
    d4[j] = dd * dd;
  }
}

// Sums and dot products over a window, in eight interleaved partial sums (two vector
// registers of lanes with AVX2).
PIVOTAL_WINDOW_KERNEL
double dot(const double* __restrict a, const double* __restrict b, std::size_t m) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t j = 0;
  for (; j + 8 <= m; j += 8)
    for (int l = 0; l < 8; ++l) acc[l] += a[j + l] * b[j + l];
  double r = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; j < m; ++j) r += a[j] * b[j];
  return r;
}

PIVOTAL_WINDOW_KERNEL
double sum(const double* __restrict a, std::size_t m) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t j = 0;
  for (; j + 8 <= m; j += 8)
    for (int l = 0; l < 8; ++l) acc[l] += a[j + l];
  double r = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  for (; j < m; ++j) r += a[j];
  return r;
}

}  // namespace

namespace {

// The pose rows a fit draws on (all of a log's, or one parity's), as columns so that a
// window is a run of each.
struct Poses {
  std::vector<double> t, qw, qx, qy, qz, px, py, pz;
};

// The fits at each evaluation time te[i], over the rows of s within the windows about
// te[i], relative to the anchor row anchor[i] of s (rotation vectors and positions about
// it; its raw pose where no fit is possible).
ObjectMotion fit_motion(const Poses& s, const std::vector<double>& te, const std::vector<std::size_t>& anchor,
                        const MotionOptions& opt) {
  const std::size_t n = te.size(), ns = s.t.size();
  const auto fresh = [n](auto& v) {
    v.reserve(n);
    models::advise_huge_pages(v.data(), n * sizeof(v[0]));
    v.resize(n);
  };
  ObjectMotion m;
  fresh(m.R_WO);
  fresh(m.p_WO);
  fresh(m.w_W);
  fresh(m.alpha_W);
  fresh(m.a_WO);
  m.valid.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = anchor[i];
    m.R_WO[i] = Eigen::Quaterniond(s.qw[a], s.qx[a], s.qy[a], s.qz[a]).toRotationMatrix();
    m.p_WO[i] = Eigen::Vector3d(s.px[a], s.py[a], s.pz[a]);
    m.w_W[i] = m.alpha_W[i] = m.a_WO[i] = Eigen::Vector3d::Zero();
  }
  const auto& t = s.t;
  const auto& qw = s.qw;
  const auto& qx = s.qx;
  const auto& qy = s.qy;
  const auto& qz = s.qz;
  const auto& px = s.px;
  const auto& py = s.py;
  const auto& pz = s.pz;
  std::vector<double> scatter;  // residual variances about the pose fits
  const double w = opt.half_window_s, wr = opt.rate_half_window_s;
  const double inv_wr = 1.0 / wr, narrow = wr / w;  // d (wide units) -> d (narrow units)
  // The windows [lo, hi), [rlo, rhi) of s; [mid, after) the rows at te itself.
  std::size_t lo = 0, hi = 0, rlo = 0, rhi = 0, mid = 0, after = 0;
  // Scratch over the wide window, reused: the rotation vectors, the position differences,
  // the powers of the scaled time.
  std::vector<double> buf;
  for (std::size_t i = 0; i < n && ns > 0; ++i) {
    const double ti = te[i];
    const std::size_t ia = anchor[i];
    while (lo < ns && t[lo] < ti - w) ++lo;
    while (rlo < ns && t[rlo] < ti - wr) ++rlo;
    while (mid < ns && t[mid] < ti) ++mid;
    if (after < mid) after = mid;
    while (after < ns && t[after] <= ti) ++after;
    if (hi < after) hi = after;
    if (rhi < after) rhi = after;
    while (hi < ns && t[hi] <= ti + w) ++hi;
    while (rhi < ns && t[rhi] <= ti + wr) ++rhi;
    const long side = opt.min_samples_per_side;
    const bool enough = static_cast<long>(mid) - static_cast<long>(lo) >= side &&
                        static_cast<long>(hi) - static_cast<long>(after) >= side &&
                        static_cast<long>(mid) - static_cast<long>(rlo) >= side + 1 &&
                        static_cast<long>(rhi) - static_cast<long>(after) >= side + 1;
    if (!enough) continue;
    const std::size_t mw = rhi - rlo;
    if (buf.size() < 14 * mw) buf.resize(14 * mw);
    double* y[6] = {&buf[0], &buf[mw], &buf[2 * mw], &buf[3 * mw], &buf[4 * mw], &buf[5 * mw]};
    double* dp[5] = {nullptr, &buf[6 * mw], &buf[7 * mw], &buf[8 * mw], &buf[9 * mw]};  // d^1 .. d^4
    double* e = &buf[10 * mw];  // narrow-window scratch: dn, dn^2, residual
    // Rotation vectors about the anchor over the wide window (the narrow one is inside it).
    relative_rotation_vectors(qw[ia], qx[ia], qy[ia], qz[ia], &qw[rlo], &qx[rlo], &qy[rlo], &qz[rlo], mw, y[0], y[1],
                              y[2], e);
    window_terms(&t[rlo], &px[rlo], &py[rlo], &pz[rlo], ti, px[ia], py[ia], pz[ia], inv_wr, mw, y[3], y[4], y[5],
                 dp[1], dp[2], dp[3], dp[4]);
    const Eigen::Matrix3d R_i = m.R_WO[i];
    // The pose: a quadratic over the narrow window, time in units of its half width. Its
    // sums are those of the wide window's powers over the narrow run, rescaled.
    {
      const std::size_t off = lo - rlo, mn = hi - lo;
      const double s1 = narrow, s2 = narrow * narrow;
      double S[5];
      S[0] = static_cast<double>(mn);
      S[1] = s1 * sum(dp[1] + off, mn);
      S[2] = s2 * sum(dp[2] + off, mn);
      S[3] = s1 * s2 * sum(dp[3] + off, mn);
      S[4] = s2 * s2 * sum(dp[4] + off, mn);
      Eigen::Matrix3d N;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) N(a, b) = S[a + b];
      Eigen::Matrix<double, 3, 6> B;
      for (int ch = 0; ch < 6; ++ch) {
        B(0, ch) = sum(y[ch] + off, mn);
        B(1, ch) = s1 * dot(y[ch] + off, dp[1] + off, mn);
        B(2, ch) = s2 * dot(y[ch] + off, dp[2] + off, mn);
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
      const Eigen::Matrix<double, 3, 6> C = ldlt.solve(B);
      m.R_WO[i] = R_i * exp_map(C.block<1, 3>(0, 0).transpose());
      m.p_WO[i] = Eigen::Vector3d(px[ia], py[ia], pz[ia]) + C.block<1, 3>(0, 3).transpose();
      if (mn > 3) {
        double* dn = e;
        double* dn2 = e + mw;
        double* r = e + 2 * mw;
        for (std::size_t j = 0; j < mn; ++j) {
          dn[j] = dp[1][off + j] * s1;
          dn2[j] = dn[j] * dn[j];
        }
        double rss = 0.0;
        for (int ch = 0; ch < 3; ++ch) {
          const double c0 = C(0, ch), c1 = C(1, ch), c2 = C(2, ch);
          const double* yc = y[ch] + off;
          for (std::size_t j = 0; j < mn; ++j) r[j] = yc[j] - (c0 + c1 * dn[j] + c2 * dn2[j]);
          rss += dot(r, r, mn);
        }
        scatter.push_back(rss / (3.0 * static_cast<double>(mn - 3)));
      }
    }
    // The rates: a quartic over the wide window.
    {
      double S[9];
      S[0] = static_cast<double>(mw);
      S[1] = sum(dp[1], mw);
      S[2] = sum(dp[2], mw);
      S[3] = sum(dp[3], mw);
      S[4] = sum(dp[4], mw);
      S[5] = dot(dp[2], dp[3], mw);
      S[6] = dot(dp[3], dp[3], mw);
      S[7] = dot(dp[3], dp[4], mw);
      S[8] = dot(dp[4], dp[4], mw);
      Eigen::Matrix<double, 5, 5> N;
      for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b) N(a, b) = S[a + b];
      // Only the rows of the first and second derivative are used: B rows 0..4 for the
      // rotation and the position's second derivative.
      Eigen::Matrix<double, 5, 6> B;
      for (int ch = 0; ch < 6; ++ch) {
        B(0, ch) = sum(y[ch], mw);
        for (int k = 1; k < 5; ++k) B(k, ch) = dot(y[ch], dp[k], mw);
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

ObjectMotion object_motion(const models::Trace& tr, const MotionOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError("motion options", 0, 0, why);
  const std::size_t n = tr.rows();
  const double* c[7];
  for (int k = 0; k < 7; ++k) c[k] = tr.column(models::kObjectPoseColumns[static_cast<std::size_t>(k)]).data();
  Poses s;
  s.t = tr.column("t");
  for (auto* v : {&s.qw, &s.qx, &s.qy, &s.qz, &s.px, &s.py, &s.pz}) {
    v->reserve(n);
    models::advise_huge_pages(v->data(), n * sizeof(double));
    v->resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(c[3][i], c[4][i], c[5][i], c[6][i]).normalized();
    s.qw[i] = q.w();
    s.qx[i] = q.x();
    s.qy[i] = q.y();
    s.qz[i] = q.z();
    s.px[i] = c[0][i];
    s.py[i] = c[1][i];
    s.pz[i] = c[2][i];
  }
  std::vector<std::size_t> anchor(n);
  for (std::size_t i = 0; i < n; ++i) anchor[i] = i;
  return fit_motion(s, s.t, anchor, opt);
}

ObjectMotion object_motion_half(const models::Trace& tr, int parity, const MotionOptions& opt) {
  if (const std::string why = opt.validate(); !why.empty()) throw InputError("motion options", 0, 0, why);
  parity = parity == 0 ? 0 : 1;
  const std::size_t n = tr.rows();
  const auto& t = tr.column("t");
  const double* c[7];
  for (int k = 0; k < 7; ++k) c[k] = tr.column(models::kObjectPoseColumns[static_cast<std::size_t>(k)]).data();
  Poses s;
  for (std::size_t i = static_cast<std::size_t>(parity); i < n; i += 2) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(c[3][i], c[4][i], c[5][i], c[6][i]).normalized();
    s.t.push_back(t[i]);
    s.qw.push_back(q.w());
    s.qx.push_back(q.x());
    s.qy.push_back(q.y());
    s.qz.push_back(q.z());
    s.px.push_back(c[0][i]);
    s.py.push_back(c[1][i]);
    s.pz.push_back(c[2][i]);
  }
  if (s.t.empty()) {
    ObjectMotion m;
    m.R_WO.assign(n, Eigen::Matrix3d::Identity());
    m.p_WO.assign(n, Eigen::Vector3d::Zero());
    m.w_W.assign(n, Eigen::Vector3d::Zero());
    m.alpha_W.assign(n, Eigen::Vector3d::Zero());
    m.a_WO.assign(n, Eigen::Vector3d::Zero());
    m.valid.assign(n, false);
    return m;
  }
  // Row r of that parity is s's row r / 2; another row's anchor is its neighbour before
  // (after, for the first row).
  std::vector<std::size_t> anchor(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t r = i;
    if (static_cast<int>(i % 2) != parity) r = i > 0 ? i - 1 : i + 1;
    anchor[i] = std::min(r / 2, s.t.size() - 1);
  }
  return fit_motion(s, t, anchor, opt);
}

PointAcceleration point_acceleration(const std::vector<double>& t, const std::vector<double>& x, const std::vector<double>& y,
                                     const std::vector<double>& z, double w, int min_per_side) {
  const std::size_t n = t.size();
  PIVOTAL_DEMAND_MSG(x.size() == n && y.size() == n && z.size() == n && w > 0.0, "point_acceleration: columns of one length");
  PointAcceleration out;
  out.a.assign(n, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  out.v = out.a;
  out.p = out.a;
  out.valid.assign(n, false);
  // The window [lo, hi): |t_j - t_i| <= w, the same rounding allowance on both sides (an
  // even grid puts samples at exactly +-w, and a lopsided window biases f'' by f''').
  const double reach = w * (1.0 + 1e-9);
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (lo < i && t[i] - t[lo] > reach) ++lo;
    if (hi < i + 1) hi = i + 1;
    while (hi < n && t[hi] - t[i] <= reach) ++hi;
    if (i - lo < static_cast<std::size_t>(min_per_side) || hi - i - 1 < static_cast<std::size_t>(min_per_side)) continue;
    const QuadraticFit f = quadratic_fit_at([&](std::size_t j) { return t[j]; },
                                            [&](std::size_t j) { return Eigen::Vector3d(x[j], y[j], z[j]); }, lo, hi, i, w);
    out.a[i] = f.a;
    out.v[i] = f.v;
    out.p[i] = f.p;
    out.valid[i] = f.valid;
  }
  return out;
}

}  // namespace pivotal::analysis
